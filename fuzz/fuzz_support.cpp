#include "fuzz_target.hpp"

#include "../core/io/src/checksums.hpp"

#include <unistd.h>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {
struct ScratchFolder {
    std::string path;
    ScratchFolder() : path((fs::temp_directory_path() / ("apathy_fuzz_" + std::to_string(::getpid()))).string()) {
        fs::create_directories(path);
        // Mutated archives must get past their checksums to reach the checks behind them.
        apathy::detail::checksums_verified() = false;
    }
    ~ScratchFolder() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
};
}  // namespace

const std::string& fuzz_folder() {
    static ScratchFolder folder;
    return folder.path;
}

std::string fuzz_file(const std::string& name, const std::string& bytes) {
    const std::string path = (fs::path(fuzz_folder()) / name).string();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
}
