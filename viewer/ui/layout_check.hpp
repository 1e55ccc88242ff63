#pragma once
// Whether the frame just rendered cut a widget or a label at its panel's edge: read from Dear
// ImGui's own draw lists and windows, so the headless layout test and the real window (the
// viewer's --check-layout, run by the GUI test at 1280 x 720 and 800 x 600) check the same way.
#include <string>
#include <vector>

namespace apathy::viewer {

/// Call before the first frame: lines drawn from the white pixel rather than the font atlas's
/// line rows, so that every triangle sampling the atlas elsewhere is a letter.
void prepare_layout_check();

/// After ImGui::Render(): one line per draw command whose letters reach past the left or right
/// edge of their clip rectangle (ImGui trims only text it clips on purpose, a field's or a
/// slider's, so every letter must lie within it), and per window whose widest widget reaches past
/// its right edge (a widget wholly past the edge is not drawn, but still moves the cursor).
std::vector<std::string> layout_problems();

}  // namespace apathy::viewer
