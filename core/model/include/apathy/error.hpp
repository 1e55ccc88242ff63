#pragma once
// One exception family for the whole project. The CLI and the viewer catch
// apathy::Error at their boundary: the CLI prints what() on one line and exits with its own
// code for the kind of error (app/exit_codes.hpp), the viewer shows it and keeps its state.
#include <stdexcept>
#include <string>

namespace apathy {

/// Base of every error this project throws on purpose.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Bad input from a user: a file, a flag, an ID. Carries the file and, where
/// there is one, the 1-based line, and renders as "file:line: message".
class InputError : public Error {
public:
    explicit InputError(const std::string& message) : Error(message) {}
    InputError(const std::string& file, const std::string& message) : Error(file + ": " + message), file_(file) {}
    InputError(const std::string& file, long line, const std::string& message)
        : Error(file + ":" + std::to_string(line) + ": " + message), file_(file), line_(line) {}
    const std::string& file() const { return file_; }
    long line() const { return line_; }

private:
    std::string file_;
    long line_ = 0;
};

}  // namespace apathy
