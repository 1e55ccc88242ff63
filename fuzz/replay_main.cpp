// Runs files, or every file in folders, through one fuzz target without libFuzzer: the committed
// corpora and regression inputs become ordinary tests in any build, sanitized or not.
// Usage: fuzz_replay TARGET PATH... (exit 0 when every input passed; a crash ends the process).
#include "fuzz_target.hpp"

#include "apathy/error.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {
using Target = void (*)(const std::string&);

const std::map<std::string, Target>& targets() {
    static const std::map<std::string, Target> by_name = {
        {"pts", fuzz_targets::pts},           {"recipe", fuzz_targets::recipe}, {"model", fuzz_targets::model},
        {"obj", fuzz_targets::obj},           {"bnd", fuzz_targets::bnd},       {"fit_result", fuzz_targets::fit_result},
        {"manifest", fuzz_targets::manifest}, {"cache", fuzz_targets::cache},   {"image", fuzz_targets::image},
#ifdef APATHY_FUZZ_SCENE
        {"scene", fuzz_targets::scene},
#endif
    };
    return by_name;
}
}  // namespace

int main(int argc, char** argv) {
    const auto target = argc > 1 ? targets().find(argv[1]) : targets().end();
    if (target == targets().end()) {
        std::fprintf(stderr, "usage: fuzz_replay TARGET PATH... (TARGET one of");
        for (const auto& [name, run] : targets()) std::fprintf(stderr, " %s", name.c_str());
        std::fprintf(stderr, ")\n");
        return 2;
    }
    std::vector<fs::path> inputs;
    for (int i = 2; i < argc; ++i) {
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
            target->second(bytes.str());
        } catch (const apathy::Error&) {
            ++rejected;
        }
    }
    std::printf("%zu inputs, %d rejected with a clear error, none crashed\n", inputs.size(), rejected);
    return inputs.empty() ? 2 : 0;
}
