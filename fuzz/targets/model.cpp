// Model files (.npz), from the ZIP directory to the arrays' shapes and the star's consistency.
#include "../fuzz_target.hpp"

#include "apathy/model_file.hpp"

void fuzz_targets::model(const std::string& bytes) { apathy::model_from_bytes(bytes, "fuzz.npz"); }
