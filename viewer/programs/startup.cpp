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

AppState start_state(const StartOptions& options) {
    Scene scene;
    if (!options.scene_path.empty()) scene = load_scene(options.scene_path);
    const std::string source = pick_source(options.model_path, options.data, scene.model_source);
    AppState state = make_state(std::make_shared<const Model>(load_source(source)), source);
    if (!options.scene_path.empty()) apply_scene(state, scene);
    return state;
}

int report_failure(const std::string& program, const std::exception& e) {
    if (dynamic_cast<const FileExistsError*>(&e)) {
        std::cerr << program << ": " << e.what() << " (--force replaces it)\n";
    } else if (dynamic_cast<const Error*>(&e)) {
        std::cerr << program << ": " << e.what() << "\n";
    } else {
        std::cerr << program << ": internal error: " << e.what() << "\n";
        return 1;
    }
    return cli::exit_code_of(static_cast<const Error&>(e));
}

}  // namespace apathy::viewer
