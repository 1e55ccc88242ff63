#pragma once
// The programs' exit codes (apathy, apathy-viewer, apathy-render): 0 ok, 2 bad input (one line on
// stderr naming the file and line), 1 an internal error, 130 interrupted (the shell's 128 + SIGINT).
// The library only says what went wrong; what a process returns for it is the programs' choice.
#include "apathy/error.hpp"

namespace apathy::cli {

/// Ctrl-C during a long command: nothing was written.
struct Interrupted : Error {
    Interrupted() : Error("interrupted: nothing written") {}
};

inline int exit_code_of(const Error& e) {
    if (dynamic_cast<const Interrupted*>(&e)) return 130;
    if (dynamic_cast<const InputError*>(&e)) return 2;
    return 1;
}

}  // namespace apathy::cli
