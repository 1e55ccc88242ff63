#pragma once
// What apathy-viewer and apathy-render do alike before they draw: the options naming the model
// (--model, --data, --scene), the state made from them, and a failure as one line and an exit code.
#include "app_state.hpp"

#include <exception>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace apathy::viewer {

struct StartOptions {
    std::string model_path;  ///< --model
    std::string data;        ///< --data
    std::string scene_path;  ///< --scene
};

/// Declares --model, --data and --scene on `app`.
void add_start_options(CLI::App& app, StartOptions& options);

/// Parses the command line into `app`'s options: an exit code when the program should stop
/// (--help, or a bad option, said in one line naming `program`), else nothing.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const std::string& program);

/// The state the program starts in: the scene's model (or --model / --data, else the built-in
/// cohort) with the scene applied. InputError and the like for what cannot be read.
AppState start_state(const StartOptions& options);

/// Prints `program: what went wrong` (and how --force would replace an existing file) on stderr and
/// returns the exit code for it (app/exit_codes.hpp).
int report_failure(const std::string& program, const std::exception& e);

}  // namespace apathy::viewer
