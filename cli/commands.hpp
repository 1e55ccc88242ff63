#pragma once
// The `apathy` command-line program: one function per subcommand, registered on a CLI11 app.
#include "apathy/atomic_file.hpp"
#include "apathy/hosvd.hpp"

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
void register_export_gltf(CLI::App& app, Action& run);

/// Every command that writes files takes --force; without it an existing output is an error,
/// found before any work is done, and nothing is written.
inline void add_force_flag(CLI::App* cmd, bool& force) {
    cmd->add_flag("--force", force, "Replace output files that already exist (without it they are an error, and nothing is written)");
}
inline Existing existing_policy(bool force) { return force ? Existing::replace : Existing::keep; }

/// --ranks cv|energy|L2,L3 (train, evaluate): how L2 and L3 are chosen. `cv` (the default)
/// cross-validates them (docs/MODEL.md, "Ranks"); `energy` keeps the smallest ranks holding
/// 99.9% / 99% of the modes' energy; L2,L3 gives them.
struct RankOption {
    std::string text;  ///< empty: not given, which is cv (the built-in cohort: its recorded cv choice)
};
void add_rank_option(CLI::App* cmd, RankOption& option);
/// Puts a given pair into `ranks`; true when the ranks are to be cross-validated. InputError for
/// anything but cv, energy or two positive integers.
bool apply_rank_option(const RankOption& option, RankChoice& ranks);

}  // namespace apathy::cli
