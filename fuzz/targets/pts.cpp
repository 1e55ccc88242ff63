// .pts landmark files (fit-landmarks --landmarks, the viewer's photo panel).
#include "../fuzz_target.hpp"

#include "apathy/landmark_fit.hpp"
#include "apathy/pts.hpp"

void fuzz_targets::pts(const std::string& bytes) { apathy::parse_pts(bytes, "fuzz.pts"); }
