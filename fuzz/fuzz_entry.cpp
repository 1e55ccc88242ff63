// libFuzzer's entry point for one target (clang, -fsanitize=fuzzer): APATHY_FUZZ_TARGET names it.
#include "fuzz_target.hpp"

#include "apathy/error.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz_folder();  // switches checksums off before the first input
    try {
        fuzz_targets::APATHY_FUZZ_TARGET(std::string(reinterpret_cast<const char*>(data), size));
    } catch (const apathy::Error&) {
        // a clear error is the right answer to bad bytes
    }
    return 0;
}
