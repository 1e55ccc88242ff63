#include "headless.hpp"

#include "imgui_headless.hpp"
#include "mesh_view.hpp"
#include "offscreen.hpp"
#include "ui.hpp"

#include "apathy/error.hpp"

#include <cstdio>
#include <vector>

namespace apathy::viewer {

Image render_state(AppState& state, int width, int height) {
    OffscreenContext context(width, height);
    MeshView view;
    update_photo_edit(state);
    view.sync(state);
    view.draw(state, 0, 0, width, height);
    if (state.display.heat_map) {
        HeadlessImGui imgui(width, height);
        imgui.begin_frame();
        draw_heat_legend(state.display.heat_max_mm, static_cast<float>(width), static_cast<float>(height));
        imgui.end_frame();
    }
    return context.read();
}

Grid parse_grid(const std::string& name) {
    if (name == "axes") return Grid::axes;
    if (name == "emotions") return Grid::emotions;
    throw InputError("unknown grid '" + name + "' (axes or emotions)");
}

Image render_grid(AppState& state, Grid grid, int cell_width, int cell_height) {
    const Model& m = *state.model;
    if (!m.star().available) throw InputError("the grids need emotion levels (this model has no point of apathy)");
    const int label_width = 110, header = 28;
    std::vector<double> columns;
    std::vector<std::string> row_names;
    if (grid == Grid::axes) {
        columns = {-3, -2, -1, 0, 1, 2, 3};
        for (int k = 0; k < axis_count(state); ++k) row_names.push_back("axis " + std::to_string(k + 1));
    } else {
        columns = {-2, -1, 0, 1, 2, 3, 4, 5, 6};
        for (const auto& line : m.star().lines) row_names.push_back(line.emotion);
    }
    const int rows = static_cast<int>(row_names.size()), cols = static_cast<int>(columns.size());
    const int width = label_width + cols * cell_width, height = header + rows * cell_height;
    OffscreenContext context(width, height);
    MeshView view;
    bool first = true;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            if (grid == Grid::axes) {
                Eigen::VectorXd axes = Eigen::VectorXd::Zero(axis_count(state));
                axes[r] = columns[static_cast<size_t>(c)];
                state.expression = m.axes_to_expression(axes);
            } else {
                state.expression = m.star().point(r, columns[static_cast<size_t>(c)]);
            }
            ++state.expression_version;
            update_photo_edit(state);
            view.sync(state);
            // GL viewports count from the bottom; row 0 is drawn at the top.
            view.draw(state, label_width + c * cell_width, height - header - (r + 1) * cell_height, cell_width, cell_height, first);
            first = false;
        }
    HeadlessImGui imgui(width, height);
    imgui.begin_frame();
    char text[64];
    for (int c = 0; c < cols; ++c) {
        std::snprintf(text, sizeof text, grid == Grid::axes ? "c = %+.0f" : "s = %+.0f", columns[static_cast<size_t>(c)]);
        draw_label(static_cast<float>(label_width + c * cell_width + cell_width / 2 - 24), 6, text);
    }
    for (int r = 0; r < rows; ++r)
        draw_label(8, static_cast<float>(header + r * cell_height + cell_height / 2 - 8), row_names[static_cast<size_t>(r)],
                   grid == Grid::emotions ? panel_colour(row_names[static_cast<size_t>(r)]) : 0xFFFFFFFF);
    draw_label(8, 6, grid == Grid::axes ? "apathy-centred axes" : "emotion lines", 0xFFB0B0B0);
    imgui.end_frame();
    return context.read();
}

}  // namespace apathy::viewer
