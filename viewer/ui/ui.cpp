#include "ui_parts.hpp"

#include "heat_colours.hpp"

#include "apathy/emotions.hpp"
#include "apathy/face_detection.hpp"

#include "apathy/error.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

namespace apathy::viewer {
namespace {

// The heat map's colour at t, from the shader's table, for the legend.
ImU32 legend_colour(float t) {
    const std::array<float, 3> c = heat_colour(t);
    return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], 1));
}

void expression_panel(AppState& s, UiContext& ui) {
    const Model& m = *s.model;
    if (!ImGui::CollapsingHeader("Expression", ImGuiTreeNodeFlags_DefaultOpen)) return;
    if (!m.star().available) {
        ImGui::TextWrapped("This model has no emotion levels: no point of apathy, lines or axes.");
        return;
    }
    caption("apathy-centred axes (projection pursuit)");
    // A see-through handle, so the number under it stays legible, and a tick at apathy (0), which
    // the symmetric ranges put in the middle of every slider.
    ImVec4 grab = ImGui::GetStyleColorVec4(ImGuiCol_SliderGrab), active = ImGui::GetStyleColorVec4(ImGuiCol_SliderGrabActive);
    grab.w = 0.45f, active.w = 0.7f;
    ImGui::PushStyleColor(ImGuiCol_SliderGrab, grab);
    ImGui::PushStyleColor(ImGuiCol_SliderGrabActive, active);
    for (int k = 0; k < axis_count(s); ++k) {
        float lo, hi;
        axis_range(s, k, lo, hi);
        float value = static_cast<float>(axis_value(s, k));
        char label[32];
        std::snprintf(label, sizeof label, "axis %d", k + 1);
        const bool moved = ImGui::SliderFloat(label, &value, lo, hi, "%.2f");
        const ImVec2 top = ImGui::GetItemRectMin();
        const float middle = top.x + 0.5f * ImGui::CalcItemWidth(), height = ImGui::GetFrameHeight();
        ImGui::GetWindowDrawList()->AddLine(ImVec2(middle, top.y + 2), ImVec2(middle, top.y + 0.3f * height), IM_COL32(255, 255, 255, 110));
        ImGui::GetWindowDrawList()->AddLine(ImVec2(middle, top.y + 0.7f * height), ImVec2(middle, top.y + height - 2),
                                            IM_COL32(255, 255, 255, 110));
        if (moved) guarded(s, [&] { set_axis(s, k, value); });
    }
    ImGui::PopStyleColor(2);
    caption("Ctrl+click a slider to type a value");
    ImGui::Separator();
    std::vector<const char*> names;
    for (const auto& line : m.star().lines) names.push_back(line.emotion.c_str());
    int emotion = s.emotion;
    if (ImGui::Combo("emotion", &emotion, names.data(), static_cast<int>(names.size())))
        guarded(s, [&] { set_emotion_strength(s, emotion, s.strength); });
    float strength = s.strength;
    // A drag of 0.01 per pixel: a level is 100 pixels (a slider over -4..8 moved 0.06 a pixel).
    if (ImGui::DragFloat("strength", &strength, 0.01f, -4.0f, 8.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp))
        guarded(s, [&] { set_emotion_strength(s, s.emotion, strength); });
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("drag: 0.01 per pixel (Shift faster, Alt slower)\nCtrl+click or double-click: type a value");
    ImGui::PushTextWrapPos(0);
    caption("0 apathy, 1..4 training levels, >4 beyond, <0 the conjugate expression; drag, or Ctrl+click to type");
    ImGui::PopTextWrapPos();
    if (ImGui::Button("apathy")) guarded(s, [&] { set_apathy(s); });
    ImGui::SameLine();
    if (m.neutral_index() >= 0 && ImGui::Button("neutral")) guarded(s, [&] { set_neutral(s); });
    for (size_t k = 0; k < m.star().lines.size(); ++k) {
        ImGui::PushID(static_cast<int>(k));
        ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(panel_colour(m.star().lines[k].emotion)), "%-9s",
                           m.star().lines[k].emotion.c_str());
        for (size_t i = 0; i < m.star().lines[k].levels.size(); ++i) {
            ImGui::SameLine();
            char label[8];
            std::snprintf(label, sizeof label, "%d", m.star().lines[k].levels[i]);
            if (ImGui::SmallButton(label)) guarded(s, [&] { set_training_expression(s, m.star().lines[k].expressions[i]); });
        }
        ImGui::PopID();
    }
    const StarReading r = current_reading(s);
    ImGui::PushTextWrapPos(0);
    if (r.line >= 0) ImGui::TextUnformatted(reading_text(r).c_str());
    ImGui::PopTextWrapPos();
    (void)ui;
}

// The persons' list (with thumbnails in the window), filtered; it scrolls to a person another
// action picked.
void person_list(AppState& s, UiContext& ui, int current) {
    const Model& m = *s.model;
    const std::vector<int> shown = persons_matching(m, ui.person_filter);
    const float row = (ui.thumbnail ? 44.0f : ImGui::GetTextLineHeight()) * ui.dpi_scale;
    if (ImGui::BeginListBox("##persons", ImVec2(-1, std::min(5.2f * (row + 4), 260.0f * ui.dpi_scale)))) {
        ImGuiListClipper clipper;
        clipper.Begin(static_cast<int>(shown.size()), row + ImGui::GetStyle().ItemSpacing.y);
        const bool scroll = current >= 0 && current != ui.scrolled_to_person;
        if (scroll) {  // another action picked this person: bring the row into view once
            const auto at = std::find(shown.begin(), shown.end(), current);
            if (at != shown.end())
                ImGui::SetScrollY(static_cast<float>(at - shown.begin()) * (row + ImGui::GetStyle().ItemSpacing.y) - row);
            ui.scrolled_to_person = current;
        }
        while (clipper.Step())
            for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
                const int p = shown[static_cast<size_t>(i)];
                ImGui::PushID(p);
                const ImVec2 top = ImGui::GetCursorScreenPos();
                if (ImGui::Selectable("##row", p == current, 0, ImVec2(0, row))) {
                    guarded(s, [&] { select_person(s, p); });
                    ui.scrolled_to_person = p;
                }
                unsigned texture;
                float u0, v0, u1, v1;
                float text_x = top.x + 4;
                if (ui.thumbnail && ui.thumbnail(p, texture, u0, v0, u1, v1)) {
                    ImGui::GetWindowDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture)), top,
                                                         ImVec2(top.x + row, top.y + row), ImVec2(u0, v0), ImVec2(u1, v1));
                    text_x = top.x + row + 8;
                }
                ImGui::GetWindowDrawList()->AddText(ImVec2(text_x, top.y + (row - ImGui::GetTextLineHeight()) / 2),
                                                    ImGui::GetColorU32(ImGuiCol_Text), m.persons[static_cast<size_t>(p)].c_str());
                ImGui::PopID();
            }
        ImGui::EndListBox();
    }
    if (shown.empty()) caption("no person matches the filter");
}

// The A and B pickers and the slider between them. A and B show which persons the morph blends;
// after a pick, mix or random they say "-".
void morph_pickers(AppState& s, UiContext& ui, int current) {
    const Model& m = *s.model;
    std::vector<const char*> ids;
    for (const auto& id : m.persons) ids.push_back(id.c_str());
    const bool morphing = shows_morph(s);
    int a = s.morph_a, b = s.morph_b;
    float t = s.morph_t;
    bool changed = false;
    // Each picker opens with a find box under the keyboard: "50" and Enter picks p050.
    // Two pickers and their labels share the panel's width.
    const ImGuiStyle& style = ImGui::GetStyle();
    const float picker_width = std::min(
        90 * ui.dpi_scale,
        (ImGui::GetContentRegionAvail().x - 2 * (ImGui::CalcTextSize("A").x + style.ItemInnerSpacing.x) - style.ItemSpacing.x) / 2);
    auto person_combo = [&](const char* label, int& index, char* find, size_t find_size) {
        ImGui::SetNextItemWidth(std::max(40.0f, picker_width));
        const bool valid = index >= 0 && index < m.person_count();
        if (ImGui::BeginCombo(label, valid && (morphing || index == current) ? ids[static_cast<size_t>(index)] : "-",
                              ImGuiComboFlags_HeightLarge)) {
            if (ImGui::IsWindowAppearing()) {
                find[0] = '\0';
                ImGui::SetKeyboardFocusHere();
            }
            ImGui::SetNextItemWidth(-1);
            const bool enter = ImGui::InputTextWithHint("##find", "find", find, find_size, ImGuiInputTextFlags_EnterReturnsTrue);
            const std::vector<int> found = persons_matching(m, find);
            for (const int p : found)
                if (ImGui::Selectable(ids[static_cast<size_t>(p)], p == index)) index = p, changed = true;
            if (found.empty()) caption("no person matches");
            if (enter && !found.empty()) {
                index = found.front(), changed = true;
                ImGui::CloseCurrentPopup();
            }
            ImGui::EndCombo();
        }
    };
    person_combo("A", a, ui.morph_find[0], sizeof ui.morph_find[0]);
    ImGui::SameLine();
    person_combo("B", b, ui.morph_find[1], sizeof ui.morph_find[1]);
    changed |= ImGui::SliderFloat("A to B", &t, 0, 1, "%.2f");
    if (changed) guarded(s, [&] { morph_persons(s, std::max(a, 0), std::max(b, 0), t); });
}

// The mix of persons: the heaviest weights' sliders.
void person_mix(AppState& s) {
    const Model& m = *s.model;
    if (ImGui::TreeNode("mix of persons")) {
        if (s.person_weights.size() != m.person_count()) {
            ImGui::PushTextWrapPos(0);
            caption("a random person is not a mix of the training persons: pick one to mix from");
            ImGui::PopTextWrapPos();
        } else {
            // The persons in the mix, heaviest first, then the first few others to add.
            std::vector<int> order(static_cast<size_t>(m.person_count()));
            std::iota(order.begin(), order.end(), 0);
            std::stable_sort(order.begin(), order.end(),
                             [&](int x, int y) { return std::abs(s.person_weights[x]) > std::abs(s.person_weights[y]); });
            int listed = 0;
            for (int p : order) {
                if (listed >= 10) break;
                ++listed;
                float w = static_cast<float>(s.person_weights[p]);
                if (ImGui::SliderFloat(m.persons[static_cast<size_t>(p)].c_str(), &w, 0, 1, "%.3f"))
                    guarded(s, [&] { set_person_weight(s, p, w); });
            }
            caption("the 10 heaviest weights; they always sum to one");
        }
        ImGui::TreePop();
    }
}

void person_panel(AppState& s, UiContext& ui) {
    if (!ImGui::CollapsingHeader("Person", ImGuiTreeNodeFlags_DefaultOpen)) return;
    const int current = shown_training_person(s);
    ImGui::TextWrapped("current: %s", person_text(s).c_str());
    ImGui::SetNextItemWidth(-1);
    ImGui::InputTextWithHint("##filter", "filter persons (e.g. p01)", ui.person_filter, sizeof ui.person_filter);
    person_list(s, ui, current);
    morph_pickers(s, ui, current);
    if (ImGui::Button("random person")) guarded(s, [&] { random_person(s, ui.random_seed++); });
    person_mix(s);
}

void view_panel(AppState& s, UiContext& ui) {
    if (!ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) return;
    if (ImGui::Button("reset (F)")) reset_view(s);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("front view, framed on the face, pan undone");
    same_line_if_fits(button_width("front"));
    if (ImGui::Button("front")) s.camera.front();
    same_line_if_fits(button_width("side"));
    if (ImGui::Button("side")) s.camera.side();
    same_line_if_fits(button_width("3/4"));
    if (ImGui::Button("3/4")) s.camera.three_quarter();
    ImGui::Checkbox("wireframe", &s.display.wireframe);
    same_line_if_fits(checkbox_width("landmarks"));
    ImGui::Checkbox("landmarks", &s.display.landmarks);
    same_line_if_fits(checkbox_width("heat map"));
    ImGui::Checkbox("heat map", &s.display.heat_map);
    if (s.display.heat_map) ImGui::SliderFloat("scale (mm)", &s.display.heat_max_mm, 0.5f, 30.0f, "%.1f");
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("%.0f fps. Left drag: orbit, right drag: pan, wheel: zoom, F1: all keys", ui.fps);
    ImGui::PopTextWrapPos();
}

// A text field bound to a path string.
void path_field(const char* label, std::string& path) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, "%s", path.c_str());
    if (ImGui::InputText(label, buffer, sizeof buffer)) path = buffer;
    // A path longer than its field shows whole on hover.
    if (ImGui::IsItemHovered() && !ImGui::IsItemActive() && ImGui::CalcTextSize(path.c_str()).x > ImGui::GetItemRectSize().x * 0.6f)
        ImGui::SetTooltip("%s", path.c_str());
}

void export_panel(AppState& s, UiContext& ui) {
    (void)s;
    if (!ImGui::CollapsingHeader("Export", ImGuiTreeNodeFlags_DefaultOpen)) return;
    path_field("png", ui.paths.screenshot);
    if (ImGui::Button("screenshot (S)")) ui.requests.screenshot = true;
    same_line_if_fits(checkbox_width("with UI"));
    ImGui::Checkbox("with UI", &ui.requests.screenshot_with_ui);
    path_field("obj", ui.paths.mesh);
    if (ImGui::Button("export mesh")) ui.requests.export_obj = true;
    path_field("glb", ui.paths.gltf);
    if (ImGui::Button("export glTF blendshapes")) ui.requests.export_gltf = true;
    same_line_if_fits(checkbox_width("with axes"));
    ImGui::Checkbox("with axes", &ui.requests.gltf_axes);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "the current person's apathy face, one morph target per emotion (weight 1 = strength 4),\nand with axes the apathy-centred "
            "pursuit axes too");
    path_field("scene", ui.paths.scene);
    if (ImGui::Button("save scene")) ui.requests.save_scene = true;
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled(ui.paths.replace_existing ? "each export replaces its file"
                                                  : "each export writes a new numbered file: apathy-0001.png, apathy-0002.png, ...");
    ImGui::PopTextWrapPos();
    ImGui::Checkbox("replace existing files", &ui.paths.replace_existing);
    ImGui::Separator();
    path_field("open", ui.paths.load);
    if (ImGui::Button("open model / scene")) ui.requests.load = true;
    same_line_if_fits(button_width("browse"));
    browse_button(ui, FileBrowser::Purpose::open_model);
}

// Which camera the fit uses; auto fits both and keeps the pinhole where the face is near the lens.
void camera_combo(AppState& s) {
    const CameraModel current = s.photo.fit_options.camera;
    if (!ImGui::BeginCombo("camera", camera_model_name(current))) return;
    for (CameraModel m : {CameraModel::automatic, CameraModel::orthographic, CameraModel::pinhole})
        if (ImGui::Selectable(camera_model_name(m), m == current)) set_photo_camera(s, m);
    ImGui::EndCombo();
}

void photo_panel(AppState& s, UiContext& ui) {
    if (!ImGui::CollapsingHeader("Fit photo", s.photo.points.cols() ? ImGuiTreeNodeFlags_DefaultOpen : 0)) return;
    path_field("photo", ui.photo_path);
    browse_button(ui, FileBrowser::Purpose::open_photo);
    path_field(".pts", ui.photo_points_path);
    browse_button(ui, FileBrowser::Purpose::open_points);
    if (ui.photo_points_path.empty() && !face_detection_available()) caption("no dlib in this build: give a .pts file");
    if (ImGui::Button("open photo")) {
        open_photo(s, ui.photo_path, ui.photo_points_path);
        if (s.error.empty() && ui.recent) ui.recent->add(ui.photo_path);
    }
    if (s.photo.points.cols() == 0) return;
    ImGui::SameLine();
    if (ImGui::Button("fit")) fit_photo(s);
    if (s.photo.faces.size() > 1) {  // the detector's faces, most confident first
        char label[96];
        const FaceBox& chosen = s.photo.faces[static_cast<size_t>(s.photo.face)];
        std::snprintf(label, sizeof label, "face %d (%.2f)", s.photo.face, chosen.confidence);
        if (ImGui::BeginCombo("face", label)) {
            for (int i = 0; i < static_cast<int>(s.photo.faces.size()); ++i) {
                const FaceBox& f = s.photo.faces[static_cast<size_t>(i)];
                std::snprintf(label, sizeof label, "face %d: %.2f, %dx%d at %d,%d", i, f.confidence, f.width, f.height, f.left, f.top);
                if (ImGui::Selectable(label, i == s.photo.face)) choose_photo_face(s, i);
            }
            ImGui::EndCombo();
        }
    }
    ImGui::TextWrapped("%d landmarks (%s)", static_cast<int>(s.photo.points.cols()), s.photo.points_from.c_str());
    camera_combo(s);
    if (!s.photo.fitted) return;
    ImGui::Checkbox("show over the photo", &s.photo.shown);
    same_line_if_fits(checkbox_width("textured"));
    if (ImGui::Checkbox("textured", &s.photo.textured) && s.photo.textured) s.photo.edit = false;
    if (ImGui::Checkbox("edit the photo", &s.photo.edit)) {
        s.photo.edited_stale = true;
        if (s.photo.edit) s.photo.textured = false;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("the photo itself, changed by the sliders (Fig. 7)");
    if (s.photo.edit) {
        path_field("edited", ui.paths.edited_photo);
        if (ImGui::Button("export edited photo")) ui.requests.export_edited_photo = true;
    }
    const Eigen::Vector3d angles = s.photo.camera.yaw_pitch_roll();
    ImGui::TextWrapped("yaw %.1f  pitch %.1f  roll %.1f deg", angles[0], angles[1], angles[2]);
    if (s.photo.camera.perspective())
        ImGui::TextWrapped("pinhole camera: focal length %.0f px, %.0f mm away", s.photo.camera.focal_px(), s.photo.camera.distance);
    else
        ImGui::TextWrapped("orthographic camera (far from the lens)");
    ImGui::Text("reprojection error %.2f px", s.photo.reprojection_error_px);
    ImGui::TextWrapped("The sliders go on from the fitted face.");
}

// The photo's landmarks (green) over the view, where the photo is letterboxed into it.
void draw_photo_landmarks(const AppState& s, const UiContext& ui) {
    if (!s.photo.shown || s.photo.edit || s.photo.image.width == 0 || ui.view_width <= 0) return;
    const float scale = std::min(ui.view_width / s.photo.image.width, ui.view_height / s.photo.image.height);
    const float left = ui.view_x + (ui.view_width - s.photo.image.width * scale) / 2;
    const float top = ui.view_y + (ui.view_height - s.photo.image.height * scale) / 2;
    ImDrawList* list = ImGui::GetBackgroundDrawList();
    for (Eigen::Index i = 0; i < s.photo.points.cols(); ++i)
        list->AddCircleFilled(
            ImVec2(left + static_cast<float>(s.photo.points(0, i)) * scale, top + static_cast<float>(s.photo.points(1, i)) * scale), 2.5f,
            IM_COL32(40, 220, 60, 255));
}

}  // namespace

unsigned imgui_colour(Colour c) { return IM_COL32(c.r, c.g, c.b, c.a); }

unsigned panel_colour(const std::string& emotion) { return imgui_colour(lifted(emotion_colour(emotion))); }

void draw_label(float x, float y, const std::string& text, unsigned colour) {
    ImGui::GetForegroundDrawList()->AddText(ImVec2(x, y), colour, text.c_str());
}

void draw_heat_legend(float max_mm, float width, float height) {
    ImDrawList* draw = ImGui::GetForegroundDrawList();
    const float w = 200, h = 14, x = width - w - 24, y = height - 44;
    for (int i = 0; i < 50; ++i)
        draw->AddRectFilled(ImVec2(x + w * i / 50, y), ImVec2(x + w * (i + 1) / 50 + 1, y + h), legend_colour(i / 49.0f));
    char text[64];
    std::snprintf(text, sizeof text, "0 mm   distance from apathy   %.1f mm", max_mm);
    draw->AddText(ImVec2(x - 10, y + h + 3), IM_COL32(230, 230, 230, 255), text);
}

// The last action's result ("saved ...", "wrote ...", "fitted: ..."), along the bottom of the view
// between the panels, where it is seen whichever panel the action came from.
// (Left of the heat map's legend, when it is shown.)
void draw_status(const std::string& status, const UiContext& ui, bool legend) {
    const float wrap = ui.view_width - 24 - (legend ? 250.0f : 0.0f);
    if (status.empty() || wrap < 40) return;
    ImDrawList* draw = ImGui::GetForegroundDrawList();
    ImFont* font = ImGui::GetFont();
    const float size = ImGui::GetFontSize();
    const ImVec2 extent = font->CalcTextSizeA(size, FLT_MAX, wrap, status.c_str());
    const ImVec2 at(ui.view_x + 12, ui.view_y + ui.view_height - extent.y - 14);
    draw->AddRectFilled(ImVec2(at.x - 6, at.y - 4), ImVec2(at.x + extent.x + 6, at.y + extent.y + 4), IM_COL32(20, 22, 26, 210), 4);
    draw->AddText(font, size, at, IM_COL32(235, 235, 235, 255), status.c_str(), nullptr, wrap);
}

float button_width(const char* label) { return ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x; }

float checkbox_width(const char* label) {
    return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label, nullptr, true).x;
}

void same_line_if_fits(float width) {
    const float edge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    if (ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + width <= edge) ImGui::SameLine();
}

void caption(const char* text) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("%s", text);
    ImGui::PopTextWrapPos();
}

void default_panel_widths(float width, float& left, float& right) {
    left = std::clamp(0.27f * width, 220.0f, 330.0f);
    right = std::clamp(0.27f * width, 220.0f, 340.0f);
}

/// The error as a dialog wide enough to read: wrapped text, closed by OK, Enter or Esc.
void error_popup(AppState& s, const ImVec2& display) {
    if (!s.error.empty()) {
        s.status.clear();  // a "saved ..." beside an error would contradict it
        if (!ImGui::IsPopupOpen("Error")) ImGui::OpenPopup("Error");
    }
    ImGui::SetNextWindowSize(ImVec2(std::min(560.0f, display.x - 40), 0), ImGuiCond_Always);
    ImGui::SetNextWindowPos(ImVec2(display.x / 2, display.y / 2), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings)) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextUnformatted(s.error.c_str());
        ImGui::PopTextWrapPos();
        ImGui::Spacing();
        const bool key = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)) ||
                         ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter)) ||
                         ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_KeyPadEnter));
        if (ImGui::Button("OK", ImVec2(120, 0)) || key || s.error.empty()) {
            s.error.clear();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
}

void draw_ui(AppState& s, UiContext& ui) {
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    float left, right;
    default_panel_widths(display.x / ui.dpi_scale, left, right);
    left *= ui.dpi_scale, right *= ui.dpi_scale;
    // Panels resize from their inner edge (within a third of the window each) and collapse to
    // their title bar; the 3D view takes what they leave.
    const ImVec2 min_size(std::min(180.0f * ui.dpi_scale, display.x / 3), display.y),
        max_size(std::max(display.x * 0.4f, min_size.x), display.y);
    const ImGuiWindowFlags panel = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings;
    // A new window width lays the panels out afresh for it; otherwise the user's widths stay.
    const bool new_width = ui.laid_out_for_width != display.x;
    ui.laid_out_for_width = display.x;
    const ImGuiCond size_cond = new_width ? ImGuiCond_Always : ImGuiCond_FirstUseEver;
    ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(left, display.y), size_cond);
    ImGui::SetNextWindowSizeConstraints(min_size, max_size);
    ui.left_collapsed = !ImGui::Begin("apathy", nullptr, panel);
    ui.left_width = ImGui::GetWindowWidth();
    ImGui::PushItemWidth(-72 * ui.dpi_scale);  // widgets leave room for their labels at any panel width
    if (!ui.left_collapsed) {
        ImGui::TextDisabled("%s", s.model_source.c_str());
        ImGui::PushTextWrapPos(0);
        ImGui::Text("%d persons x %d expressions, %d vertices", s.model->person_count(), s.model->expression_count(),
                    s.model->vertex_count());
        ImGui::Text("ranks L2 = %d, L3 = %d by %s", s.model->person_rank(), s.model->expression_rank(), s.model->rank_reason.rule.c_str());
        same_line_if_fits(ImGui::CalcTextSize("(why?)").x);
        ImGui::TextDisabled("(why?)");
        // Why: a long line (how the cross-validation chose), on hover.
        if (ImGui::IsItemHovered() && !s.model->rank_reason.summary.empty()) {
            ImGui::BeginTooltip();
            ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30);
            ImGui::TextUnformatted(s.model->rank_reason.summary.c_str());
            ImGui::PopTextWrapPos();
            ImGui::EndTooltip();
        }
        ImGui::PopTextWrapPos();
        ImGui::BeginDisabled(ui.undo_steps == 0);
        if (ImGui::SmallButton("undo")) ui.requests.undo = true;
        ImGui::EndDisabled();
        same_line_if_fits(button_width("redo"));
        ImGui::BeginDisabled(ui.redo_steps == 0);
        if (ImGui::SmallButton("redo")) ui.requests.redo = true;
        ImGui::EndDisabled();
        same_line_if_fits(button_width("keys (F1)"));
        if (ImGui::SmallButton("keys (F1)")) ui.show_help = !ui.show_help;
        expression_panel(s, ui);
        person_panel(s, ui);
    }
    ImGui::PopItemWidth();
    ImGui::End();

    // The right panel stays anchored to the window's right edge as it resizes from its left one.
    const float right_width = ui.right_width > 0 && !new_width ? std::clamp(ui.right_width, min_size.x, max_size.x) : right;
    ImGui::SetNextWindowPos(ImVec2(display.x - right_width, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(right, display.y), size_cond);
    ImGui::SetNextWindowSizeConstraints(min_size, max_size);
    ui.right_collapsed = !ImGui::Begin("view & export", nullptr, panel);
    ui.right_width = ImGui::GetWindowWidth();
    ImGui::PushItemWidth(-72 * ui.dpi_scale);
    if (!ui.right_collapsed) {
        plot_panel(s, ui);
        view_panel(s, ui);
        photo_panel(s, ui);
        export_panel(s, ui);
    }
    ImGui::PopItemWidth();
    ImGui::End();
    draw_photo_landmarks(s, ui);
    file_browser_window(s, ui);
    help_window(ui);

    if (s.display.heat_map) draw_heat_legend(s.display.heat_max_mm, display.x - (ui.right_collapsed ? 0 : ui.right_width), display.y);
    draw_status(s.status, ui, s.display.heat_map);
    error_popup(s, display);
}

}  // namespace apathy::viewer
