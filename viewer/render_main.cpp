// apathy-render: headless images through OSMesa (no display): one state, or the paper's grids.
#include "headless.hpp"
#include "scene.hpp"

#include "apathy/error.hpp"
#include "apathy/sources.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

using namespace apathy;
using namespace apathy::viewer;

namespace {
void parse_size(const std::string& text, int& w, int& h) {
    if (std::sscanf(text.c_str(), "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > 8192 || h > 8192)
        throw InputError("--size '" + text + "' is not WIDTHxHEIGHT (1..8192)");
}
}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"apathy-render: render a face model to PNG without a display (OSMesa)", "apathy-render"};
    std::string model_path, data, scene_path, out, size, grid, view = "front";
    ShapeRequest request;
    bool wireframe = false, landmarks = false, heat_map = false;
    app.add_option("--model", model_path, "Model file");
    app.add_option("--data", data, "Dataset folder or 'builtin' (the default when neither is given)");
    app.add_option("--scene", scene_path, "Scene JSON saved by the viewer (model, state, camera, display)");
    app.add_option("--person", request.person, "Training person ID");
    app.add_option("--person-weights", request.person_weights, "Weighted mix, e.g. p000=0.5,p001=0.5");
    app.add_option("--expression", request.expression, "Training expression, e.g. happiness_3");
    app.add_option("--emotion", request.emotion, "Emotion along its line (with --strength)");
    app.add_option("--strength", request.strength, "Strength on the level scale (0 apathy, 1..4 levels)");
    app.add_flag("--apathy", request.apathy, "The point of apathy");
    app.add_option("--axes", request.axes, "Apathy-centred axis coordinates c1,c2,...");
    app.add_option("--grid", grid, "Figure grid: axes (Fig. 3) or emotions (Fig. 4)")->check(CLI::IsMember({"axes", "emotions"}));
    app.add_option("--out", out, "PNG file to write")->required();
    app.add_option("--size", size, "WIDTHxHEIGHT of the image (default 1024x768), or of each cell with --grid (default 200x240)");
    app.add_option("--view", view, "Camera preset: front, side or three-quarter")->check(CLI::IsMember({"front", "side", "three-quarter"}));
    app.add_flag("--wireframe", wireframe, "Wireframe overlay");
    app.add_flag("--landmarks", landmarks, "Show the landmark points");
    app.add_flag("--heat-map", heat_map, "Colour by distance from the person's apathy shape");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "apathy-render: " << e.what() << " (see apathy-render --help)\n";
        return 2;
    }
    try {
        Scene scene;
        const bool has_scene = !scene_path.empty();
        if (has_scene) scene = load_scene(scene_path);
        const std::string source = pick_source(model_path, data, scene.model_source);
        auto model = std::make_shared<const Model>(load_source(source));
        AppState state = make_state(model, source);
        if (has_scene) apply_scene(state, scene);
        state.person = requested_person(*model, request, state.person);
        state.expression = requested_expression(*model, request, state.expression);
        if (!has_scene) {
            if (view == "side") state.camera.side();
            if (view == "three-quarter") state.camera.three_quarter();
        }
        state.display.wireframe |= wireframe;
        state.display.landmarks |= landmarks;
        state.display.heat_map |= heat_map;
        int w = grid.empty() ? 1024 : 200, h = grid.empty() ? 768 : 240;
        if (!size.empty()) parse_size(size, w, h);
        const Image image = grid.empty() ? render_state(state, w, h) : render_grid(state, parse_grid(grid), w, h);
        write_png(image, out);
        std::cout << "wrote " << out << " (" << image.width << "x" << image.height << ")\n";
        return 0;
    } catch (const Error& e) {
        std::cerr << "apathy-render: " << e.what() << "\n";
        return e.exit_code();
    } catch (const std::exception& e) {
        std::cerr << "apathy-render: internal error: " << e.what() << "\n";
        return 1;
    }
}
