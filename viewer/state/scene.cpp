#include "scene.hpp"

#include "apathy/values.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/json_integers.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace apathy::viewer {
using nlohmann::json;

namespace {
// A camera or display number: finite and within float's range (a double beyond it would make the
// conversion undefined), else a clear error.
float scene_float(const json& j, const std::string& source) {
    const double value = j.get<double>();
    if (!std::isfinite(value) || std::abs(value) > 1e30) throw InputError(source, "scene holds non-finite or invalid numbers");
    return static_cast<float>(value);
}
Eigen::VectorXd json_vector(const json& j) {
    const auto values = j.get<std::vector<double>>();
    return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}
}  // namespace

std::string scene_json(const AppState& s) {
    json j;
    j["format"] = "apathy-scene";
    j["version"] = kSceneVersion;
    j["model"] = s.model_source;
    j["person"] = {{"u2", values_of(s.person)}, {"weights", values_of(s.person_weights)}};
    j["expression"] = {{"u3", values_of(s.expression)}};
    const Camera& c = s.camera;
    j["camera"] = {{"target", {c.target.x, c.target.y, c.target.z}},
                   {"distance", c.distance},
                   {"yaw", c.yaw},
                   {"pitch", c.pitch},
                   {"fov_degrees", c.fov_degrees},
                   {"scene_radius", c.scene_radius}};
    const DisplayOptions& d = s.display;
    j["display"] = {{"wireframe", d.wireframe},
                    {"landmarks", d.landmarks},
                    {"heat_map", d.heat_map},
                    {"heat_max_mm", d.heat_max_mm},
                    {"show_ui", d.show_ui}};
    return j.dump(2) + "\n";
}

void save_scene(const AppState& state, const std::string& path, Existing existing) {
    write_file_atomically(path, scene_json(state), existing);
}

Scene parse_scene(const std::string& text, const std::string& source) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        throw InputError(source, "not valid JSON (byte " + std::to_string(e.byte) + ")");
    } catch (const json::exception& e) {  // e.g. a number beyond double's range (found by fuzzing)
        throw InputError(source, std::string("not valid JSON: ") + e.what());
    }
    Scene scene;
    try {  // every access: a field of the wrong type is json::type_error
        if (!j.is_object() || j.value("format", "") != "apathy-scene") throw InputError(source, "not an apathy scene file");
        const long long version = json_integer_or(j, "version", -1, source);
        if (version != kSceneVersion)
            throw InputError(source, "scene version " + std::to_string(version) + "; this build reads " + std::to_string(kSceneVersion));
        scene.model_source = j.at("model").get<std::string>();
        scene.person = json_vector(j.at("person").at("u2"));
        scene.person_weights = json_vector(j.at("person").at("weights"));
        scene.expression = json_vector(j.at("expression").at("u3"));
        const json& c = j.at("camera");
        const json& target = c.at("target");
        if (!target.is_array() || target.size() != 3) throw InputError(source, "camera target needs 3 numbers");
        scene.camera.target = {scene_float(target[0], source), scene_float(target[1], source), scene_float(target[2], source)};
        scene.camera.distance = scene_float(c.at("distance"), source);
        scene.camera.yaw = scene_float(c.at("yaw"), source);
        scene.camera.pitch = scene_float(c.at("pitch"), source);
        scene.camera.fov_degrees = scene_float(c.at("fov_degrees"), source);
        scene.camera.scene_radius = scene_float(c.at("scene_radius"), source);
        const json& d = j.at("display");
        scene.display.wireframe = d.at("wireframe").get<bool>();
        scene.display.landmarks = d.at("landmarks").get<bool>();
        scene.display.heat_map = d.at("heat_map").get<bool>();
        scene.display.heat_max_mm = scene_float(d.at("heat_max_mm"), source);
        scene.display.show_ui = d.value("show_ui", true);
    } catch (const json::exception& e) {
        throw InputError(source, std::string("malformed scene: ") + e.what());
    }
    if (!scene.person.allFinite() || !scene.expression.allFinite() || !std::isfinite(scene.camera.distance) || scene.camera.distance <= 0)
        throw InputError(source, "scene holds non-finite or invalid numbers");
    return scene;
}

Scene load_scene(const std::string& path) { return parse_scene(read_file(path), path); }

void apply_scene(AppState& state, const Scene& scene) {
    const Model& m = *state.model;
    if (scene.person.size() != m.person_rank() || scene.expression.size() != m.expression_rank())
        throw InputError("the scene's coefficients do not fit this model (ranks " + std::to_string(m.person_rank()) + ", " +
                         std::to_string(m.expression_rank()) + ")");
    if (scene.person_weights.size() != 0 && scene.person_weights.size() != m.person_count())
        throw InputError("the scene's person weights do not fit this model");
    state.person = scene.person;
    state.person_weights = scene.person_weights;
    state.expression = scene.expression;
    state.camera = scene.camera;
    state.display = scene.display;
    ++state.person_version, ++state.expression_version;
}

}  // namespace apathy::viewer
