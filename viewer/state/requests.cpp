#include "requests.hpp"

#include "scene.hpp"

#include "apathy/mesh_io.hpp"
#include "sources.hpp"

namespace apathy::viewer {

void open_path(AppState& state, const std::string& path) {
    auto load = [](const std::string& source) { return std::make_shared<const Model>(load_source(source)); };
    if (path.size() > 5 && path.substr(path.size() - 5) == ".json") {
        const Scene scene = load_scene(path);
        if (scene.model_source == state.model_source) {
            apply_scene(state, scene);  // checks the scene against the model before it changes anything
        } else {
            AppState next = make_state(load(scene.model_source), scene.model_source);
            apply_scene(next, scene);
            state = std::move(next);
        }
    } else {
        state = make_state(load(path), path);
    }
    state.status = "opened " + path;
}

std::string error_text(const std::exception& e) {
    if (dynamic_cast<const FileExistsError*>(&e)) return std::string(e.what()) + " (tick 'replace existing files' in Export)";
    return e.what();
}

void apply_edits(AppState& state, Requests& requests, const ExportPaths& paths, History& history, RecentFiles* recent) {
    try {
        if (requests.load) {
            requests.load = false;
            open_path(state, paths.load);
            if (recent) recent->add(paths.load);
        }
        if (requests.undo && !history.undo(state)) state.status = "nothing to undo";
        if (requests.redo && !history.redo(state)) state.status = "nothing to redo";
    } catch (const std::exception& e) {
        state.error = error_text(e);
    }
    requests.undo = requests.redo = false;
}

void write_exports(AppState& state, Requests& requests, const ExportPaths& paths) {
    const Existing existing = paths.existing();
    try {
        if (requests.export_obj) {
            const Eigen::VectorXd shape = current_shape(state);
            state.status = "wrote " + write_numbered(paths.mesh, existing, [&](const std::string& path, Existing e) {
                               write_obj(path, shape, state.model->faces, e);
                           });
        }
        if (requests.export_gltf)
            write_numbered(paths.gltf, existing,
                           [&](const std::string& path, Existing e) { export_gltf(state, path, requests.gltf_axes, e); });
        if (requests.save_scene)
            state.status =
                "saved " + write_numbered(paths.scene, existing, [&](const std::string& path, Existing e) { save_scene(state, path, e); });
        if (requests.export_edited_photo)
            write_numbered(paths.edited_photo, existing, [&](const std::string& path, Existing e) { export_edited_photo(state, path, e); });
    } catch (const std::exception& e) {
        state.error = error_text(e);
    }
    Requests next;  // the one-shot requests cleared, the panel's boxes kept
    next.screenshot_with_ui = requests.screenshot_with_ui;
    next.gltf_axes = requests.gltf_axes;
    requests = next;
}

}  // namespace apathy::viewer
