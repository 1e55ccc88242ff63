#include "layout_check.hpp"

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace apathy::viewer {
namespace {

// The letters of one draw command that reach past its clip rectangle's sides, as one box, or an
// empty string.
std::string cut_letters(const ImDrawList& list, const ImDrawCmd& cmd, const ImVec2& white) {
    ImVec2 low(1e9f, 1e9f), high(-1e9f, -1e9f);
    for (unsigned t = 0; t + 2 < cmd.ElemCount; t += 3) {
        float left = 1e9f, right = -1e9f, top = 1e9f, bottom = -1e9f;
        bool glyph = false;  // shapes sample the atlas's white pixel, letters their glyphs
        for (unsigned k = 0; k < 3; ++k) {
            const int index = static_cast<int>(list.IdxBuffer[static_cast<int>(cmd.IdxOffset + t + k)] + cmd.VtxOffset);
            const ImVec2 p = list.VtxBuffer[index].pos, uv = list.VtxBuffer[index].uv;
            glyph |= std::abs(uv.x - white.x) > 1e-6f || std::abs(uv.y - white.y) > 1e-6f;
            left = std::min(left, p.x), right = std::max(right, p.x), top = std::min(top, p.y), bottom = std::max(bottom, p.y);
        }
        const bool outside_vertically = bottom < cmd.ClipRect.y || top > cmd.ClipRect.w;  // scrolled out of view
        if (glyph && !outside_vertically && (left < cmd.ClipRect.x - 1 || right > cmd.ClipRect.z + 1))
            low = ImVec2(std::min(low.x, left), std::min(low.y, top)), high = ImVec2(std::max(high.x, right), std::max(high.y, bottom));
    }
    if (high.x < low.x) return {};
    char text[256];
    std::snprintf(text, sizeof text, "%s: drawn at x %.0f..%.0f, y %.0f..%.0f; its clip x %.0f..%.0f",
                  list._OwnerName ? list._OwnerName : "?", low.x, high.x, low.y, high.y, cmd.ClipRect.x, cmd.ClipRect.z);
    return text;
}

}  // namespace

void prepare_layout_check() { ImGui::GetStyle().AntiAliasedLinesUseTex = false; }

std::vector<std::string> layout_problems() {
    std::vector<std::string> problems;
    const ImDrawData* data = ImGui::GetDrawData();
    if (!data) return {"no frame was rendered"};
    const ImVec2 white = ImGui::GetIO().Fonts->TexUvWhitePixel;
    for (int l = 0; l < data->CmdListsCount; ++l)
        for (const ImDrawCmd& cmd : data->CmdLists[l]->CmdBuffer) {
            std::string cut = cut_letters(*data->CmdLists[l], cmd, white);
            if (!cut.empty()) problems.push_back(std::move(cut));
        }
    for (ImGuiWindow* window : GImGui->Windows) {
        if (!window->WasActive || window->Hidden) continue;
        const float past = window->DC.CursorMaxPos.x - window->InnerClipRect.Max.x;
        if (past > 1.5f)
            problems.push_back(std::string(window->Name) + ": a widget reaches " + std::to_string(past) + " px past the right edge");
    }
    return problems;
}

}  // namespace apathy::viewer
