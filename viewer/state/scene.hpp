#pragma once
// The viewer's whole state as a scene JSON file, which `--scene FILE` reloads exactly.
#include "app_state.hpp"

#include <string>

namespace apathy::viewer {

constexpr int kSceneVersion = 1;

/// Serialises model source, person and expression coefficients, camera and display options.
std::string scene_json(const AppState& state);
/// Writes atomically; InputError naming the path when it cannot.
void save_scene(const AppState& state, const std::string& path, Existing existing = Existing::keep);

struct Scene {
    std::string model_source;
    Eigen::VectorXd person, person_weights, expression;
    Camera camera;
    DisplayOptions display;
};

/// Parses a scene; InputError naming `source` for malformed JSON, a wrong version or missing fields.
Scene parse_scene(const std::string& text, const std::string& source);
Scene load_scene(const std::string& path);
/// Applies a scene to a state whose model is loaded; InputError (state unchanged) when the
/// coefficient sizes do not match that model.
void apply_scene(AppState& state, const Scene& scene);

}  // namespace apathy::viewer
