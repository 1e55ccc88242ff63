#pragma once
// Runs a shell command as a user would, keeping its exit code and stderr (stdout is dropped).
#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace apathy::test {

struct Run {
    int code;
    std::string err;
};

inline Run run(const std::string& command) {
    const std::filesystem::path err_file = std::filesystem::temp_directory_path() / ("apathy_test_err_" + std::to_string(::getpid()));
    const int status = std::system((command + " >/dev/null 2>" + err_file.string()).c_str());
    std::string err;
    {
        std::ifstream in(err_file);
        err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::filesystem::remove(err_file);  // tests leave nothing behind in the temporary folder
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

}  // namespace apathy::test
