#include "startup.hpp"

#include "exit_codes.hpp"
#include "scene.hpp"
#include "sources.hpp"

#include "apathy/error.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

namespace apathy::viewer {

void add_start_options(CLI::App& app, StartOptions& options) {
    app.add_option("--model", options.model_path, "Model file");
    app.add_option("--data", options.data, "Dataset folder or 'builtin' (the default when neither is given: the built-in cohort)");
    app.add_option("--scene", options.scene_path, "Scene JSON saved by the viewer (model, state, camera, display)");
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const std::string& program) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << program << ": " << e.what() << " (see " << program << " --help)\n";
        return 2;
    }
    return std::nullopt;
}

AppState start_state(const StartOptions& options) {
    Scene scene;
    if (!options.scene_path.empty()) scene = load_scene(options.scene_path);
    const std::string source = pick_source(options.model_path, options.data, scene.model_source);
    AppState state = make_state(std::make_shared<const Model>(load_source(source)), source);
    if (!options.scene_path.empty()) apply_scene(state, scene);
    return state;
}

int report_failure(const std::string& program, const std::exception& e) {
    const auto* error = dynamic_cast<const Error*>(&e);
    if (!error) {
        std::cerr << program << ": internal error: " << e.what() << "\n";
        return 1;
    }
    const bool exists = dynamic_cast<const FileExistsError*>(&e) != nullptr;
    std::cerr << program << ": " << e.what() << (exists ? " (--force replaces it)" : "") << "\n";
    return cli::exit_code_of(*error);
}

}  // namespace apathy::viewer
