#pragma once
// Running the `apathy` program from a test, and a scratch folder with a small planted dataset.
#include "apathy/dataset.hpp"
#include "apathy/dataset_io.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace apathy;
namespace fs = std::filesystem;

namespace {
struct Run {
    int code;
    std::string out, err;
};
// ctest runs cases in parallel processes: every path carries the process ID.
std::string unique(const std::string& name) { return name + "_" + std::to_string(::getpid()); }

Run run(const std::string& arguments) {
    const fs::path err_file = fs::temp_directory_path() / unique("apathy_cli_stderr.txt");
    const std::string command = std::string(APATHY_CLI) + " " + arguments + " 2>" + err_file.string();
    FILE* pipe = popen(command.c_str(), "r");
    REQUIRE(pipe != nullptr);
    std::string out;
    std::array<char, 4096> buffer{};
    size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
    const int status = pclose(pipe);
    std::string err;
    {
        std::ifstream in(err_file);
        err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    fs::remove(err_file);  // tests leave nothing behind in the temporary folder
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err};
}
int line_count(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

struct Workspace {
    fs::path root = fs::temp_directory_path() / unique("apathy_cli_test");
    PlantedDataset planted;
    Workspace() {
        fs::remove_all(root);
        fs::create_directories(root);
        PlantedSpec spec;
        spec.persons = 10;
        spec.grid = 8;
        planted = make_planted_dataset(spec);
        write_dataset(planted.data, (root / "data").string());
    }
    ~Workspace() { fs::remove_all(root); }
    std::string at(const std::string& name) const { return (root / name).string(); }
};
}  // namespace
