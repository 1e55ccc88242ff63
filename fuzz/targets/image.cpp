// Photos (fit-landmarks --image, apathy-render --photo, the viewer's photo panel): every format
// stb decodes, from untrusted files.
#include "../fuzz_target.hpp"

#include "apathy/image.hpp"

void fuzz_targets::image(const std::string& bytes) { apathy::decode_image(bytes, "fuzz.img"); }
