// The Fig. 1 panel: the training expressions in two HOSVD expression coordinates, the emotion
// lines through apathy, the current expression, with axes, ticks and a legend.
#include "ui_parts.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace apathy::viewer {
namespace {

/// A step of 1, 2 or 5 times a power of ten giving about `count` ticks over `range`.
double tick_step(double range, int count) {
    const double raw = range / std::max(1, count), power = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0})
        if (m * power >= raw) return m * power;
    return 10 * power;
}

// The plot's data window (x0..x1, y0..y1 in the coordinates dx, dy) and where it is on screen.
struct PlotView {
    int dx = 0, dy = 1;
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    ImVec2 origin, size;
    ImVec2 corner() const { return ImVec2(origin.x + size.x, origin.y + size.y); }
    ImVec2 to_screen(double x, double y) const {
        return ImVec2(origin.x + static_cast<float>((x - x0) / (x1 - x0)) * size.x,
                      origin.y + size.y - static_cast<float>((y - y0) / (y1 - y0)) * size.y);
    }
    double x_at(float px) const { return x0 + (px - origin.x) / size.x * (x1 - x0); }
    double y_at(float py) const { return y0 + (origin.y + size.y - py) / size.y * (y1 - y0); }
};

// The data window holds the training expressions, apathy and each line to 1.15 x its last level.
void fit_data_window(const Model& m, PlotView& v) {
    const Eigen::MatrixXd& U3 = m.hosvd().expression_basis;
    v.x0 = U3.col(v.dx).minCoeff(), v.x1 = U3.col(v.dx).maxCoeff(), v.y0 = U3.col(v.dy).minCoeff(), v.y1 = U3.col(v.dy).maxCoeff();
    auto include = [&](double x, double y) {
        v.x0 = std::min(v.x0, x), v.x1 = std::max(v.x1, x), v.y0 = std::min(v.y0, y), v.y1 = std::max(v.y1, y);
    };
    if (m.star().available) {
        const Eigen::VectorXd& a = m.star().apathy;
        include(a[v.dx], a[v.dy]);
        for (const auto& line : m.star().lines) {
            const double far = line.positions.back() * 1.15;
            include(a[v.dx] + far * line.direction[v.dx], a[v.dy] + far * line.direction[v.dy]);
        }
    }
    const double pad_x = 0.08 * (v.x1 - v.x0 + 1e-9), pad_y = 0.08 * (v.y1 - v.y0 + 1e-9);
    v.x0 -= pad_x, v.x1 += pad_x, v.y0 -= pad_y, v.y1 += pad_y;
}

// A click on a training dot picks that expression; elsewhere (and dragging from there) it moves
// the current expression to the mouse.
void follow_mouse(AppState& s, UiContext& ui, const PlotView& v) {
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const double mouse_x = v.x_at(mouse.x), mouse_y = v.y_at(mouse.y);
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        const double rx = 7.0 / v.size.x * (v.x1 - v.x0), ry = 7.0 / v.size.y * (v.y1 - v.y0);
        const int dot = training_dot_at(s, v.dx, v.dy, mouse_x, mouse_y, rx, ry);
        ui.plot_dragging = dot < 0;
        if (dot >= 0)
            guarded(s, [&] { set_training_expression(s, dot); });
        else
            guarded(s, [&] { set_plot_point(s, v.dx, v.dy, mouse_x, mouse_y); });
    } else if (ui.plot_dragging && ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0)) {
        guarded(s, [&] { set_plot_point(s, v.dx, v.dy, mouse_x, mouse_y); });
    }
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) ui.plot_dragging = false;
}

// The background, the ticks with their values on both axes, and the axes' names.
void draw_axes(ImDrawList* draw, const PlotView& v) {
    const ImVec2 corner = v.corner();
    draw->AddRectFilled(v.origin, corner, IM_COL32(30, 32, 36, 255));
    const ImU32 grid = IM_COL32(60, 63, 70, 255), label = IM_COL32(170, 170, 175, 255);
    char text[32];
    const double sx = tick_step(v.x1 - v.x0, 4), sy = tick_step(v.y1 - v.y0, 4);
    for (double t = std::ceil(v.x0 / sx) * sx; t <= v.x1; t += sx) {
        const float px = v.to_screen(t, v.y0).x;
        draw->AddLine(ImVec2(px, v.origin.y), ImVec2(px, corner.y), grid);
        std::snprintf(text, sizeof text, "%.2g", std::abs(t) < 1e-12 ? 0.0 : t);
        draw->AddText(ImVec2(px - ImGui::CalcTextSize(text).x / 2, corner.y + 1), label, text);
    }
    for (double t = std::ceil(v.y0 / sy) * sy; t <= v.y1; t += sy) {
        const float py = v.to_screen(v.x0, t).y;
        draw->AddLine(ImVec2(v.origin.x, py), ImVec2(corner.x, py), grid);
        std::snprintf(text, sizeof text, "%.2g", std::abs(t) < 1e-12 ? 0.0 : t);
        draw->AddText(ImVec2(v.origin.x - ImGui::CalcTextSize(text).x - 3, py - ImGui::GetFontSize() / 2), label, text);
    }
    std::snprintf(text, sizeof text, "u3[%d]", v.dx + 1);
    draw->AddText(ImVec2(corner.x - ImGui::CalcTextSize(text).x - 3, corner.y - ImGui::GetFontSize() - 2), label, text);
    std::snprintf(text, sizeof text, "u3[%d]", v.dy + 1);
    draw->AddText(ImVec2(v.origin.x + 3, v.origin.y + 2), label, text);
}

// The emotion lines from apathy, the training expressions and apathy, clipped to the plot; then
// the current expression: a white ring, or an arrow at the edge pointing to where it went.
void draw_star(ImDrawList* draw, const AppState& s, const PlotView& v) {
    const Model& m = *s.model;
    const Eigen::MatrixXd& U3 = m.hosvd().expression_basis;
    const ImVec2 corner = v.corner();
    draw->PushClipRect(v.origin, corner, true);
    if (m.star().available)
        for (const auto& line : m.star().lines) {
            const double far = line.positions.back() * 1.15;
            const Eigen::VectorXd& a = m.star().apathy;
            draw->AddLine(v.to_screen(a[v.dx], a[v.dy]),
                          v.to_screen(a[v.dx] + far * line.direction[v.dx], a[v.dy] + far * line.direction[v.dy]),
                          panel_colour(line.emotion), 1.5f);
        }
    for (int j = 0; j < m.expression_count(); ++j)
        draw->AddCircleFilled(v.to_screen(U3(j, v.dx), U3(j, v.dy)), 4, panel_colour(m.expressions[static_cast<size_t>(j)].emotion));
    if (m.star().available)
        draw->AddCircleFilled(v.to_screen(m.star().apathy[v.dx], m.star().apathy[v.dy]), 5.5f, IM_COL32(230, 40, 40, 255));
    draw->PopClipRect();
    const ImVec2 now = v.to_screen(s.expression[v.dx], s.expression[v.dy]);
    const ImVec2 inside(std::clamp(now.x, v.origin.x + 6, corner.x - 6), std::clamp(now.y, v.origin.y + 6, corner.y - 6));
    if (inside.x == now.x && inside.y == now.y) {
        draw->AddCircle(now, 7, IM_COL32(255, 255, 255, 255), 16, 2);
        return;
    }
    const float ax = now.x - inside.x, ay = now.y - inside.y, length = std::sqrt(ax * ax + ay * ay);
    const float ux = ax / length, uy = ay / length;
    draw->AddTriangleFilled(ImVec2(inside.x + 6 * ux, inside.y + 6 * uy), ImVec2(inside.x - 5 * ux - 5 * uy, inside.y - 5 * uy + 5 * ux),
                            ImVec2(inside.x - 5 * ux + 5 * uy, inside.y - 5 * uy - 5 * ux), IM_COL32(255, 255, 255, 255));
}

// The emotions' colours, apathy and the current point, wrapped to the panel's width.
void legend(const Model& m) {
    const float right_edge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    bool first = true;
    auto legend_item = [&](ImU32 colour, const char* text) {
        const float width = ImGui::CalcTextSize(text).x;
        if (!first && ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + width < right_edge) ImGui::SameLine();
        first = false;
        ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(colour), "%s", text);
    };
    if (m.star().available)
        for (const auto& line : m.star().lines) legend_item(panel_colour(line.emotion), line.emotion.c_str());
    legend_item(IM_COL32(230, 40, 40, 255), "apathy");
    legend_item(panel_colour("neutral"), "neutral");
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled(
        "white ring: now (an arrow at the edge when it is off the plot). Click a dot to pick that expression; "
        "click or drag elsewhere to move there.");
    ImGui::PopTextWrapPos();
}

}  // namespace

void plot_panel(AppState& s, UiContext& ui) {
    const Model& m = *s.model;
    if (!ImGui::CollapsingHeader("Expression space", ImGuiTreeNodeFlags_DefaultOpen)) return;
    const int dims = m.expression_rank();
    if (dims < 2) {
        caption("one expression coordinate: nothing to plot");
        return;
    }
    // Expression coordinates (rows of U3), numbered from 1 like the paper's: not the pursuit axes.
    int x_coord = ui.plot_x + 1, y_coord = ui.plot_y + 1;
    ImGui::SetNextItemWidth(70 * ui.dpi_scale);
    if (ImGui::SliderInt("x: u3 coord.", &x_coord, 1, dims)) ui.plot_x = x_coord - 1;
    if (ImGui::GetContentRegionAvail().x > 360 * ui.dpi_scale) ImGui::SameLine();
    ImGui::SetNextItemWidth(70 * ui.dpi_scale);
    if (ImGui::SliderInt("y: u3 coord.", &y_coord, 1, dims)) ui.plot_y = y_coord - 1;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("HOSVD expression coordinates u3 (not the pursuit axes of the Expression panel)");
    caption("HOSVD expression coordinates, not the pursuit axes");
    PlotView view;
    view.dx = std::clamp(ui.plot_x, 0, dims - 1), view.dy = std::clamp(ui.plot_y, 0, dims - 1);
    fit_data_window(m, view);

    const float margin_left = 34 * ui.dpi_scale, margin_bottom = 16 * ui.dpi_scale;
    const ImVec2 cursor = ImGui::GetCursorScreenPos();
    const float total_width = ImGui::GetContentRegionAvail().x, total_height = std::min(200.0f * ui.dpi_scale, total_width);
    view.origin = ImVec2(cursor.x + margin_left, cursor.y);
    view.size = ImVec2(std::max(40.0f, total_width - margin_left), std::max(40.0f, total_height - margin_bottom));
    ImGui::SetCursorScreenPos(view.origin);
    ImGui::InvisibleButton("plot", view.size);
    follow_mouse(s, ui, view);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw_axes(draw, view);
    draw_star(draw, s, view);
    ImGui::SetCursorScreenPos(ImVec2(cursor.x, view.corner().y + margin_bottom));
    ImGui::Dummy(ImVec2(0, 0));
    legend(m);
}

}  // namespace apathy::viewer
