// The panels as a window of 1280 x 720 and of 800 x 600 lays them out: Dear ImGui without a
// window or a GL context, the frame's draw lists read back (viewer/ui/layout_check.hpp says how;
// the GUI test checks the real window the same way).
#include "app_state.hpp"
#include "layout_check.hpp"
#include "sources.hpp"
#include "ui.hpp"

#include <doctest/doctest.h>
#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

using namespace apathy;
using namespace apathy::viewer;

namespace {

// The layout problems (layout_check.hpp) of the panels' frame at this window size.
std::vector<std::string> cut_widgets(AppState& state, float width, float height) {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(width, height);
    io.DeltaTime = 1.0f / 60;
    prepare_layout_check();
    unsigned char* pixels = nullptr;
    int atlas_width = 0, atlas_height = 0;
    io.Fonts->GetTexDataAsAlpha8(&pixels, &atlas_width, &atlas_height);
    UiContext ui;
    for (int frame = 0; frame < 4; ++frame) {  // panels size themselves over the first frames
        ImGui::NewFrame();
        draw_ui(state, ui);
        ImGui::Render();
    }
    std::vector<std::string> cut = layout_problems();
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
