// fit-landmarks RESULT.json (apathy-render --fit).
#include "../fuzz_target.hpp"

#include "apathy/landmark_fit.hpp"

void fuzz_targets::fit_result(const std::string& bytes) { apathy::parse_landmark_fit(bytes, "fuzz.json"); }
