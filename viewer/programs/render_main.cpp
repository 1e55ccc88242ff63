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
    const std::vector<std::string> files = write_morph_frames(model, state.expression, morph_to, frames, out, existing,
                                                              [&](const Eigen::VectorXd& u3) { return edited(u3); });
    std::cout << "wrote " << files.size() << " edited frames to " << out << "\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"apathy-render: render a face model to PNG without a display (OSMesa)", "apathy-render"};
    StartOptions start;
    std::string out, size, grid, view = "front", fit_path, photo_path, morph_to;
    int frames = 10, face = 0;
    ShapeRequest request;
    bool wireframe = false, landmarks = false, heat_map = false, force = false, textured = false, edit = false;
    add_start_options(app, start);
    app.add_option("--person", request.person, "Training person ID");
    app.add_option("--person-weights", request.person_weights, "Weighted mix, e.g. p000=0.5,p001=0.5");
    app.add_option("--expression", request.expression, "Training expression, e.g. happiness_3");
    app.add_option("--emotion", request.emotion, "Emotion along its line (with --strength)");
    app.add_option("--strength", request.strength, "Strength on the level scale (0 apathy, 1..4 levels)");
    app.add_flag("--apathy", request.apathy, "The point of apathy");
    app.add_option("--axes", request.axes, "Apathy-centred axis coordinates c1,c2,...");
    app.add_option("--grid", grid, "Figure grid: axes (Fig. 3) or emotions (Fig. 4)")->check(CLI::IsMember({"axes", "emotions"}));
    app.add_option("--fit", fit_path, "RESULT.json of apathy fit-landmarks: its person and expression (and camera, with --photo)");
    app.add_option("--photo", photo_path, "With --fit: draw the mesh over this photo through the fitted camera");
    app.add_option("--face", face, "With --fit: which face of a 'fit-landmarks --face all' result (0 = most confident)")->check(CLI::NonNegativeNumber);
    app.add_flag("--textured", textured, "With --fit and --photo: the fitted face coloured from the photo, seen from --view (not over the photo)");
    app.add_flag("--edit", edit,
                 "With --fit and --photo: the photo itself edited to the expression given (--expression, --emotion/--strength, ...; "
                 "none: the fitted one) or, with --morph-to, a frame sequence of edited photos");
    app.add_option("--morph-to", morph_to, "With --fit: training expressions to morph to, e.g. happiness_4,sadness_4 (--out is a folder)");
    app.add_option("--frames", frames, "Frames per morph (default 10)")->check(CLI::Range(2, 1000));
    app.add_option("--out", out, "PNG file to write (a folder with --morph-to)")->required();
    app.add_option("--size", size, "WIDTHxHEIGHT of the image (default 1024x768), or of each cell with --grid (default 200x240)");
    app.add_option("--view", view, "Camera preset: front, side or three-quarter")->check(CLI::IsMember({"front", "side", "three-quarter"}));
    app.add_flag("--wireframe", wireframe, "Wireframe overlay");
    app.add_flag("--landmarks", landmarks, "Show the landmark points");
    app.add_flag("--heat-map", heat_map, "Colour by distance from the person's apathy shape");
    app.add_flag("--force", force, "Replace PNG files that already exist (without it they are an error, and nothing is written)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "apathy-render: " << e.what() << " (see apathy-render --help)\n";
        return 2;
    }
    const Existing existing = force ? Existing::replace : Existing::keep;
    try {
        if (morph_to.empty()) refuse_existing({out}, existing);  // before loading or training anything
        AppState state = start_state(start);
        const std::shared_ptr<const Model> model = state.model;
        const bool has_scene = !start.scene_path.empty();
        LandmarkFitFile fit;
        if (!fit_path.empty()) {
            fit = read_landmark_fit(fit_path, face);
            if (fit.u2.size() != model->person_rank() || fit.u3.size() != model->expression_rank())
                throw InputError(fit_path, "coefficients do not match the model (fitted with another model?)");
            state.person = fit.u2;
            state.person_weights.resize(0);
            state.expression = fit.u3;
        } else if (!photo_path.empty() || !morph_to.empty()) {
            throw InputError("--photo and --morph-to need --fit RESULT.json");
        }
        if ((textured || edit) && photo_path.empty()) throw InputError("--textured and --edit need --fit RESULT.json and --photo IMAGE");
        if (!photo_path.empty()) {
            state.photo.image = read_image(photo_path);
            state.photo.camera = fit.camera;
            state.photo.fitted = true;
            state.photo.shown = !textured;
            state.photo.generation = 1;
            state.photo.fitted_shape = model->synthesize(fit.u2, fit.u3);
        }
        if (textured) {
            state.photo.texture = extract_texture(*model, state.photo.fitted_shape, fit.camera, state.photo.image, 0).vertex_colours;
            state.photo.textured = true;
            state.photo.texture_generation = 1;
        }
        state.person = requested_person(*model, request, state.person);
        state.expression = requested_expression(*model, request, state.expression);
        if (edit) return write_edited_photos(state, morph_to, frames, out, existing);
        if (!has_scene) {
            if (view == "side") state.camera.side();
            if (view == "three-quarter") state.camera.three_quarter();
        }
        state.display.wireframe |= wireframe;
        state.display.landmarks |= landmarks;
        state.display.heat_map |= heat_map;
        int w = grid.empty() ? 1024 : 200, h = grid.empty() ? 768 : 240;
        if (state.photo.shown) w = state.photo.image.width, h = state.photo.image.height;
        if (!size.empty()) parse_size(size, w, h);
        if (!morph_to.empty()) {  // Fig. 7: from the fitted expression to each target, linearly
            const std::vector<std::string> files = write_morph_frames(*model, state.expression, morph_to, frames, out, existing,
                                                                      [&](const Eigen::VectorXd& u3) {
                                                                          state.expression = u3;
                                                                          state.expression_dirty = true;
                                                                          return render_state(state, w, h);
                                                                      });
            std::cout << "wrote " << files.size() << " frames to " << out << "\n";
            return 0;
        }
        const Image image = grid.empty() ? render_state(state, w, h) : render_grid(state, parse_grid(grid), w, h);
        write_png(image, out, existing);
        std::cout << "wrote " << out << " (" << image.width << "x" << image.height << ")\n";
        return 0;
    } catch (const std::exception& e) {
        return report_failure("apathy-render", e);
    }
}
