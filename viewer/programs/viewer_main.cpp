// apathy-viewer: the interactive face-morphing viewer (GLFW window, OpenGL 3.3 core, Dear ImGui).
#include "files.hpp"
#include "history.hpp"
#include "image.hpp"
#include "mesh_view.hpp"
#include "scene.hpp"
#include "thumbnails.hpp"
#include "ui.hpp"

#include "apathy/error.hpp"
#include "exit_codes.hpp"
#include "apathy/mesh_io.hpp"
#include "sources.hpp"

#include <CLI/CLI.hpp>
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>

using namespace apathy;
using namespace apathy::viewer;

namespace {

float g_scroll = 0;  // wheel steps since the last frame (GLFW reports them by callback)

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

void on_key(GLFWwindow*, int key, int, int action, int mods) {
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
    if (button < 0 || button > 2 || action != GLFW_PRESS) return;
    glfwGetCursorPos(window, &g_press_x[button], &g_press_y[button]);
    g_pressed[button] = true;
}

/// The window's pixels as drawn so far, to a PNG: every screenshot of the program goes through here.
void save_window(int width, int height, const std::string& path, Existing existing) { write_png(read_framebuffer(width, height), path, existing); }

/// True when zenity (the desktop's file dialog) is on PATH.
bool have_zenity() { return std::system("command -v zenity >/dev/null 2>&1") == 0; }

std::shared_ptr<const Model> load_shared(const std::string& source) { return std::make_shared<const Model>(load_source(source)); }

// Opens what the user typed in the Export panel: a scene (.json), a model file or a dataset folder.
void open_path(AppState& state, const std::string& path) {
    if (path.size() > 5 && path.substr(path.size() - 5) == ".json") {
        const Scene scene = load_scene(path);
        AppState next = state;
        if (scene.model_source != state.model_source) next = make_state(load_shared(scene.model_source), scene.model_source);
        apply_scene(next, scene);
        state = next;
    } else {
        state = make_state(load_shared(path), path);
    }
    state.status = "opened " + path;
}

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

// An export's error as the window shows it: a refused replacement says how to allow it.
std::string export_error(const Error& e) {
    if (dynamic_cast<const FileExistsError*>(&e)) return std::string(e.what()) + " (tick 'replace existing files' in Export)";
    return e.what();
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__) || (defined(__has_feature) && __has_feature(address_sanitizer))
// The sanitizer build (scripts/test-sanitizers.sh): Mesa's GLX driver, which GLFW loads, is
// unloaded before LeakSanitizer reports at exit, so its allocations can be neither attributed nor
// suppressed. Leaks are checked for the same renderer and state code through OSMesa instead.
extern "C" int __lsan_is_turned_off() { return 1; }
#endif

int main(int argc, char** argv) {
    CLI::App app{"apathy-viewer: explore a star-shaped tensor face model live", "apathy-viewer"};
    std::string model_path, data, scene_path, screenshot, photo, photo_points;
    bool fit_photo_now = false, force = false;
    int frames = 3;
    app.add_option("--model", model_path, "Model file");
    app.add_option("--data", data, "Dataset folder or 'builtin' (the default: the built-in cohort)");
    app.add_option("--scene", scene_path, "Scene JSON to restore (saved from the Export panel)");
    app.add_option("--screenshot", screenshot, "Render the full window with its UI to this PNG and exit");
    app.add_option("--frames", frames, "Frames to render before --screenshot (default 3)")->check(CLI::Range(1, 1000));
    app.add_option("--photo", photo, "Open a photo in the Fit photo panel (its landmarks found with dlib)");
    app.add_option("--photo-landmarks", photo_points, "The photo's 68 landmarks as a .pts file instead");
    app.add_flag("--fit-photo", fit_photo_now, "Fit the photo at start");
    app.add_flag("--force", force, "With --screenshot: replace the PNG if it exists (without it that is an error)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "apathy-viewer: " << e.what() << " (see apathy-viewer --help)\n";
        return 2;
    }

    const Existing screenshot_existing = force ? Existing::replace : Existing::keep;
    AppState state;
    try {
        if (!screenshot.empty()) refuse_existing({screenshot}, screenshot_existing);
        Scene scene;
        if (!scene_path.empty()) scene = load_scene(scene_path);
        const std::string source = pick_source(model_path, data, scene.model_source);
        state = make_state(load_shared(source), source);
        if (!scene_path.empty()) apply_scene(state, scene);
        if (!photo.empty()) {
            open_photo(state, photo, photo_points);
            if (!state.error.empty()) throw InputError(state.error);
            if (fit_photo_now) fit_photo(state);
            if (!state.error.empty()) throw InputError(state.error);
        }
    } catch (const FileExistsError& e) {
        std::cerr << "apathy-viewer: " << e.what() << " (--force replaces it)\n";
        return cli::exit_code_of(e);
    } catch (const Error& e) {
        std::cerr << "apathy-viewer: " << e.what() << "\n";
        return cli::exit_code_of(e);
    }

    if (!glfwInit()) {
        std::cerr << "apathy-viewer: no display (GLFW could not initialise; try xvfb-run, or apathy-render)\n";
        return 1;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
    GLFWwindow* window = glfwCreateWindow(1280, 720, "apathy", nullptr, nullptr);
    if (!window) {
        std::cerr << "apathy-viewer: could not open an OpenGL 3.3 core window\n";
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(1);
    glfwSetScrollCallback(window, [](GLFWwindow*, double, double dy) { g_scroll += static_cast<float>(dy); });
    glfwSetKeyCallback(window, on_key);
    glfwSetMouseButtonCallback(window, on_mouse_button);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);  // chains the callbacks above
    ImGui_ImplOpenGL3_Init("#version 330");

    int exit_code = 0;
    {
        MeshView view;
        PersonThumbnails thumbnails;
        History history;
        RecentFiles recent(RecentFiles::default_store());
        UiContext ui;
        ui.photo_path = photo;  // the panel shows what --photo opened
        ui.photo_points_path = photo_points;
        ui.recent = &recent;
        ui.zenity = have_zenity();
        ui.thumbnail = [&thumbnails](int p, unsigned& t, float& u0, float& v0, float& u1, float& v1) { return thumbnails.tile(p, t, u0, v0, u1, v1); };
        double last_x = 0, last_y = 0;
        bool was_down[3] = {false, false, false};
        float applied_scale = 1;
        int frames_left = frames, redraws = 3;
        long frame_number = 0;
        auto last_frame = std::chrono::steady_clock::now();
        while (!glfwWindowShouldClose(window)) {
            // Idle when nothing changes; a few extra frames after input let ImGui settle.
            if (screenshot.empty() && redraws <= 0) glfwWaitEvents();
            else glfwPollEvents();
            redraws = std::max(redraws - 1, 0);
            if (screenshot.empty() && redraws == 0) redraws = 2;

            // Fonts and sizes follow the monitor's content scale (a DPI change moves the window).
            float scale_x = 1, scale_y = 1;
            glfwGetWindowContentScale(window, &scale_x, &scale_y);
            if (scale_x > 0 && std::abs(scale_x - applied_scale) > 1e-3f) {
                ImGui::GetStyle().ScaleAllSizes(scale_x / applied_scale);
                ImGui::GetIO().FontGlobalScale = scale_x;
                applied_scale = ui.dpi_scale = scale_x;
            }

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            const ImGuiIO& io = ImGui::GetIO();
            double mx, my;
            glfwGetCursorPos(window, &mx, &my);
            int fb_w, fb_h, win_w, win_h;
            glfwGetFramebufferSize(window, &fb_w, &fb_h);
            glfwGetWindowSize(window, &win_w, &win_h);
            const float pixel_ratio = win_w > 0 ? static_cast<float>(fb_w) / static_cast<float>(win_w) : 1.0f;
            const int buttons[3] = {GLFW_MOUSE_BUTTON_LEFT, GLFW_MOUSE_BUTTON_RIGHT, GLFW_MOUSE_BUTTON_MIDDLE};
            for (int i = 0; i < 3; ++i) {
                const bool down = glfwGetMouseButton(window, buttons[i]) == GLFW_PRESS;
                if ((down && !was_down[i]) || g_pressed[i]) {  // a new press: the drag starts where it went down
                    last_x = g_pressed[i] ? g_press_x[i] : mx;
                    last_y = g_pressed[i] ? g_press_y[i] : my;
                }
                was_down[i] = down;
                g_pressed[i] = false;
            }
            if (!io.WantCaptureMouse) {  // the camera ignores the mouse while ImGui uses it
                const float dx = static_cast<float>(mx - last_x), dy = static_cast<float>(my - last_y);
                if (was_down[0]) state.camera.orbit(dx, dy);
                if (was_down[1] || was_down[2]) state.camera.pan(dx, dy, static_cast<float>(win_h));
                if (g_scroll != 0) state.camera.zoom(g_scroll);
            }
            g_scroll = 0;
            last_x = mx;
            last_y = my;
            const KeyPresses keys = g_keys;
            g_keys = KeyPresses{};
            if (keys.screenshot > 0) ui.requests.screenshot = true;
            if (keys.toggle_ui) state.display.show_ui = !state.display.show_ui;
            if (keys.frame) reset_view(state);
            if (keys.help) ui.show_help = !ui.show_help;
            // Undo and redo apply before this frame is drawn (and before a screenshot pressed with them).
            if (keys.undo && !history.undo(state)) state.status = "nothing to undo";
            if (keys.redo && !history.redo(state)) state.status = "nothing to redo";
            if (keys.open) open_file_browser(ui, FileBrowser::Purpose::open_model);
            if (keys.quit) glfwSetWindowShouldClose(window, GLFW_TRUE);
            if (keys.dismiss) {  // the frontmost thing closes: the error, else the help, else the browser
                if (!state.error.empty()) state.error.clear();
                else if (ui.show_help) ui.show_help = false;
                else ui.browser.open = false;
            }
            int extra_screenshots = std::max(0, keys.screenshot - 1);  // two taps within one frame: two files

            {
                int vx, vw;
                view_rect(state, ui, win_w, 1.0f, vx, vw);
                ui.view_x = static_cast<float>(vx), ui.view_y = 0;
                ui.view_width = static_cast<float>(vw), ui.view_height = static_cast<float>(win_h);
            }
            ui.undo_steps = history.undo_steps();
            ui.redo_steps = history.redo_steps();
            if (state.display.show_ui) draw_ui(state, ui);
            else if (state.display.heat_map) draw_heat_legend(state.display.heat_max_mm, io.DisplaySize.x, io.DisplaySize.y);
            ImGui::Render();

            // A slider drag updates the mesh in the same frame.
            try {
                view.sync(state);
            } catch (const Error& e) {
                state.error = e.what();
            }
            // A few person thumbnails a frame, until all are made (then the loop idles again); none in
            // the first frame, so the window shows the face as soon as it can.
            if (state.display.show_ui && frame_number > 0 && thumbnails.update(state.model, 4)) redraws = std::max(redraws, 2);
            ++frame_number;
            int vx, vw;
            view_rect(state, ui, fb_w, pixel_ratio, vx, vw);
            glViewport(0, 0, fb_w, fb_h);
            glClearColor(0.16f, 0.17f, 0.19f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
            view.draw(state, vx, 0, vw, fb_h, false);
            const bool screenshot_without_ui = ui.requests.screenshot && !ui.requests.screenshot_with_ui;
            auto save_screenshot = [&] {
                do {
                    const std::string written = write_numbered(ui.paths.screenshot, ui.paths.existing(),
                                                               [&](const std::string& path, Existing e) { save_window(fb_w, fb_h, path, e); });
                    state.status = "saved " + written;
                } while (extra_screenshots-- > 0);
            };
            if (screenshot_without_ui) {
                try {
                    save_screenshot();
                } catch (const Error& e) {
                    state.error = export_error(e);
                }
                ui.requests.screenshot = false;
            }
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

            try {
                if (ui.requests.screenshot) save_screenshot();
                if (ui.requests.export_obj) {
                    const Eigen::VectorXd shape = current_shape(state);
                    state.status = "wrote " + write_numbered(ui.paths.mesh, ui.paths.existing(), [&](const std::string& path, Existing e) {
                        write_obj(path, shape, state.model->faces, e);
                    });
                }
                if (ui.requests.export_gltf)
                    write_numbered(ui.paths.gltf, ui.paths.existing(),
                                   [&](const std::string& path, Existing e) { export_gltf(state, path, ui.requests.gltf_axes, e); });
                if (ui.requests.save_scene)
                    state.status = "saved " + write_numbered(ui.paths.scene, ui.paths.existing(),
                                                             [&](const std::string& path, Existing e) { save_scene(state, path, e); });
                if (ui.requests.load) {
                    open_path(state, ui.paths.load);
                    recent.add(ui.paths.load);
                }
                if (ui.requests.export_edited_photo)
                    write_numbered(ui.paths.edited_photo, ui.paths.existing(),
                                   [&](const std::string& path, Existing e) { export_edited_photo(state, path, e); });
                if (ui.requests.undo && !history.undo(state)) state.status = "nothing to undo";
                if (ui.requests.redo && !history.redo(state)) state.status = "nothing to redo";
            } catch (const Error& e) {
                state.error = export_error(e);  // the state stays as it was
            } catch (const std::exception& e) {
                state.error = e.what();
            }
            // A whole drag is one undo step: the face is recorded once the mouse is released.
            if (!ImGui::IsAnyMouseDown() && !ui.requests.undo && !ui.requests.redo) history.commit(state);
            UiRequests next;  // one-shot requests cleared, the panel's boxes kept
            next.screenshot_with_ui = ui.requests.screenshot_with_ui;
            next.gltf_axes = ui.requests.gltf_axes;
            ui.requests = next;

            if (!screenshot.empty() && --frames_left <= 0) {
                try {
                    save_window(fb_w, fb_h, screenshot, screenshot_existing);
                    std::cout << "wrote " << screenshot << " (" << fb_w << "x" << fb_h << ")\n";
                } catch (const Error& e) {
                    std::cerr << "apathy-viewer: " << e.what() << "\n";
                    exit_code = cli::exit_code_of(e);
                }
                break;
            }
            glfwSwapBuffers(window);
            const auto now = std::chrono::steady_clock::now();
            ui.fps = 1.0f / std::max(1e-3f, std::chrono::duration<float>(now - last_frame).count());
            last_frame = now;
        }
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return exit_code;
}
