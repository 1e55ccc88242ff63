#pragma once
// The viewer's Dear ImGui panels. Each panel is a function of the AppState; what a click or a
// drag does is an action from app_state.hpp, so the logic is tested without a window.
#include "app_state.hpp"

#include <string>

namespace apathy::viewer {

/// What the panels ask the host program to do after the frame (file output needs the host).
struct UiRequests {
    bool screenshot = false;
    bool screenshot_with_ui = true;
    bool export_obj = false;
    bool save_scene = false;
    bool load = false;
    bool export_edited_photo = false;
    bool export_gltf = false;
    bool gltf_axes = false;  ///< the Export panel's "with axes" box (export-gltf --axes)
};

struct UiPaths {
    std::string screenshot = "apathy.png", mesh = "apathy.obj", scene = "apathy-scene.json", load = "", edited_photo = "apathy-edited.png", gltf = "apathy.glb";
    bool replace_existing = false;  ///< the Export panel's "replace existing files" box (the CLI's --force)
    Existing existing() const { return replace_existing ? Existing::replace : Existing::keep; }
};

struct UiContext {
    UiRequests requests;
    UiPaths paths;
    int plot_x = 1, plot_y = 2;  ///< expression coordinates shown in the Fig. 1 plot
    uint64_t random_seed = 1;
    float fps = 0;
    std::string photo_path, photo_points_path;  ///< the "Fit photo" panel's fields
    float view_x = 0, view_y = 0, view_width = 0, view_height = 0;  ///< the 3D view, window pixels from the top left
};

/// Emotion colours of the paper's Fig. 1 (neutral grey, anger dark blue, disgust orange, fear
/// yellow, happiness violet, sadness green, surprise light blue), RGBA packed for ImGui.
unsigned emotion_color(const std::string& emotion);

/// All panels, the heat-map legend and the error popup, for one frame (between ImGui::NewFrame
/// and ImGui::Render). Panel widths are fixed so screenshots are stable.
void draw_ui(AppState& state, UiContext& ui);

/// Text labels drawn over the 3D view (the headless grids use it), at pixel positions.
void draw_label(float x, float y, const std::string& text, unsigned color = 0xFFFFFFFF);
/// The heat map's colour scale, 0 .. max mm, at the lower right of a width x height view.
void draw_heat_legend(float max_mm, float width, float height);

}  // namespace apathy::viewer
