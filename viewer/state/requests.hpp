#pragma once
// What the panels and the keys ask for in a frame, and carrying it out without GL: opening a file,
// undo and redo, the file exports. The window adds only what needs its pixels (the screenshots),
// so every action has one path, from a key or a button alike, and a test reaches it.
#include "app_state.hpp"
#include "files.hpp"
#include "history.hpp"

#include "apathy/error.hpp"

#include <string>

namespace apathy::viewer {

/// The frame's one-shot requests (set by a button or a key, cleared once carried out) and the
/// Export panel's boxes (kept).
struct Requests {
    bool screenshot = false;
    bool export_obj = false, export_gltf = false, save_scene = false, export_edited_photo = false;
    bool load = false;
    bool undo = false, redo = false;
    // The Export panel's boxes.
    bool screenshot_with_ui = true;
    bool gltf_axes = false;  ///< "with axes" (export-gltf --axes)
};

/// The Export panel's file names and its "replace existing files" box (the CLI's --force).
struct ExportPaths {
    std::string screenshot = "apathy.png", mesh = "apathy.obj", scene = "apathy-scene.json", load = "", edited_photo = "apathy-edited.png",
                gltf = "apathy.glb";
    bool replace_existing = false;
    Existing existing() const { return replace_existing ? Existing::replace : Existing::keep; }
};

/// Opens a scene (.json: its model, unless it is the one open, then its face, camera and display),
/// a model file or a dataset folder. Throws on a bad file, the state untouched.
void open_path(AppState& state, const std::string& path);

/// An error as the window shows it: a refused replacement says how to allow it.
std::string error_text(const std::exception& e);

/// Opening, undo and redo, before the frame is drawn (so the face and a screenshot taken with
/// them show their result); clears those requests. A failure goes to state.error, the state kept.
/// `recent` (may be null) lists what was opened.
void apply_edits(AppState& state, Requests& requests, const ExportPaths& paths, History& history, RecentFiles* recent);

/// The file exports (mesh, glTF, scene, edited photo) under numbered names, and clears every
/// one-shot request, the boxes kept. A failure goes to state.error; what was written is kept.
void write_exports(AppState& state, Requests& requests, const ExportPaths& paths);

}  // namespace apathy::viewer
