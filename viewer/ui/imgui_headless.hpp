#pragma once
// Dear ImGui without a window: a fixed display size, its OpenGL 3 renderer drawing into the
// current (OSMesa) context. Used for labels and legends in headless images.
namespace apathy::viewer {

class HeadlessImGui {
public:
    HeadlessImGui(int width, int height);
    ~HeadlessImGui();
    HeadlessImGui(const HeadlessImGui&) = delete;
    HeadlessImGui& operator=(const HeadlessImGui&) = delete;
    void begin_frame();
    void end_frame();  ///< renders the frame's draw lists into the current framebuffer
};

}  // namespace apathy::viewer
