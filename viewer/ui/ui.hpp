#pragma once
// The viewer's Dear ImGui panels. Each panel is a function of the AppState; what a click or a
// drag does is an action from app_state.hpp, so the logic is tested without a window.
#include "app_state.hpp"
#include "files.hpp"
#include "requests.hpp"

#include "apathy/plot.hpp"

#include <functional>
#include <string>
#include <vector>

namespace apathy::viewer {

/// The file browser panel (no Debian package gives ImGui one): a folder listing, filtered by the
/// extensions the field takes; choosing a file fills the field and runs what the field is for.
struct FileBrowser {
    enum class Purpose { open_model, open_photo, open_points };
    bool open = false;
    Purpose purpose = Purpose::open_model;
    std::string folder;                   ///< shown folder (absolute)
    std::vector<std::string> extensions;  ///< e.g. {".npz", ".json"}; empty = every file
    std::vector<DirectoryEntry> entries;
    std::string error;     ///< why the folder cannot be listed, shown in the panel
    std::string selected;  ///< file name in `folder`
};

/// Widths of the left (expression, person) and right (plot, view, photo, export) panels for a
/// window `width` pixels wide: 330 and 340 from 1,230 pixels up, narrower below (never under
/// 220), so an 800-pixel window keeps more than a third of its width for the face.
void default_panel_widths(float width, float& left, float& right);

struct UiContext {
    Requests requests;
    ExportPaths paths;
    int plot_x = 1, plot_y = 2;  ///< expression coordinates shown in the Fig. 1 plot (0-based; shown from 1)
    bool plot_dragging = false;  ///< a drag that began on the plot off the dots moves the expression
    uint64_t random_seed = 1;
    float fps = 0;
    std::string photo_path, photo_points_path;                      ///< the "Fit photo" panel's fields
    float view_x = 0, view_y = 0, view_width = 0, view_height = 0;  ///< the 3D view, window pixels from the top left

    /// The panels as drawn this frame (they resize from their inner edge and collapse to a
    /// title bar): the 3D view takes the rest. 0 before the first frame.
    float left_width = 0, right_width = 0;
    bool left_collapsed = false, right_collapsed = false;
    float laid_out_for_width = 0;  ///< the window width the panels were last laid out for
    float dpi_scale = 1;           ///< the monitor's content scale (fonts and sizes follow it)

    char person_filter[64] = "";        ///< the Person panel's filter box
    char morph_find[2][32] = {"", ""};  ///< the A and B pickers' find boxes
    int scrolled_to_person = -1;        ///< the list scrolls to the current person once when it changes
    /// The person thumbnails' texture tiles, from the host (the window); none headless.
    std::function<bool(int person, unsigned& texture, float& u0, float& v0, float& u1, float& v1)> thumbnail;

    FileBrowser browser;
    RecentFiles* recent = nullptr;  ///< recent files (the host owns and saves them); none headless
    bool zenity = false;            ///< the desktop's file dialog is available (zenity on PATH)
    bool show_help = false;         ///< F1 or ?: the keys and the mouse
    size_t undo_steps = 0, redo_steps = 0;
};

/// A colour packed for ImGui (IM_COL32).
unsigned imgui_colour(Colour c);
/// The emotion's colour from the one table (apathy/plot.hpp), lifted for the dark panels.
unsigned panel_colour(const std::string& emotion);

/// All panels, the heat-map legend and the error popup, for one frame (between ImGui::NewFrame
/// and ImGui::Render). The panels start at default_panel_widths' widths; the user may resize them.
void draw_ui(AppState& state, UiContext& ui);

/// Opens the file browser for a purpose, in the folder of the field's current path (or the
/// working folder); the purpose fixes the extensions listed.
void open_file_browser(UiContext& ui, FileBrowser::Purpose purpose);
/// The keys and mouse actions, one per line (the help window and the README show them).
const std::vector<std::pair<std::string, std::string>>& shortcut_list();

/// Text labels drawn over the 3D view (the headless grids use it), at pixel positions.
void draw_label(float x, float y, const std::string& text, unsigned colour = 0xFFFFFFFF);
/// The heat map's colour scale, 0 .. max mm, at the lower right of a width x height view.
void draw_heat_legend(float max_mm, float width, float height);

}  // namespace apathy::viewer
