#pragma once
// A scratch folder for the core's file tests, removed again at the end of the test.
#include <filesystem>
#include <fstream>
#include <string>

namespace apathy::testing {

struct TempFolder {
    std::filesystem::path path;
    explicit TempFolder(const std::string& name) : path(std::filesystem::temp_directory_path() / ("apathy_test_" + name)) {
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempFolder() { std::filesystem::remove_all(path); }
    std::string str() const { return path.string(); }
};

inline void write_text(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace apathy::testing
