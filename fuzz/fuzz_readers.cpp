// libFuzzer targets for apathy's readers (issue "Trustworthy under bad input"): each reader
// must turn any bytes into a result or an apathy::Error, never a crash, hang or leak.
// One binary per reader, chosen at compile time by APATHY_FUZZ_TARGET.
#include "apathy/error.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/layouts.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/model_file.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {

// Readers that take a path get the bytes through a per-process temporary file.
std::string as_file(const std::string& bytes, const char* suffix) {
    static const std::string path = "/tmp/apathy_fuzz_" + std::to_string(::getpid()) + suffix;
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
}

void run(const std::string& bytes) {
#if APATHY_FUZZ_TARGET == 1
    apathy::parse_pts(bytes, "fuzz.pts");
#elif APATHY_FUZZ_TARGET == 2
    apathy::parse_recipe(bytes, "fuzz.json");
#elif APATHY_FUZZ_TARGET == 3
    apathy::model_from_bytes(bytes, "fuzz.npz");
#elif APATHY_FUZZ_TARGET == 4
    apathy::read_obj(as_file(bytes, ".obj"));
    apathy::read_obj_positions(as_file(bytes, ".obj"));
#elif APATHY_FUZZ_TARGET == 5
    apathy::read_bnd(as_file(bytes, ".bnd"));
#elif APATHY_FUZZ_TARGET == 6
    apathy::parse_landmark_fit(bytes, "fuzz.json");
#else
#error "APATHY_FUZZ_TARGET must be 1..6"
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        run(std::string(reinterpret_cast<const char*>(data), size));
    } catch (const apathy::Error&) {
        // a clear error is the right answer to bad bytes
    }
    return 0;
}
