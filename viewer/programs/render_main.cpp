// apathy-render: headless images through OSMesa (no display): one state, or the paper's grids.
#include "headless.hpp"
#include "scene.hpp"
#include "startup.hpp"

#include "sources.hpp"

#include "apathy/error.hpp"
#include "apathy/photo_texture.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

using namespace apathy;
using namespace apathy::viewer;

namespace {
// Frames from `start` to each training expression in `morph_to`, linearly, `frames` each (the
// first is the start, the last the target), as out/<target>_<k>.png; every name is checked
// before the first is written.
template <class RenderFrame>
std::vector<std::string> write_morph_frames(const Model& model, const Eigen::VectorXd& start, const std::string& morph_to, int frames,
                                            const std::string& out, Existing existing, RenderFrame&& render) {
    const std::vector<MorphFrame> plan = morph_frames(start, named_expressions(model, morph_to), frames, out, "", "png");
    std::vector<std::string> files;
    for (const MorphFrame& frame : plan) files.push_back(frame.file);
    refuse_existing(files, existing);
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw InputError(out, "cannot create folder: " + ec.message());
    for (const MorphFrame& frame : plan) write_png(render(frame.expression), frame.file, existing);
    return files;
}

void parse_size(const std::string& text, int& w, int& h) {
    if (std::sscanf(text.c_str(), "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > 8192 || h > 8192)
        throw InputError("--size '" + text + "' is not WIDTHxHEIGHT (1..8192)");
}
// --edit: the photo edited to the requested expression, or a morph sequence of edited photos
// (Fig. 7 in the photo), on the CPU at the photo's own pixels.
int write_edited_photos(AppState& state, const std::string& morph_to, int frames, const std::string& out, Existing existing) {
    const Model& model = *state.model;
    auto edited = [&](const Eigen::VectorXd& u3) {
        return edit_photo(model, state.photo.fitted_shape, model.synthesize(state.person, u3), state.photo.camera, state.photo.image);
    };
    if (morph_to.empty()) {
        write_png(edited(state.expression), out, existing);
        std::cout << "wrote " << out << " (" << state.photo.image.width << "x" << state.photo.image.height << ", edited)\n";
        return 0;
    }
    const std::vector<std::string> files =
        write_morph_frames(model, state.expression, morph_to, frames, out, existing, [&](const Eigen::VectorXd& u3) { return edited(u3); });
    std::cout << "wrote " << files.size() << " edited frames to " << out << "\n";
    return 0;
}

struct RenderOptions {
    StartOptions start;
    std::string out, size, grid, view = "front", fit_path, photo_path, morph_to;
    int frames = 10, face = 0;
    ShapeRequest request;
    bool wireframe = false, landmarks = false, heat_map = false, force = false, textured = false, edit = false;
    Existing existing() const { return force ? Existing::replace : Existing::keep; }
};

// Parses the command line: an exit code when the program should stop (help, a bad option).
std::optional<int> parse_options(int argc, char** argv, RenderOptions& o) {
    CLI::App app{"apathy-render: render a face model to PNG without a display (OSMesa)", "apathy-render"};
    add_start_options(app, o.start);
    app.add_option("--person", o.request.person, "Training person ID");
    app.add_option("--person-weights", o.request.person_weights, "Weighted mix, e.g. p000=0.5,p001=0.5");
    app.add_option("--expression", o.request.expression, "Training expression, e.g. happiness_3");
    app.add_option("--emotion", o.request.emotion, "Emotion along its line (with --strength)");
    app.add_option("--strength", o.request.strength, "Strength on the level scale (0 apathy, 1..4 levels)");
    app.add_flag("--apathy", o.request.apathy, "The point of apathy");
    app.add_option("--axes", o.request.axes, "Apathy-centred axis coordinates c1,c2,...");
    app.add_option("--grid", o.grid, "Figure grid: axes (Fig. 3) or emotions (Fig. 4)")->check(CLI::IsMember({"axes", "emotions"}));
    app.add_option("--fit", o.fit_path, "RESULT.json of apathy fit-landmarks: its person and expression (and camera, with --photo)");
    app.add_option("--photo", o.photo_path, "With --fit: draw the mesh over this photo through the fitted camera");
    app.add_option("--face", o.face, "With --fit: which face of a 'fit-landmarks --face all' result (0 = most confident)")
        ->check(CLI::NonNegativeNumber);
    app.add_flag("--textured", o.textured,
                 "With --fit and --photo: the fitted face coloured from the photo, seen from --view (not over the photo)");
    app.add_flag("--edit", o.edit,
                 "With --fit and --photo: the photo itself edited to the expression given (--expression, --emotion/--strength, ...; "
                 "none: the fitted one) or, with --morph-to, a frame sequence of edited photos");
    app.add_option("--morph-to", o.morph_to,
                   "With --fit: training expressions to morph to, e.g. happiness_4,sadness_4 (--out is a folder)");
    app.add_option("--frames", o.frames, "Frames per morph (default 10)")->check(CLI::Range(2, 1000));
    app.add_option("--out", o.out, "PNG file to write (a folder with --morph-to)")->required();
    app.add_option("--size", o.size, "WIDTHxHEIGHT of the image (default 1024x768), or of each cell with --grid (default 200x240)");
    app.add_option("--view", o.view, "Camera preset: front, side or three-quarter")
        ->check(CLI::IsMember({"front", "side", "three-quarter"}));
    app.add_flag("--wireframe", o.wireframe, "Wireframe overlay");
    app.add_flag("--landmarks", o.landmarks, "Show the landmark points");
    app.add_flag("--heat-map", o.heat_map, "Colour by distance from the person's apathy shape");
    app.add_flag("--force", o.force, "Replace PNG files that already exist (without it they are an error, and nothing is written)");
    return parse_command_line(app, argc, argv, "apathy-render");
}

// The state to render: the scene or model, then --fit's person, expression and camera, the photo
// (as the backdrop, or as the face's texture with --textured), then the person and expression asked for.
AppState requested_state(const RenderOptions& o) {
    AppState state = start_state(o.start);
    const Model& model = *state.model;
    LandmarkFitFile fit;
    if (!o.fit_path.empty()) {
        fit = read_landmark_fit(o.fit_path, o.face);
        if (fit.u2.size() != model.person_rank() || fit.u3.size() != model.expression_rank())
            throw InputError(o.fit_path, "coefficients do not match the model (fitted with another model?)");
        state.person = fit.u2;
        state.person_weights.resize(0);
        state.expression = fit.u3;
    } else if (!o.photo_path.empty() || !o.morph_to.empty()) {
        throw InputError("--photo and --morph-to need --fit RESULT.json");
    }
    if ((o.textured || o.edit) && o.photo_path.empty()) throw InputError("--textured and --edit need --fit RESULT.json and --photo IMAGE");
    if (!o.photo_path.empty()) {
        state.photo.image = read_image(o.photo_path);
        state.photo.camera = fit.camera;
        state.photo.fitted = true;
        state.photo.shown = !o.textured;
        state.photo.generation = 1;
        state.photo.fitted_shape = model.synthesize(fit.u2, fit.u3);
    }
    if (o.textured) {
        state.photo.texture = extract_texture(model, state.photo.fitted_shape, fit.camera, state.photo.image, 0).vertex_colours;
        state.photo.textured = true;
        state.photo.texture_generation = 1;
    }
    state.person = requested_person(model, o.request, state.person);
    state.expression = requested_expression(model, o.request, state.expression);
    if (o.start.scene_path.empty()) {  // a scene brings its own camera
        if (o.view == "side") state.camera.side();
        if (o.view == "three-quarter") state.camera.three_quarter();
    }
    state.display.wireframe |= o.wireframe;
    state.display.landmarks |= o.landmarks;
    state.display.heat_map |= o.heat_map;
    return state;
}

// One image, a figure grid, or (with --morph-to) the frames from the state's expression to each
// target, linearly (Fig. 7).
int render_and_write(AppState& state, const RenderOptions& o) {
    int w = o.grid.empty() ? 1024 : 200, h = o.grid.empty() ? 768 : 240;
    if (state.photo.shown) w = state.photo.image.width, h = state.photo.image.height;
    if (!o.size.empty()) parse_size(o.size, w, h);
    if (!o.morph_to.empty()) {
        const std::vector<std::string> files =
            write_morph_frames(*state.model, state.expression, o.morph_to, o.frames, o.out, o.existing(), [&](const Eigen::VectorXd& u3) {
                state.expression = u3;
                ++state.expression_version;
                return render_state(state, w, h);
            });
        std::cout << "wrote " << files.size() << " frames to " << o.out << "\n";
        return 0;
    }
    const Image image = o.grid.empty() ? render_state(state, w, h) : render_grid(state, parse_grid(o.grid), w, h);
    write_png(image, o.out, o.existing());
    std::cout << "wrote " << o.out << " (" << image.width << "x" << image.height << ")\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    RenderOptions options;
    if (const std::optional<int> stop = parse_options(argc, argv, options)) return *stop;
    try {
        if (options.morph_to.empty()) refuse_existing({options.out}, options.existing());  // before loading or training anything
        AppState state = requested_state(options);
        if (options.edit) return write_edited_photos(state, options.morph_to, options.frames, options.out, options.existing());
        return render_and_write(state, options);
    } catch (const std::exception& e) {
        return report_failure("apathy-render", e);
    }
}
