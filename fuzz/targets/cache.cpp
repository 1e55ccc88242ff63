// The binary dataset cache (.apathy-cache.npz). The reader never throws: a corrupt cache is
// reported in `note` and rebuilt, so a pass is a return without a crash. Seeds record the
// signature kFuzzSignature (fuzz_cache_seeds writes them), so mutations reach the arrays.
#include "../fuzz_target.hpp"

#include "../../core/io/src/dataset_cache.hpp"
#include "cache_signature.hpp"

void fuzz_targets::cache(const std::string& bytes) {
    fuzz_file(".apathy-cache.npz", bytes);
    std::string note;
    apathy::read_dataset_cache(fuzz_folder(), kFuzzSignature, note);
}
