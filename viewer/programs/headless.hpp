#pragma once
// Headless rendering shared by apathy-render and the snapshot tests: one state to one image,
// and the paper's figure grids.
#include "app_state.hpp"
#include "framebuffer.hpp"

#include <string>

namespace apathy::viewer {

/// Renders the state's mesh (no panels) at width x height through OSMesa.
Image render_state(AppState& state, int width, int height);

enum class Grid { axes, emotions };
Grid parse_grid(const std::string& name);

/// The paper's Fig. 3 (rows: apathy-centred axes; columns: -3 .. +3 standard deviations from
/// apathy) or Fig. 4 (rows: emotions; columns: strength -2 .. 6 through apathy at 0), each cell
/// width x height, labelled. The state gives the person, camera and display options.
Image render_grid(AppState& state, Grid grid, int cell_width, int cell_height);

}  // namespace apathy::viewer
