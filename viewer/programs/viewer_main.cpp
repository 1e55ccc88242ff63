// apathy-viewer: the interactive face-morphing viewer (GLFW window, OpenGL 3.3 core, Dear ImGui).
#include "files.hpp"
#include "framebuffer.hpp"
#include "history.hpp"
#include "layout_check.hpp"
#include "mesh_view.hpp"
#include "requests.hpp"
#include "thumbnails.hpp"
#include "ui.hpp"

#include "startup.hpp"

#include "apathy/error.hpp"
#include "exit_codes.hpp"

#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

using namespace apathy;
using namespace apathy::viewer;

namespace {

float g_scroll = 0;  // wheel steps since the last frame (GLFW reports them by callback)
// Window events seen (input, resizes, exposes): the loop redraws for a moment after each one and
// sleeps in glfwWaitEvents otherwise.
unsigned g_events = 0;

// Key presses since the last frame, counted by GLFW's key callback: a tap shorter than a frame
// still counts once, and a held key does not repeat (polling saw neither).
struct KeyPresses {
    int screenshot = 0;
    bool frame = false, toggle_ui = false, help = false, undo = false, redo = false, open = false, quit = false;
    bool dismiss = false;  // Esc or Enter: close the error dialog (or the help, or the file browser)
};
KeyPresses g_keys;
// Where each mouse button went down: a drag is measured from there, never from a jump before it.
double g_press_x[3] = {0, 0, 0}, g_press_y[3] = {0, 0, 0};
bool g_pressed[3] = {false, false, false};

// Keys pressed and released within one batch of events, a tap shorter than a frame: ImGui 1.86's
// backend finds them up again when the frame starts, and a quick Enter in a value field or a quick
// Ctrl+A in a path field was lost. The loop holds them down for one frame (TapHold).
std::vector<int> g_pressed_this_batch, g_tapped;

void note_tap(int key, int action) {
    if (key < 0 || key >= 512) return;  // ImGui 1.86 keeps 512 key states
    if (action == GLFW_PRESS) g_pressed_this_batch.push_back(key);
    if (action == GLFW_RELEASE && std::find(g_pressed_this_batch.begin(), g_pressed_this_batch.end(), key) != g_pressed_this_batch.end())
        g_tapped.push_back(key);
}

void on_key(GLFWwindow*, int key, int, int action, int mods) {
    ++g_events;
    note_tap(key, action);
    const bool ctrl = mods & GLFW_MOD_CONTROL, shift = mods & GLFW_MOD_SHIFT;
    if (action == GLFW_REPEAT && ctrl && (key == GLFW_KEY_Z || key == GLFW_KEY_Y)) action = GLFW_PRESS;  // held undo repeats
    if (action != GLFW_PRESS) return;
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantTextInput) return;  // typing in a field
    if (ctrl) {
        if (key == GLFW_KEY_Z) (shift ? g_keys.redo : g_keys.undo) = true;
        if (key == GLFW_KEY_Y) g_keys.redo = true;
        if (key == GLFW_KEY_O) g_keys.open = true;
        if (key == GLFW_KEY_Q) g_keys.quit = true;
        return;
    }
    if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_ENTER || key == GLFW_KEY_KP_ENTER) g_keys.dismiss = true;
    if (key == GLFW_KEY_S) ++g_keys.screenshot;
    if (key == GLFW_KEY_F) g_keys.frame = true;
    if (key == GLFW_KEY_H) g_keys.toggle_ui = true;
    if (key == GLFW_KEY_F1 || (key == GLFW_KEY_SLASH && shift)) g_keys.help = true;
}

void on_mouse_button(GLFWwindow* window, int button, int action, int) {
    ++g_events;
    if (button < 0 || button > 2 || action != GLFW_PRESS) return;
    glfwGetCursorPos(window, &g_press_x[button], &g_press_y[button]);
    g_pressed[button] = true;
}

// Holds the keys tapped within one batch of events down through the frame that follows, and lets
// them go before the next batch, so ImGui sees each tap as a press and then a release.
class TapHold {
public:
    void before_events() {
        ImGuiIO& io = ImGui::GetIO();
        for (const int key : held_) io.KeysDown[key] = false;
        if (!held_.empty()) update_modifiers(io);
        held_.clear();
        g_pressed_this_batch.clear();
        g_tapped.clear();
    }
    void after_events() {
        if (g_tapped.empty()) return;
        ImGuiIO& io = ImGui::GetIO();
        for (const int key : g_tapped)
            if (!io.KeysDown[key]) {  // up again: pressed and released in this batch (not pressed again)
                io.KeysDown[key] = true;
                held_.push_back(key);
            }
        update_modifiers(io);
    }

private:
    static void update_modifiers(ImGuiIO& io) {
        io.KeyCtrl = io.KeysDown[GLFW_KEY_LEFT_CONTROL] || io.KeysDown[GLFW_KEY_RIGHT_CONTROL];
        io.KeyShift = io.KeysDown[GLFW_KEY_LEFT_SHIFT] || io.KeysDown[GLFW_KEY_RIGHT_SHIFT];
        io.KeyAlt = io.KeysDown[GLFW_KEY_LEFT_ALT] || io.KeysDown[GLFW_KEY_RIGHT_ALT];
        io.KeySuper = io.KeysDown[GLFW_KEY_LEFT_SUPER] || io.KeysDown[GLFW_KEY_RIGHT_SUPER];
    }
    std::vector<int> held_;
};

/// The window's pixels as drawn so far, to a PNG: every screenshot of the program goes through here.
void save_window(int width, int height, const std::string& path, Existing existing) {
    write_png(read_framebuffer(width, height), path, existing);
}

/// True when zenity (the desktop's file dialog) is on PATH.
bool have_zenity() { return std::system("command -v zenity >/dev/null 2>&1") == 0; }

// The 3D view is the part of the window between the panels (or all of it without the UI), in
// window or framebuffer pixels (`pixel_ratio` = framebuffer / window width).
void view_rect(const AppState& s, const UiContext& ui, int width, float pixel_ratio, int& x, int& w) {
    float left = 0, right = 0;
    if (s.display.show_ui) {
        float default_left, default_right;
        default_panel_widths(static_cast<float>(width) / pixel_ratio / ui.dpi_scale, default_left, default_right);
        left = ui.left_collapsed ? 0 : (ui.left_width > 0 ? ui.left_width : default_left * ui.dpi_scale);
        right = ui.right_collapsed ? 0 : (ui.right_width > 0 ? ui.right_width : default_right * ui.dpi_scale);
    }
    x = static_cast<int>(left * pixel_ratio);
    w = std::max(1, width - static_cast<int>((left + right) * pixel_ratio));
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__) || (defined(__has_feature) && __has_feature(address_sanitizer))
// The sanitizer build (scripts/test-sanitizers.sh): Mesa's GLX driver, which GLFW loads, is
// unloaded before LeakSanitizer reports at exit, so its allocations can be neither attributed nor
// suppressed. Leaks are checked for the same renderer and state code through OSMesa instead.
extern "C" int __lsan_is_turned_off() { return 1; }
#endif

namespace {

struct ViewerOptions {
    StartOptions start;
    std::string screenshot;  ///< --screenshot: render this PNG after `frames` frames and exit
    int frames = 3;
    bool after_thumbnails = false;   ///< --frames count from the frame every person's thumbnail is in
    bool check_layout = false;       ///< with --screenshot: report widgets cut at a panel's edge
    int width = 1280, height = 720;  ///< --size
    bool force = false;              ///< replace --screenshot's PNG
    std::string photo, photo_points;
    bool fit_photo_now = false;
};

// The window's frame loop: input, panels, the face, the panels' requests, one frame at a time.
class ViewerWindow {
public:
    ViewerWindow(GLFWwindow* window, AppState state, const ViewerOptions& options)
        : window_(window),
          state_(std::move(state)),
          options_(options),
          recent_(RecentFiles::default_store()),
          frames_left_(options.frames) {
        ui_.photo_path = options.photo;  // the panel shows what --photo opened
        ui_.photo_points_path = options.photo_points;
        ui_.recent = &recent_;
        ui_.zenity = have_zenity();
        ui_.thumbnail = [this](int p, unsigned& t, float& u0, float& v0, float& u1, float& v1) {
            return thumbnails_.tile(p, t, u0, v0, u1, v1);
        };
    }

    // Until the window closes, or --screenshot is written: the exit code.
    int run() {
        while (!glfwWindowShouldClose(window_)) {
            wait_for_events();
            // The frame rate the view panel shows is of the frames' own work: at rest the loop
            // sleeps between frames, and the time asleep is not slowness.
            const auto frame_start = std::chrono::steady_clock::now();
            follow_content_scale();
            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            glfwGetFramebufferSize(window_, &fb_w_, &fb_h_);
            glfwGetWindowSize(window_, &win_w_, &win_h_);
            read_mouse();
            apply_keys();
            // Undo, redo and opening before the panels and again after them (for their buttons),
            // so the panels, the face and a screenshot pressed with them all show the result.
            apply_edits(state_, ui_.requests, ui_.paths, history_, &recent_);
            draw_panels();
            apply_edits(state_, ui_.requests, ui_.paths, history_, &recent_);
            update_face();
            draw_frame();
            carry_out_requests();
            const bool counting = !options_.after_thumbnails || thumbnails_.all_made() || !state_.display.show_ui;
            if (!options_.screenshot.empty() && counting && --frames_left_ <= 0) return write_screenshot_and_exit();
            glfwSwapBuffers(window_);
            ui_.fps = 1.0f / std::max(1e-3f, std::chrono::duration<float>(std::chrono::steady_clock::now() - frame_start).count());
        }
        return 0;
    }

private:
    // At rest when nothing changes: the loop sleeps in glfwWaitEvents until an event comes. After
    // each event it draws on for a moment, since ImGui settles over frames (hover and active
    // states, a closing modal's dimming fades out over about 0.2 s), and while work is under way
    // (redraws_: the first frames, the person thumbnails).
    void wait_for_events() {
        using namespace std::chrono;
        const unsigned events_before = g_events;
        taps_.before_events();
        if (options_.screenshot.empty() && redraws_ <= 0 && !user_at_work())
            glfwWaitEvents();
        else
            glfwPollEvents();
        taps_.after_events();
        if (g_events != events_before) last_event_ = steady_clock::now();
        redraws_ = std::max(redraws_ - 1, 0);
    }

    // An event in the last half second: the user is at work (and the loop draws on meanwhile).
    bool user_at_work() const { return std::chrono::steady_clock::now() - last_event_ < std::chrono::milliseconds(500); }

    // Fonts and sizes follow the monitor's content scale (a DPI change moves the window).
    void follow_content_scale() {
        float scale_x = 1, scale_y = 1;
        glfwGetWindowContentScale(window_, &scale_x, &scale_y);
        if (scale_x > 0 && std::abs(scale_x - applied_scale_) > 1e-3f) {
            ImGui::GetStyle().ScaleAllSizes(scale_x / applied_scale_);
            ImGui::GetIO().FontGlobalScale = scale_x;
            applied_scale_ = ui_.dpi_scale = scale_x;
        }
    }

    // Drags orbit (left) and pan (right, middle) the camera, the wheel zooms, unless ImGui has the mouse.
    void read_mouse() {
        double mx, my;
        glfwGetCursorPos(window_, &mx, &my);
        const int buttons[3] = {GLFW_MOUSE_BUTTON_LEFT, GLFW_MOUSE_BUTTON_RIGHT, GLFW_MOUSE_BUTTON_MIDDLE};
        for (int i = 0; i < 3; ++i) {
            const bool down = glfwGetMouseButton(window_, buttons[i]) == GLFW_PRESS;
            if ((down && !was_down_[i]) || g_pressed[i]) {  // a new press: the drag starts where it went down
                last_x_ = g_pressed[i] ? g_press_x[i] : mx;
                last_y_ = g_pressed[i] ? g_press_y[i] : my;
            }
            was_down_[i] = down;
            g_pressed[i] = false;
        }
        if (!ImGui::GetIO().WantCaptureMouse) {
            const float dx = static_cast<float>(mx - last_x_), dy = static_cast<float>(my - last_y_);
            if (was_down_[0]) state_.camera.orbit(dx, dy);
            if (was_down_[1] || was_down_[2]) state_.camera.pan(dx, dy, static_cast<float>(win_h_));
            if (g_scroll != 0) state_.camera.zoom(g_scroll);
        }
        g_scroll = 0;
        last_x_ = mx;
        last_y_ = my;
    }

    void apply_keys() {
        const KeyPresses keys = g_keys;
        g_keys = KeyPresses{};
        // The keys ask what the panels' buttons ask: one path for each action.
        if (keys.screenshot > 0) ui_.requests.screenshot = true;
        ui_.requests.undo = ui_.requests.undo || keys.undo;
        ui_.requests.redo = ui_.requests.redo || keys.redo;
        if (keys.toggle_ui) state_.display.show_ui = !state_.display.show_ui;
        if (keys.frame) reset_view(state_);
        if (keys.help) ui_.show_help = !ui_.show_help;
        if (keys.open) open_file_browser(ui_, FileBrowser::Purpose::open_model);
        if (keys.quit) glfwSetWindowShouldClose(window_, GLFW_TRUE);
        if (keys.dismiss) {  // the frontmost thing closes: the error, else the help, else the browser
            if (!state_.error.empty())
                state_.error.clear();
            else if (ui_.show_help)
                ui_.show_help = false;
            else
                ui_.browser.open = false;
        }
        extra_screenshots_ = std::max(0, keys.screenshot - 1);  // two taps within one frame: two files
    }

    void draw_panels() {
        int vx, vw;
        view_rect(state_, ui_, win_w_, 1.0f, vx, vw);
        ui_.view_x = static_cast<float>(vx), ui_.view_y = 0;
        ui_.view_width = static_cast<float>(vw), ui_.view_height = static_cast<float>(win_h_);
        ui_.undo_steps = history_.undo_steps();
        ui_.redo_steps = history_.redo_steps();
        const ImGuiIO& io = ImGui::GetIO();
        if (state_.display.show_ui)
            draw_ui(state_, ui_);
        else if (state_.display.heat_map)
            draw_heat_legend(state_.display.heat_max_mm, io.DisplaySize.x, io.DisplaySize.y);
        ImGui::Render();
    }

    // A slider drag updates the mesh in the same frame. Person thumbnails for 30 ms a frame while
    // the user is at work and 200 ms otherwise, until all
    // are made (then the loop idles again). The first frame only starts them off (their meshes
    // and shapes are made on another thread), so the window shows the face as soon as it can.
    void update_face() {
        update_photo_edit(state_);
        try {
            view_.sync(state_);
        } catch (const Error& e) {
            state_.error = e.what();
        }
        if (state_.display.show_ui && thumbnails_.update(state_.model, std::chrono::milliseconds(user_at_work() ? 30 : 200)))
            redraws_ = std::max(redraws_, 2);
    }

    // The face between the panels, then the panels over it; a screenshot without the panels is
    // taken between the two.
    void draw_frame() {
        const float pixel_ratio = win_w_ > 0 ? static_cast<float>(fb_w_) / static_cast<float>(win_w_) : 1.0f;
        int vx, vw;
        view_rect(state_, ui_, fb_w_, pixel_ratio, vx, vw);
        glViewport(0, 0, fb_w_, fb_h_);
        glClearColor(0.16f, 0.17f, 0.19f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        view_.draw(state_, vx, 0, vw, fb_h_, false);
        if (ui_.requests.screenshot && !ui_.requests.screenshot_with_ui) {
            try {
                save_screenshots();
            } catch (const Error& e) {
                state_.error = error_text(e);
            }
            ui_.requests.screenshot = false;
        }
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    }

    void save_screenshots() {
        do {
            const std::string written = write_numbered(ui_.paths.screenshot, ui_.paths.existing(),
                                                       [&](const std::string& path, Existing e) { save_window(fb_w_, fb_h_, path, e); });
            state_.status = "saved " + written;
        } while (extra_screenshots_-- > 0);
    }

    // After the frame: a screenshot with the panels, the file exports, the undo step.
    void carry_out_requests() {
        if (ui_.requests.screenshot) {
            try {
                save_screenshots();
            } catch (const Error& e) {
                state_.error = error_text(e);
            }
        }
        write_exports(state_, ui_.requests, ui_.paths);
        // A whole drag is one undo step: the face is recorded once the mouse is released.
        if (!ImGui::IsAnyMouseDown()) history_.commit(state_);
    }

    int write_screenshot_and_exit() {
        try {
            save_window(fb_w_, fb_h_, options_.screenshot, options_.force ? Existing::replace : Existing::keep);
            std::cout << "wrote " << options_.screenshot << " (" << fb_w_ << "x" << fb_h_ << ")\n";
            if (options_.check_layout) {  // the frame just drawn, at the window's real size
                const std::vector<std::string> problems = layout_problems();
                for (const std::string& p : problems)
                    std::cerr << "apathy-viewer: layout at " << win_w_ << "x" << win_h_ << ": " << p << "\n";
                std::cout << "layout at " << win_w_ << "x" << win_h_ << ": " << problems.size() << " widgets cut\n";
                return problems.empty() ? 0 : 1;
            }
            return 0;
        } catch (const Error& e) {
            std::cerr << "apathy-viewer: " << e.what() << "\n";
            return cli::exit_code_of(e);
        }
    }

    GLFWwindow* window_;
    AppState state_;
    const ViewerOptions& options_;
    MeshView view_;
    PersonThumbnails thumbnails_;
    History history_;
    RecentFiles recent_;
    UiContext ui_;
    int fb_w_ = 0, fb_h_ = 0, win_w_ = 0, win_h_ = 0;  // this frame's framebuffer and window sizes
    double last_x_ = 0, last_y_ = 0;
    bool was_down_[3] = {false, false, false};
    float applied_scale_ = 1;
    int frames_left_, redraws_ = 3, extra_screenshots_ = 0;
    std::chrono::steady_clock::time_point last_event_ = std::chrono::steady_clock::now();
    TapHold taps_;
};

// WIDTHxHEIGHT within 320x240..8192x8192.
bool parse_size(const std::string& text, int& width, int& height) {
    char x = 0, rest = 0;
    return std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &rest) == 3 && x == 'x' && width >= 320 && height >= 240 &&
           width <= 8192 && height <= 8192;
}

// Parses the command line: an exit code when the program should stop (help, a bad option).
std::optional<int> parse_options(int argc, char** argv, ViewerOptions& o) {
    CLI::App app{"apathy-viewer: explore a star-shaped tensor face model live", "apathy-viewer"};
    add_start_options(app, o.start);
    app.add_option("--screenshot", o.screenshot, "Render the full window with its UI to this PNG and exit");
    app.add_option("--frames", o.frames, "Frames to render before --screenshot (default 3)")->check(CLI::Range(1, 1000));
    app.add_flag("--after-thumbnails", o.after_thumbnails,
                 "With --screenshot: count --frames from the frame every person's thumbnail is made");
    app.add_option("--photo", o.photo, "Open a photo in the Fit photo panel (its landmarks found with dlib)");
    app.add_option("--photo-landmarks", o.photo_points, "The photo's 68 landmarks as a .pts file instead");
    app.add_flag("--fit-photo", o.fit_photo_now, "Fit the photo at start");
    app.add_flag("--force", o.force, "With --screenshot: replace the PNG if it exists (without it that is an error)");
    app.add_flag("--check-layout", o.check_layout,
                 "With --screenshot: list every widget or label its panel cuts off in that frame, and exit 1 if there is one");
    app.add_option_function<std::string>(
           "--size", [&o](const std::string& text) { parse_size(text, o.width, o.height); },
           "The window's size, WIDTHxHEIGHT (default 1280x720)")
        ->check([](const std::string& text) {
            int w = 0, h = 0;
            return parse_size(text, w, h) ? std::string() : std::string("expected WIDTHxHEIGHT, 320x240 to 8192x8192");
        });
    return parse_command_line(app, argc, argv, "apathy-viewer");
}

// The state the window opens on, with --photo opened (and fitted with --fit-photo).
AppState initial_state(const ViewerOptions& o) {
    if (!o.screenshot.empty()) refuse_existing({o.screenshot}, o.force ? Existing::replace : Existing::keep);
    AppState state = start_state(o.start);
    if (!o.photo.empty()) {
        open_photo(state, o.photo, o.photo_points);
        if (!state.error.empty()) throw InputError(state.error);
        if (o.fit_photo_now) fit_photo(state);
        if (!state.error.empty()) throw InputError(state.error);
    }
    return state;
}

// An OpenGL 3.3 core window with Dear ImGui on it, or nullptr and why not.
GLFWwindow* open_window(int width, int height, bool check_layout, std::string& why_not) {
    if (!glfwInit()) {
        why_not = "no display (GLFW could not initialise; try xvfb-run, or apathy-render)";
        return nullptr;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
    GLFWwindow* window = glfwCreateWindow(width, height, "apathy", nullptr, nullptr);
    if (!window) {
        why_not = "could not open an OpenGL 3.3 core window";
        glfwTerminate();
        return nullptr;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(1);
    glfwSetScrollCallback(window, [](GLFWwindow*, double, double dy) { g_scroll += static_cast<float>(dy), ++g_events; });
    glfwSetKeyCallback(window, on_key);
    glfwSetMouseButtonCallback(window, on_mouse_button);
    // Every other event that can change what the window shows wakes the loop too.
    glfwSetCharCallback(window, [](GLFWwindow*, unsigned) { ++g_events; });
    glfwSetCursorPosCallback(window, [](GLFWwindow*, double, double) { ++g_events; });
    glfwSetCursorEnterCallback(window, [](GLFWwindow*, int) { ++g_events; });
    glfwSetWindowFocusCallback(window, [](GLFWwindow*, int) { ++g_events; });
    glfwSetWindowSizeCallback(window, [](GLFWwindow*, int, int) { ++g_events; });
    glfwSetFramebufferSizeCallback(window, [](GLFWwindow*, int, int) { ++g_events; });
    glfwSetWindowRefreshCallback(window, [](GLFWwindow*) { ++g_events; });
    glfwSetWindowContentScaleCallback(window, [](GLFWwindow*, float, float) { ++g_events; });

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    if (check_layout) prepare_layout_check();
    ImGui_ImplGlfw_InitForOpenGL(window, true);  // chains the callbacks above
    ImGui_ImplOpenGL3_Init("#version 330");
    return window;
}

void close_window(GLFWwindow* window) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
}

}  // namespace

int main(int argc, char** argv) {
    ViewerOptions options;
    if (const std::optional<int> stop = parse_options(argc, argv, options)) return *stop;
    // The model loads (the built-in cohort trains) while the window and its GL
    // context open: the first frame comes sooner. A bad model or photo is still reported before
    // anything is drawn, and the window closes again.
    std::future<AppState> loading = std::async(std::launch::async, [&options] { return initial_state(options); });
    std::string why_no_window;
    GLFWwindow* window = open_window(options.width, options.height, options.check_layout, why_no_window);
    AppState state;
    try {
        state = loading.get();
    } catch (const std::exception& e) {
        if (window) close_window(window);
        return report_failure("apathy-viewer", e);
    }
    if (!window) {
        std::cerr << "apathy-viewer: " << why_no_window << "\n";
        return 1;
    }
    int exit_code = 0;
    {
        ViewerWindow viewer(window, std::move(state), options);  // its GL objects go before the context
        exit_code = viewer.run();
    }
    close_window(window);
    return exit_code;
}
