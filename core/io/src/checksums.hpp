#pragma once
// Internal: whether the archive readers (models, dataset caches) check ZIP checksums.
// Fuzz targets switch this off at start-up, the run-time form of libFuzzer's
// FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION: a mutated archive would otherwise stop at the first
// checksum, and the checks behind it (array headers, sizes, labels) would never see bad bytes.
// One core library then serves the tests (checksums on) and the fuzzers alike.
#include <cstdint>

namespace apathy::detail {

inline bool& checksums_verified() {
    static bool verified = true;
    return verified;
}
inline bool checksum_matches(uint32_t computed, uint32_t recorded) { return computed == recorded || !checksums_verified(); }

}  // namespace apathy::detail
