// Runs files, or every file in folders, through one fuzz target without libFuzzer: the committed
// corpora and regression inputs become ordinary tests in any build, sanitized or not.
// Usage: fuzz_replay_<target> PATH... (exit 0 when every input passed; a crash ends the process).
#include "fuzz_target.hpp"

#include "apathy/error.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

int main(int argc, char** argv) {
    std::vector<fs::path> inputs;
    for (int i = 1; i < argc; ++i) {
        if (fs::is_directory(argv[i])) {
            for (const auto& entry : fs::directory_iterator(argv[i]))
                if (entry.is_regular_file()) inputs.push_back(entry.path());
        } else if (fs::is_regular_file(argv[i])) {
            inputs.push_back(argv[i]);
        } else {
            std::fprintf(stderr, "%s: not a file or folder\n", argv[i]);
            return 2;
        }
    }
    std::sort(inputs.begin(), inputs.end());
    fuzz_folder();  // the same run-time mode as the fuzzer: checksums off
    int rejected = 0;
    for (const fs::path& input : inputs) {
        std::ifstream in(input, std::ios::binary);
        std::stringstream bytes;
        bytes << in.rdbuf();
        try {
            fuzz_one(bytes.str());
        } catch (const apathy::Error&) {
            ++rejected;
        }
    }
    std::printf("%zu inputs, %d rejected with a clear error, none crashed\n", inputs.size(), rejected);
    return inputs.empty() ? 2 : 0;
}
