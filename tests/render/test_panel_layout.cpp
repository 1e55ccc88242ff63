// The panels as a window of 1280 x 720 and of 800 x 600 lays them out: Dear ImGui without a
// window or a GL context, the frame's draw lists read back. A label cut by its panel's edge (and
// with it any button or checkbox whose label it is) has letters past the horizontal edge of their
// clip rectangle: ImGui trims only the text it clips on purpose (a field's, a slider's), so every
// letter must lie within it. Frames, separators and highlights reach past it by design.
#include "app_state.hpp"
#include "sources.hpp"
#include "ui.hpp"

#include <doctest/doctest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

using namespace apathy;
using namespace apathy::viewer;

namespace {

// The draw commands of one frame whose letters reach past their clip rectangle's left or right edge.
std::vector<std::string> cut_widgets(AppState& state, float width, float height) {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(width, height);
    io.DeltaTime = 1.0f / 60;
    ImGui::GetStyle().AntiAliasedLinesUseTex = false;  // lines from the white pixel too, not the atlas's line rows
    unsigned char* pixels = nullptr;
    int atlas_width = 0, atlas_height = 0;
    io.Fonts->GetTexDataAsAlpha8(&pixels, &atlas_width, &atlas_height);
    UiContext ui;
    std::vector<std::string> cut;
    for (int frame = 0; frame < 4; ++frame) {  // panels size themselves over the first frames
        ImGui::NewFrame();
        draw_ui(state, ui);
        ImGui::Render();
    }
    const ImDrawData* data = ImGui::GetDrawData();
    const ImVec2 white = io.Fonts->TexUvWhitePixel;
    for (int l = 0; l < data->CmdListsCount; ++l) {
        const ImDrawList* list = data->CmdLists[l];
        for (const ImDrawCmd& cmd : list->CmdBuffer) {
            // The letters' triangles that reach past the clip rectangle's sides, as one box.
            ImVec2 low(1e9f, 1e9f), high(-1e9f, -1e9f);
            for (unsigned t = 0; t + 2 < cmd.ElemCount; t += 3) {
                float left = 1e9f, right = -1e9f, top = 1e9f, bottom = -1e9f;
                bool glyph = false;  // shapes sample the atlas's white pixel, letters their glyphs
                for (unsigned k = 0; k < 3; ++k) {
                    const int index = static_cast<int>(list->IdxBuffer[static_cast<int>(cmd.IdxOffset + t + k)] + cmd.VtxOffset);
                    const ImVec2 p = list->VtxBuffer[index].pos, uv = list->VtxBuffer[index].uv;
                    glyph |= std::abs(uv.x - white.x) > 1e-6f || std::abs(uv.y - white.y) > 1e-6f;
                    left = std::min(left, p.x), right = std::max(right, p.x), top = std::min(top, p.y), bottom = std::max(bottom, p.y);
                }
                const bool outside_vertically = bottom < cmd.ClipRect.y || top > cmd.ClipRect.w;  // scrolled out of view
                if (glyph && !outside_vertically && (left < cmd.ClipRect.x - 1 || right > cmd.ClipRect.z + 1))
                    low = ImVec2(std::min(low.x, left), std::min(low.y, top)),
                    high = ImVec2(std::max(high.x, right), std::max(high.y, bottom));
            }
            if (high.x >= low.x) {
                char text[256];
                std::snprintf(text, sizeof text, "%s: drawn at x %.0f..%.0f, y %.0f..%.0f; its clip x %.0f..%.0f",
                              list->_OwnerName ? list->_OwnerName : "?", low.x, high.x, low.y, high.y, cmd.ClipRect.x, cmd.ClipRect.z);
                cut.push_back(text);
            }
        }
    }
    // A widget wholly past the edge is not drawn at all; it still moves its window's furthest
    // cursor (what the window's content would need) past the inner clip rectangle.
    for (ImGuiWindow* window : GImGui->Windows) {
        if (!window->WasActive || window->Hidden) continue;
        const float past = window->DC.CursorMaxPos.x - window->InnerClipRect.Max.x;
        if (past > 1.5f)
            cut.push_back(std::string(window->Name) + ": a widget reaches " + std::to_string(past) + " px past the right edge");
    }
    ImGui::DestroyContext();
    return cut;
}

}  // namespace

TEST_CASE("panels at 1280 x 720 and 800 x 600: no widget or label reaches past its panel's edge") {
    AppState state = make_state(std::make_shared<const Model>(train_on_data("builtin")), "builtin");
    const std::string photo = "/usr/share/doc/libdlib19.1/examples/faces/2008_001322.jpg";
    if (face_detection_available() && std::filesystem::exists(photo)) {  // the Fit photo panel open and fitted too
        open_photo(state, photo);
        fit_photo(state);
        REQUIRE(state.error.empty());
        state.photo.textured = true;
    } else {
        MESSAGE("no dlib or example photos: the Fit photo panel is checked closed");
    }
    for (const auto& [width, height] : {std::pair{1280.0f, 720.0f}, std::pair{800.0f, 600.0f}}) {
        CAPTURE(width);
        const std::vector<std::string> cut = cut_widgets(state, width, height);
        for (const std::string& c : cut) MESSAGE(c);
        CHECK(cut.empty());
    }
}
