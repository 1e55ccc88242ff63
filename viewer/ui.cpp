#include "ui.hpp"

#include "apathy/face_detection.hpp"

#include "apathy/error.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace apathy::viewer {
namespace {

constexpr float kLeftWidth = 330, kRightWidth = 340;

// The same colour map as shaders/mesh.frag ("turbo"), for the legend.
ImU32 turbo(float t) {
    t = std::clamp(t, 0.0f, 1.0f);
    const float r = 0.13572138f + t * (4.61539260f + t * (-42.66032258f + t * (132.13108234f + t * (-152.94239396f + t * 59.28637943f))));
    const float g = 0.09140261f + t * (2.19418839f + t * (4.84296658f + t * (-14.18503333f + t * (4.27729857f + t * 2.82956604f))));
    const float b = 0.10667330f + t * (12.64194608f + t * (-60.58204836f + t * (110.36276771f + t * (-89.90310912f + t * 27.34824973f))));
    return ImGui::ColorConvertFloat4ToU32(ImVec4(std::clamp(r, 0.f, 1.f), std::clamp(g, 0.f, 1.f), std::clamp(b, 0.f, 1.f), 1));
}

// Runs an action; a failure becomes the window's error message and the state stays as it was.
template <typename F>
void guarded(AppState& s, F&& action) {
    AppState before = s;
    try {
        action();
    } catch (const std::exception& e) {
        s = before;
        s.error = e.what();
    }
}

void expression_panel(AppState& s) {
    const Model& m = *s.model;
    if (!ImGui::CollapsingHeader("Expression", ImGuiTreeNodeFlags_DefaultOpen)) return;
    if (!m.star.available) {
        ImGui::TextWrapped("This model has no emotion levels: no point of apathy, lines or axes.");
    } else {
        ImGui::TextDisabled("apathy-centred axes (projection pursuit)");
        for (int k = 0; k < axis_count(s); ++k) {
            float lo, hi;
            axis_range(s, k, lo, hi);
            float value = static_cast<float>(axis_value(s, k));
            char label[32];
            std::snprintf(label, sizeof label, "axis %d", k + 1);
            if (ImGui::SliderFloat(label, &value, lo, hi, "%.2f")) guarded(s, [&] { set_axis(s, k, value); });
        }
        ImGui::Separator();
        std::vector<const char*> names;
        for (const auto& line : m.star.lines) names.push_back(line.emotion.c_str());
        int emotion = s.emotion;
        if (ImGui::Combo("emotion", &emotion, names.data(), static_cast<int>(names.size())))
            guarded(s, [&] { set_emotion_strength(s, emotion, s.strength); });
        float strength = s.strength;
        if (ImGui::SliderFloat("strength", &strength, -4.0f, 8.0f, "%.2f"))
            guarded(s, [&] { set_emotion_strength(s, s.emotion, strength); });
        ImGui::PushTextWrapPos(0);
        ImGui::TextDisabled("0 apathy, 1..4 training levels, >4 beyond, <0 the conjugate expression");
        ImGui::PopTextWrapPos();
        if (ImGui::Button("apathy")) guarded(s, [&] { set_apathy(s); });
        ImGui::SameLine();
        if (m.neutral_index() >= 0 && ImGui::Button("neutral")) guarded(s, [&] { set_neutral(s); });
        for (size_t k = 0; k < m.star.lines.size(); ++k) {
            ImGui::PushID(static_cast<int>(k));
            ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(emotion_color(m.star.lines[k].emotion)), "%-9s",
                               m.star.lines[k].emotion.c_str());
            for (size_t i = 0; i < m.star.lines[k].levels.size(); ++i) {
                ImGui::SameLine();
                char label[8];
                std::snprintf(label, sizeof label, "%d", m.star.lines[k].levels[i]);
                if (ImGui::SmallButton(label)) guarded(s, [&] { set_training_expression(s, m.star.lines[k].expressions[i]); });
            }
            ImGui::PopID();
        }
        const StarReading r = current_reading(s);
        if (r.apathy_distance < 1e-9)
            ImGui::Text("now: at the point of apathy");
        else if (r.line >= 0)
            ImGui::Text("now: %s at strength %.2f (off its line by %.3f)", m.star.lines[static_cast<size_t>(r.line)].emotion.c_str(),
                        r.strength, r.distance);
    }
}

void person_panel(AppState& s, UiContext& ui) {
    const Model& m = *s.model;
    if (!ImGui::CollapsingHeader("Person", ImGuiTreeNodeFlags_DefaultOpen)) return;
    int current = -1;
    if (s.person_weights.size() == m.person_count()) {
        Eigen::Index arg;
        if (s.person_weights.maxCoeff(&arg) > 0.999) current = static_cast<int>(arg);
    }
    if (ImGui::BeginListBox("##persons", ImVec2(-1, 90))) {
        for (int p = 0; p < m.person_count(); ++p)
            if (ImGui::Selectable(m.persons[static_cast<size_t>(p)].c_str(), p == current)) guarded(s, [&] { select_person(s, p); });
        ImGui::EndListBox();
    }
    std::vector<const char*> ids;
    for (const auto& id : m.persons) ids.push_back(id.c_str());
    int a = s.morph_a, b = s.morph_b;
    float t = s.morph_t;
    ImGui::SetNextItemWidth(90);
    bool changed = ImGui::Combo("A", &a, ids.data(), static_cast<int>(ids.size()));
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    changed |= ImGui::Combo("B", &b, ids.data(), static_cast<int>(ids.size()));
    changed |= ImGui::SliderFloat("A to B", &t, 0, 1, "%.2f");
    if (changed) guarded(s, [&] { morph_persons(s, a, b, t); });
    if (ImGui::Button("random person")) guarded(s, [&] { random_person(s, ui.random_seed++); });
    if (s.person_weights.size() == m.person_count() && ImGui::TreeNode("mix of persons")) {
        for (int p = 0; p < m.person_count(); ++p) {
            if (s.person_weights[p] <= 0 && p != current && p >= 8) continue;  // show the first 8 and those in use
            float w = static_cast<float>(s.person_weights[p]);
            if (ImGui::SliderFloat(m.persons[static_cast<size_t>(p)].c_str(), &w, 0, 1, "%.2f"))
                guarded(s, [&] { set_person_weight(s, p, w); });
        }
        ImGui::TreePop();
    }
}

void plot_panel(AppState& s, UiContext& ui) {
    const Model& m = *s.model;
    if (!ImGui::CollapsingHeader("Expression space", ImGuiTreeNodeFlags_DefaultOpen)) return;
    const int dims = m.expression_rank();
    if (dims < 2) {
        ImGui::TextDisabled("one expression coordinate: nothing to plot");
        return;
    }
    ImGui::SetNextItemWidth(80);
    ImGui::SliderInt("x", &ui.plot_x, 0, dims - 1);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    ImGui::SliderInt("y", &ui.plot_y, 0, dims - 1);
    const int dx = std::clamp(ui.plot_x, 0, dims - 1), dy = std::clamp(ui.plot_y, 0, dims - 1);
    // Extent of the training expressions, the apathy point and the current expression.
    const Eigen::MatrixXd& U3 = m.hosvd.expression_basis;
    double x0 = U3.col(dx).minCoeff(), x1 = U3.col(dx).maxCoeff(), y0 = U3.col(dy).minCoeff(), y1 = U3.col(dy).maxCoeff();
    if (m.star.available) {
        x0 = std::min(x0, m.star.apathy[dx]), x1 = std::max(x1, m.star.apathy[dx]);
        y0 = std::min(y0, m.star.apathy[dy]), y1 = std::max(y1, m.star.apathy[dy]);
    }
    const double pad_x = 0.15 * (x1 - x0 + 1e-9), pad_y = 0.15 * (y1 - y0 + 1e-9);
    x0 -= pad_x, x1 += pad_x, y0 -= pad_y, y1 += pad_y;
    const ImVec2 size(ImGui::GetContentRegionAvail().x, 230);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("plot", size);
    auto to_screen = [&](double x, double y) {
        return ImVec2(origin.x + static_cast<float>((x - x0) / (x1 - x0)) * size.x,
                      origin.y + size.y - static_cast<float>((y - y0) / (y1 - y0)) * size.y);
    };
    if (ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {  // click or drag sets the expression
        const ImVec2 mouse = ImGui::GetIO().MousePos;
        const double x = x0 + (mouse.x - origin.x) / size.x * (x1 - x0), y = y0 + (origin.y + size.y - mouse.y) / size.y * (y1 - y0);
        guarded(s, [&] { set_plot_point(s, dx, dy, x, y); });
    }
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y), IM_COL32(30, 32, 36, 255));
    if (m.star.available)
        for (const auto& line : m.star.lines) {
            const double far = line.positions.back() * 1.15;
            draw->AddLine(to_screen(m.star.apathy[dx], m.star.apathy[dy]),
                          to_screen(m.star.apathy[dx] + far * line.direction[dx], m.star.apathy[dy] + far * line.direction[dy]),
                          emotion_color(line.emotion), 1.5f);
        }
    for (int j = 0; j < m.expression_count(); ++j)
        draw->AddCircleFilled(to_screen(U3(j, dx), U3(j, dy)), 4, emotion_color(m.expressions[static_cast<size_t>(j)].emotion));
    if (m.star.available) draw->AddCircleFilled(to_screen(m.star.apathy[dx], m.star.apathy[dy]), 5.5f, IM_COL32(230, 40, 40, 255));
    const ImVec2 now = to_screen(s.expression[dx], s.expression[dy]);
    draw->AddCircle(now, 7, IM_COL32(255, 255, 255, 255), 16, 2);
    ImGui::TextDisabled("red: apathy; white ring: now; click or drag to move");
}

void view_panel(AppState& s, UiContext& ui) {
    if (!ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) return;
    if (ImGui::Button("reset")) s.camera.front();
    ImGui::SameLine();
    if (ImGui::Button("front")) s.camera.front();
    ImGui::SameLine();
    if (ImGui::Button("side")) s.camera.side();
    ImGui::SameLine();
    if (ImGui::Button("3/4")) s.camera.three_quarter();
    ImGui::Checkbox("wireframe", &s.display.wireframe);
    ImGui::SameLine();
    ImGui::Checkbox("landmarks", &s.display.landmarks);
    ImGui::SameLine();
    if (ImGui::Checkbox("heat map", &s.display.heat_map)) s.expression_dirty = true;
    if (s.display.heat_map) ImGui::SliderFloat("scale (mm)", &s.display.heat_max_mm, 0.5f, 30.0f, "%.1f");
    ImGui::TextDisabled("%.0f fps; left drag orbit, right drag pan, wheel zoom", ui.fps);
}

// A text field bound to a path string.
void path_field(const char* label, std::string& path) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, "%s", path.c_str());
    if (ImGui::InputText(label, buffer, sizeof buffer)) path = buffer;
}

void export_panel(AppState& s, UiContext& ui) {
    (void)s;
    if (!ImGui::CollapsingHeader("Export", ImGuiTreeNodeFlags_DefaultOpen)) return;
    path_field("png", ui.paths.screenshot);
    if (ImGui::Button("screenshot (S)")) ui.requests.screenshot = true;
    ImGui::SameLine();
    ImGui::Checkbox("with UI", &ui.requests.screenshot_with_ui);
    path_field("obj", ui.paths.mesh);
    if (ImGui::Button("export mesh")) ui.requests.export_obj = true;
    path_field("glb", ui.paths.gltf);
    if (ImGui::Button("export glTF blendshapes")) ui.requests.export_gltf = true;
    ImGui::SameLine();
    ImGui::Checkbox("with axes", &ui.requests.gltf_axes);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the current person's apathy face, one morph target per emotion (weight 1 = strength 4),\nand with axes the apathy-centred pursuit axes too");
    path_field("scene", ui.paths.scene);
    if (ImGui::Button("save scene")) ui.requests.save_scene = true;
    path_field("open", ui.paths.load);
    if (ImGui::Button("open model / scene")) ui.requests.load = true;
    ImGui::Checkbox("replace existing files", &ui.paths.replace_existing);
    if (!s.status.empty()) ImGui::TextWrapped("%s", s.status.c_str());
}

void photo_panel(AppState& s, UiContext& ui) {
    if (!ImGui::CollapsingHeader("Fit photo", s.photo.points.cols() ? ImGuiTreeNodeFlags_DefaultOpen : 0)) return;
    path_field("photo", ui.photo_path);
    path_field(".pts", ui.photo_points_path);
    if (ui.photo_points_path.empty() && !face_detection_available()) ImGui::TextDisabled("no dlib in this build: give a .pts file");
    if (ImGui::Button("open photo")) open_photo(s, ui.photo_path, ui.photo_points_path);
    if (s.photo.points.cols() == 0) return;
    ImGui::SameLine();
    if (ImGui::Button("fit")) fit_photo(s);
    if (s.photo.faces.size() > 1) {  // the detector's faces, most confident first
        char label[96];
        const FaceBox& chosen = s.photo.faces[static_cast<size_t>(s.photo.face)];
        std::snprintf(label, sizeof label, "face %d (confidence %.2f)", s.photo.face, chosen.confidence);
        if (ImGui::BeginCombo("face", label)) {
            for (int i = 0; i < static_cast<int>(s.photo.faces.size()); ++i) {
                const FaceBox& f = s.photo.faces[static_cast<size_t>(i)];
                std::snprintf(label, sizeof label, "face %d: %.2f, %dx%d at %d,%d", i, f.confidence, f.width, f.height, f.left, f.top);
                if (ImGui::Selectable(label, i == s.photo.face)) choose_photo_face(s, i);
            }
            ImGui::EndCombo();
        }
    }
    ImGui::Text("%d landmarks (%s)", static_cast<int>(s.photo.points.cols()), s.photo.points_from.c_str());
    if (!s.photo.fitted) return;
    ImGui::Checkbox("show over the photo", &s.photo.shown);
    ImGui::SameLine();
    if (ImGui::Checkbox("textured", &s.photo.textured) && s.photo.textured) s.photo.edit = false;
    if (ImGui::Checkbox("edit the photo (the sliders change it)", &s.photo.edit)) {
        s.photo.edited_stale = true;
        if (s.photo.edit) s.photo.textured = false;
    }
    if (s.photo.edit) {
        path_field("edited", ui.paths.edited_photo);
        if (ImGui::Button("export edited photo")) ui.requests.export_edited_photo = true;
    }
    const Eigen::Vector3d angles = s.photo.camera.yaw_pitch_roll();
    ImGui::Text("yaw %.1f  pitch %.1f  roll %.1f deg", angles[0], angles[1], angles[2]);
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
        list->AddCircleFilled(ImVec2(left + static_cast<float>(s.photo.points(0, i)) * scale, top + static_cast<float>(s.photo.points(1, i)) * scale),
                              2.5f, IM_COL32(40, 220, 60, 255));
}

}  // namespace

unsigned emotion_color(const std::string& emotion) {
    if (emotion == "anger") return IM_COL32(40, 70, 190, 255);
    if (emotion == "disgust") return IM_COL32(240, 140, 30, 255);
    if (emotion == "fear") return IM_COL32(235, 215, 40, 255);
    if (emotion == "happiness") return IM_COL32(160, 90, 210, 255);
    if (emotion == "sadness") return IM_COL32(60, 170, 80, 255);
    if (emotion == "surprise") return IM_COL32(110, 200, 240, 255);
    return IM_COL32(150, 150, 150, 255);
}

void draw_label(float x, float y, const std::string& text, unsigned color) {
    ImGui::GetForegroundDrawList()->AddText(ImVec2(x, y), color, text.c_str());
}

void draw_heat_legend(float max_mm, float width, float height) {
    ImDrawList* draw = ImGui::GetForegroundDrawList();
    const float w = 200, h = 14, x = width - w - 24, y = height - 44;
    for (int i = 0; i < 50; ++i)
        draw->AddRectFilled(ImVec2(x + w * i / 50, y), ImVec2(x + w * (i + 1) / 50 + 1, y + h), turbo(i / 49.0f));
    char text[64];
    std::snprintf(text, sizeof text, "0 mm   distance from apathy   %.1f mm", max_mm);
    draw->AddText(ImVec2(x - 10, y + h + 3), IM_COL32(230, 230, 230, 255), text);
}

void draw_ui(AppState& s, UiContext& ui) {
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
    ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(kLeftWidth, display.y), ImGuiCond_Always);
    ImGui::Begin("apathy", nullptr, fixed);
    ImGui::TextDisabled("%s", s.model_source.c_str());
    ImGui::Text("%d persons x %d expressions, %d vertices", s.model->person_count(), s.model->expression_count(),
                s.model->vertex_count());
    expression_panel(s);
    person_panel(s, ui);
    ImGui::End();

    ImGui::SetNextWindowPos(ImVec2(display.x - kRightWidth, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(kRightWidth, display.y), ImGuiCond_Always);
    ImGui::Begin("view & export", nullptr, fixed);
    plot_panel(s, ui);
    view_panel(s, ui);
    photo_panel(s, ui);
    export_panel(s, ui);
    ImGui::End();
    draw_photo_landmarks(s, ui);

    if (s.display.heat_map) draw_heat_legend(s.display.heat_max_mm, display.x - kRightWidth, display.y);
    if (!s.error.empty()) ImGui::OpenPopup("error");
    if (ImGui::BeginPopupModal("error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextWrapped("%s", s.error.c_str());
        if (ImGui::Button("OK")) {
            s.error.clear();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
}

}  // namespace apathy::viewer
