// BU-3DFE landmark files (.bnd, 83 points).
#include "../fuzz_target.hpp"

#include "apathy/layouts.hpp"

void fuzz_targets::bnd(const std::string& bytes) { apathy::read_bnd(fuzz_file("face.bnd", bytes)); }
