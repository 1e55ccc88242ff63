#pragma once
// The `apathy` command-line program: one function per subcommand, registered on a CLI11 app.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace apathy::cli {

/// Each register_* adds a subcommand to `app` and sets `run` to its action when chosen.
using Action = std::function<int()>;
void register_train(CLI::App& app, Action& run);
void register_info(CLI::App& app, Action& run);
void register_synth(CLI::App& app, Action& run);
void register_fit(CLI::App& app, Action& run);
void register_demo_data(CLI::App& app, Action& run);
void register_evaluate(CLI::App& app, Action& run);
void register_fit_landmarks(CLI::App& app, Action& run);
void register_import(CLI::App& app, Action& run);

}  // namespace apathy::cli
