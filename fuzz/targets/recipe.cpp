// The ICT import recipe (import ict --recipe FILE.json).
#include "../fuzz_target.hpp"

#include "apathy/ict_import.hpp"

void fuzz_targets::recipe(const std::string& bytes) { apathy::parse_recipe(bytes, "fuzz.json"); }
