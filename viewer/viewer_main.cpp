// apathy-viewer: the interactive face-morphing viewer (GLFW window, OpenGL 3.3 core, Dear ImGui).
#include "image.hpp"
#include "mesh_view.hpp"
#include "scene.hpp"
#include "ui.hpp"

#include "apathy/error.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/sources.hpp"

#include <CLI/CLI.hpp>
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <iostream>
#include <memory>

using namespace apathy;
using namespace apathy::viewer;

namespace {

float g_scroll = 0;  // wheel steps since the last frame (GLFW reports them by callback)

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

// The 3D view is the part of the window between the panels (or all of it without the UI).
void view_rect(const AppState& s, int width, int height, int& x, int& w) {
    x = s.display.show_ui ? 330 : 0;
    w = std::max(1, width - (s.display.show_ui ? 330 + 340 : 0));
    (void)height;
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
        return e.exit_code();
    } catch (const Error& e) {
        std::cerr << "apathy-viewer: " << e.what() << "\n";
        return e.exit_code();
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

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);  // chains the scroll callback above
    ImGui_ImplOpenGL3_Init("#version 330");

    int exit_code = 0;
    {
        MeshView view;
        UiContext ui;
        ui.photo_path = photo;  // the panel shows what --photo opened
        ui.photo_points_path = photo_points;
        double last_x = 0, last_y = 0;
        glfwGetCursorPos(window, &last_x, &last_y);
        int frames_left = frames, redraws = 3;
        auto last_frame = std::chrono::steady_clock::now();
        while (!glfwWindowShouldClose(window)) {
            // Idle when nothing changes; a few extra frames after input let ImGui settle.
            if (screenshot.empty() && redraws <= 0) glfwWaitEvents();
            else glfwPollEvents();
            redraws = std::max(redraws - 1, 0);
            if (screenshot.empty() && redraws == 0) redraws = 2;

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            const ImGuiIO& io = ImGui::GetIO();
            double mx, my;
            glfwGetCursorPos(window, &mx, &my);
            int fb_w, fb_h, win_w, win_h;
            glfwGetFramebufferSize(window, &fb_w, &fb_h);
            glfwGetWindowSize(window, &win_w, &win_h);
            if (!io.WantCaptureMouse) {  // the camera ignores the mouse while ImGui uses it
                const float dx = static_cast<float>(mx - last_x), dy = static_cast<float>(my - last_y);
                if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) state.camera.orbit(dx, dy);
                if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
                    glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
                    state.camera.pan(dx, dy, static_cast<float>(win_h));
                if (g_scroll != 0) state.camera.zoom(g_scroll);
            }
            g_scroll = 0;
            last_x = mx;
            last_y = my;
            if (!io.WantTextInput && ImGui::IsKeyPressed(GLFW_KEY_S)) ui.requests.screenshot = true;
            if (!io.WantTextInput && ImGui::IsKeyPressed(GLFW_KEY_H)) state.display.show_ui = !state.display.show_ui;

            {
                int vx, vw;
                view_rect(state, win_w, win_h, vx, vw);
                ui.view_x = static_cast<float>(vx), ui.view_y = 0;
                ui.view_width = static_cast<float>(vw), ui.view_height = static_cast<float>(win_h);
            }
            if (state.display.show_ui) draw_ui(state, ui);
            else if (state.display.heat_map) draw_heat_legend(state.display.heat_max_mm, io.DisplaySize.x, io.DisplaySize.y);
            ImGui::Render();

            // A slider drag updates the mesh in the same frame.
            try {
                view.sync(state);
            } catch (const Error& e) {
                state.error = e.what();
            }
            int vx, vw;
            view_rect(state, fb_w, fb_h, vx, vw);
            glViewport(0, 0, fb_w, fb_h);
            glClearColor(0.16f, 0.17f, 0.19f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
            view.draw(state, vx, 0, vw, fb_h, false);
            const bool screenshot_without_ui = ui.requests.screenshot && !ui.requests.screenshot_with_ui;
            if (screenshot_without_ui) {
                try {
                    write_png(read_framebuffer(fb_w, fb_h), ui.paths.screenshot, ui.paths.existing());
                    state.status = "saved " + ui.paths.screenshot;
                } catch (const Error& e) {
                    state.error = export_error(e);
                }
                ui.requests.screenshot = false;
            }
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

            try {
                if (ui.requests.screenshot) {
                    write_png(read_framebuffer(fb_w, fb_h), ui.paths.screenshot, ui.paths.existing());
                    state.status = "saved " + ui.paths.screenshot;
                }
                if (ui.requests.export_obj) {
                    write_obj(ui.paths.mesh, current_shape(state), state.model->faces, ui.paths.existing());
                    state.status = "wrote " + ui.paths.mesh;
                }
                if (ui.requests.export_gltf) export_gltf(state, ui.paths.gltf, ui.requests.gltf_axes, ui.paths.existing());
                if (ui.requests.save_scene) {
                    save_scene(state, ui.paths.scene, ui.paths.existing());
                    state.status = "saved " + ui.paths.scene;
                }
                if (ui.requests.load) open_path(state, ui.paths.load);
                if (ui.requests.export_edited_photo) export_edited_photo(state, ui.paths.edited_photo, ui.paths.existing());
            } catch (const Error& e) {
                state.error = export_error(e);  // the state stays as it was
            } catch (const std::exception& e) {
                state.error = e.what();
            }
            UiRequests next;  // one-shot requests cleared, the panel's boxes kept
            next.screenshot_with_ui = ui.requests.screenshot_with_ui;
            next.gltf_axes = ui.requests.gltf_axes;
            ui.requests = next;

            if (!screenshot.empty() && --frames_left <= 0) {
                try {
                    write_png(read_framebuffer(fb_w, fb_h), screenshot, screenshot_existing);
                    std::cout << "wrote " << screenshot << " (" << fb_w << "x" << fb_h << ")\n";
                } catch (const Error& e) {
                    std::cerr << "apathy-viewer: " << e.what() << "\n";
                    exit_code = e.exit_code();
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
