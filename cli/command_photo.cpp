// `apathy fit-landmarks`: 68 points on a photo (a .pts file, or found by dlib) to camera,
// person and expression (paper Sec. VI), then optionally the mesh, the mesh textured from the
// photo (Fig. 6b), an overlay and morph frames from the fitted expression towards training
// expressions (Fig. 7). With dlib, faces are ranked by the detector's confidence; --face picks
// one, or all of them.
#include "commands.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/face_detection.hpp"
#include "apathy/figures.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/morph.hpp"
#include "apathy/photo_texture.hpp"
#include "apathy/pts.hpp"
#include "sources.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

namespace apathy::cli {
namespace {
namespace fs = std::filesystem;

struct Options {
    std::string model, data, landmarks, image, method, out, mesh, textured_mesh, overlay, morph_to, frames_out, face = "0";
    std::string camera = "auto";
    double focal_px = 0;
    int frames = 10;
    bool fixed_contour = false, slide_contour = false, exact_points = false, force = false, list_faces = false, json = false;
};

// With several faces, each face's own files get "_face<k>" before the extension.
std::string for_face(const std::string& path, int face, bool several) {
    if (!several || path.empty()) return path;
    const fs::path p(path);
    return (p.parent_path() / (p.stem().string() + "_face" + std::to_string(face) + p.extension().string())).string();
}

nlohmann::json box_json(const FaceBox& b) {
    return {{"left", b.left}, {"top", b.top}, {"width", b.width}, {"height", b.height}, {"confidence", b.confidence}};
}

int list_faces(const Options& o) {
    if (o.image.empty()) throw InputError("--list-faces needs --image PHOTO");
    const Image photo = read_image(o.image);
    const std::vector<FaceBox> faces = detect_faces(photo, o.image);
    if (o.json) {
        nlohmann::json list = nlohmann::json::array();
        for (size_t i = 0; i < faces.size(); ++i) {
            nlohmann::json face = box_json(faces[i]);
            face["face"] = i;
            list.push_back(face);
        }
        std::cout << nlohmann::json{{"image", o.image}, {"faces", list}}.dump(2) << "\n";
    } else {
        std::printf("%s: %zu face(s), most confident first\n", o.image.c_str(), faces.size());
        for (size_t i = 0; i < faces.size(); ++i)
            std::printf("  face %zu: box %d,%d %dx%d, confidence %.3f\n", i, faces[i].left, faces[i].top, faces[i].width, faces[i].height,
                        faces[i].confidence);
    }
    return 0;
}

// The faces to fit: their 68 points and where they came from.
struct FaceToFit {
    Eigen::Matrix2Xd points;
    std::string points_from;
    bool detected = false;
    DetectedFace face;
};

std::vector<FaceToFit> faces_to_fit(const Options& o, const Model& model, const Image& photo) {
    if (!o.landmarks.empty()) {
        if (o.face != "0") throw InputError("--face picks among detected faces; --landmarks gives one face's points");
        FaceToFit f{read_pts(o.landmarks), o.landmarks, false, {}};
        if (photo.width > 0) check_points_on_photo(f.points, photo.width, photo.height, o.landmarks);
        const auto set = model.landmarks.find("ibug68");
        if (set != model.landmarks.end() && f.points.cols() != static_cast<Eigen::Index>(set->second.size()))
            throw InputError(o.landmarks,
                             std::to_string(f.points.cols()) + " points, the model's ibug68 set has " + std::to_string(set->second.size()));
        return {f};
    }
    const std::vector<FaceBox> boxes = detect_faces(photo, o.image);
    std::vector<int> chosen;
    if (o.face == "all") {
        if (boxes.empty()) throw InputError(o.image, "no face found");
        for (int i = 0; i < static_cast<int>(boxes.size()); ++i) chosen.push_back(i);
    } else {
        char* end = nullptr;
        const long index = std::strtol(o.face.c_str(), &end, 10);
        if (o.face.empty() || *end != '\0' || index < 0)
            throw InputError("--face must be a face number (0 = most confident) or 'all', not '" + o.face + "'");
        chosen.push_back(static_cast<int>(index));
    }
    std::vector<FaceToFit> out;
    for (int i : chosen) {
        FaceToFit f;
        f.face = face_landmarks(photo, boxes, i, o.image);
        f.points = f.face.landmarks;
        f.points_from = "dlib on " + o.image;
        f.detected = true;
        out.push_back(f);
    }
    return out;
}

// Where a face's points came from (a detection: its box and rank), and the photo's name and size.
LandmarkFitRecord record_of(const FaceToFit& face, const std::string& image, const Image& photo) {
    LandmarkFitRecord record;
    record.landmarks_from = face.points_from;
    if (face.detected) {
        record.detected = true;
        record.box = face.face.box;
        record.face_index = face.face.index;
        record.faces_found = face.face.faces_found;
    }
    if (!image.empty()) record.image = image, record.image_width = photo.width, record.image_height = photo.height;
    return record;
}

// The fit's summary on standard output: the face found, the camera, the errors, the reading.
void print_fit(const Model& model, const FaceToFit& face, const LandmarkFit& fit) {
    const Eigen::Vector3d angles = fit.camera.yaw_pitch_roll();
    if (face.detected)
        std::printf("face %d of %d: box %d,%d %dx%d, confidence %.3f\n", face.face.index, face.face.faces_found, face.face.box.left,
                    face.face.box.top, face.face.box.width, face.face.box.height, face.face.box.confidence);
    std::printf("camera: yaw %.1f, pitch %.1f, roll %.1f degrees, scale %.4g px per unit", angles[0], angles[1], angles[2],
                fit.camera.scale);
    if (fit.camera.perspective())
        std::printf(", pinhole at %.0f units (focal length %.0f px)", fit.camera.distance, fit.camera.focal_px());
    else
        std::printf(", orthographic");
    if (fit.orthographic_error_px > 0 && fit.camera.perspective())
        std::printf(" (the orthographic camera's error: %.3f px)", fit.orthographic_error_px);
    std::printf("\n");
    std::printf("reprojection error %.3f px (RMS over %d landmarks, %d alternations)\n", fit.reprojection_error_px,
                static_cast<int>(face.points.cols()), fit.iterations);
    std::printf("head: %.2f x the training persons' RMS distance from the mean person (the farthest training person: %.2f)\n",
                fit.head_distance, fit.farthest_training_person);
    // The landmark fit reads the nearest half-line to its fitted expression coordinates,
    // which says nothing of how far off the star the face is (docs/MODEL.md, "Reading a
    // landmark fit"), so no such figure is printed.
    if (model.star().available && fit.shape.reading.line >= 0)
        std::printf("reads as %s (the nearest emotion line to the fitted expression coordinates, at strength %.3f)\n",
                    describe_reading(fit.shape.reading).c_str(), fit.shape.reading.strength);
}

int fit_photo(const Options& o) {
    const Existing existing = existing_policy(o.force);
    if (o.out.empty()) throw InputError("fit-landmarks needs --out RESULT.json (or --list-faces)");
    if (o.slide_contour && o.fixed_contour) throw InputError("--slide-contour and --fixed-contour contradict each other");
    if (o.landmarks.empty() && o.image.empty()) throw InputError("fit-landmarks needs --landmarks FILE.pts or --image PHOTO");
    if (!o.textured_mesh.empty() && o.image.empty()) throw InputError("--textured-mesh needs --image PHOTO (the texture's source)");
    Model model = load_or_train(o.model, o.data);
    const auto targets = named_expressions(model, o.morph_to);  // checked before any work, so a typo costs nothing
    Image photo;
    if (!o.image.empty()) photo = read_image(o.image);
    const std::vector<FaceToFit> faces = faces_to_fit(o, model, photo);
    const bool several = faces.size() > 1;

    std::string frames_folder = o.frames_out;
    if (frames_folder.empty()) frames_folder = (fs::path(o.out).parent_path() / fs::path(o.out).stem()).string() + "_frames";
    // Each face's morph frames (its fitted expression is the start: the names do not depend on it).
    auto frame_plan = [&](int face, const Eigen::VectorXd& start) {
        return morph_frames(start, targets, o.frames, frames_folder, several ? "face" + std::to_string(face) + "_" : "", "obj");
    };
    std::vector<std::string> outputs = {o.out};
    if (!o.overlay.empty()) outputs.push_back(o.overlay);
    for (int k = 0; k < static_cast<int>(faces.size()); ++k) {
        if (!o.mesh.empty()) outputs.push_back(for_face(o.mesh, k, several));
        if (!o.textured_mesh.empty())
            for (const std::string& p : textured_obj_paths(for_face(o.textured_mesh, k, several), !model.texture.empty()))
                outputs.push_back(p);
        for (const MorphFrame& frame : frame_plan(k, Eigen::VectorXd::Zero(model.expression_rank()))) outputs.push_back(frame.file);
    }
    refuse_existing(outputs, existing);

    LandmarkFitOptions options = o.exact_points ? exact_point_options() : LandmarkFitOptions{};
    if (!o.method.empty()) options.method = parse_fit_method(o.method);
    options.slide_contour = o.slide_contour;
    options.camera = parse_camera_model(o.camera);
    options.focal_px = o.focal_px;
    if (photo.width > 0) options.least_focal_px = least_focal_px(photo.width, photo.height);
    std::vector<std::pair<LandmarkFit, LandmarkFitRecord>> results;
    Image overlay = photo;
    if (!o.overlay.empty() && photo.width == 0) {  // no photo: a white canvas that holds the points
        overlay.width = static_cast<int>(std::ceil(faces[0].points.row(0).maxCoeff() + 20));
        overlay.height = static_cast<int>(std::ceil(faces[0].points.row(1).maxCoeff() + 20));
        overlay.rgba.assign(static_cast<size_t>(overlay.width) * overlay.height * 4, 255);
    }
    for (int k = 0; k < static_cast<int>(faces.size()); ++k) {
        const FaceToFit& face = faces[static_cast<size_t>(k)];
        const LandmarkFit fit = fit_landmarks(model, face.points, options);
        const Eigen::VectorXd shape = model.synthesize(fit.shape.u2, fit.shape.u3);
        LandmarkFitRecord record = record_of(face, o.image, photo);
        if (!o.mesh.empty()) write_obj(for_face(o.mesh, k, several), shape, model.faces, existing);
        if (!o.textured_mesh.empty()) {
            const FaceTexture texture = extract_texture(model, shape, fit.camera, photo);
            write_textured_obj(for_face(o.textured_mesh, k, several), shape, model.faces, texture, existing);
            record.textured_mesh = for_face(o.textured_mesh, k, several);
            record.vertices_seen = texture.seen_count();
        }
        if (!o.overlay.empty()) overlay = landmark_fit_overlay(model, fit, face.points, overlay.width, overlay.height).raster(overlay);
        if (!targets.empty()) {
            std::error_code ec;
            fs::create_directories(frames_folder, ec);
            if (ec) throw InputError(frames_folder, "cannot create folder: " + ec.message());
            for (const MorphFrame& frame : frame_plan(k, fit.shape.u3)) {
                write_obj(frame.file, model.synthesize(fit.shape.u2, frame.expression), model.faces, existing);
                if (record.morph.empty() || record.morph.back().first != frame.target) record.morph.push_back({frame.target, {}});
                record.morph.back().second.push_back(frame.file);
            }
        }
        print_fit(model, face, fit);
        results.push_back({fit, record});
    }
    if (!o.overlay.empty()) write_png(overlay, o.overlay, existing);
    // One face: RESULT.json is its result; --face all: the list, most confident first.
    write_file_atomically(
        o.out, o.face == "all" ? landmark_fits_json(model, results) : landmark_fit_json(model, results[0].first, results[0].second),
        existing);
    std::printf("wrote %s\n", o.out.c_str());
    return 0;
}

}  // namespace

void register_fit_landmarks(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("fit-landmarks", "Fit camera, person and expression to 68 landmarks on a photo (Sec. VI)");
    auto o = std::make_shared<Options>();
    cmd->add_option("--model", o->model, "Model file");
    cmd->add_option("--data", o->data, "Train in memory on a dataset folder or 'builtin' instead");
    cmd->add_option("--landmarks", o->landmarks, "68 points in the iBUG .pts format (pixels)");
    cmd->add_option(
        "--image", o->image,
        std::string("Photo (PNG, JPEG): ") +
            (face_detection_available()
                 ? "its faces and their 68 points are found with dlib, unless --landmarks gives them; the texture's and overlay's source"
                 : "this build has no dlib, so give --landmarks; the texture's and overlay's source"));
    cmd->add_option("--face", o->face,
                    "Which detected face: 0 = most confident (default), 1, ..., or 'all' (RESULT.json then holds a list)");
    cmd->add_flag("--list-faces", o->list_faces, "Print the detected faces' boxes and confidences, most confident first, and exit");
    cmd->add_flag("--json", o->json, "With --list-faces: print JSON");
    cmd->add_option("--method", o->method,
                    "prop2 (the default for a detector's points: the expression's prior pulls towards apathy) or prop1 (Eq. 5; the "
                    "default with --exact-points)")
        ->check(CLI::IsMember({"prop1", "prop2"}));
    cmd->add_option("--out", o->out,
                    "RESULT.json: camera, coefficients, reprojection_error_px, emotion, strength, the face's box and confidence");
    cmd->add_flag("--slide-contour", o->slide_contour,
                  "Let the jaw points (0-16) slide to the silhouette as the head turns (off by default: on the photo benchmark it "
                  "doubled the fitted face's error)");
    cmd->add_flag("--exact-points", o->exact_points,
                  "The points are the model's own landmark vertices projected, within a pixel (synthetic data): light priors, every "
                  "point alike and on its vertex (a detector's or a hand's points need the defaults, which place dlib's points "
                  "where dlib puts them against the vertices)");
    cmd->add_option("--camera", o->camera,
                    "auto (the default: a pinhole where it draws the points clearly closer than the orthographic camera, as for a "
                    "face near the lens), orthographic (the paper's) or pinhole")
        ->check(CLI::IsMember({"auto", "orthographic", "pinhole"}));
    cmd->add_option("--focal-px", o->focal_px, "The photo's focal length in pixels, when known: the pinhole camera at that focal length")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--fixed-contour", o->fixed_contour, "Keep the jaw points on their vertices (the default; kept for old scripts)");
    cmd->add_option("--mesh", o->mesh, "Write the fitted mesh as OBJ");
    cmd->add_option("--textured-mesh", o->textured_mesh,
                    "Write the fitted mesh coloured from the photo where it is seen (Fig. 6b): OBJ + .mtl + PNG texture in the model's UV "
                    "layout (per-vertex colours without one)");
    cmd->add_option("--overlay", o->overlay, "Write a PNG of the landmarks and the projected fitted mesh over the photo");
    cmd->add_option("--morph-to", o->morph_to, "Training expressions to morph to from the fit, e.g. happiness_4,sadness_4");
    cmd->add_option("--frames", o->frames, "Frames per morph, the fit and the target included (default 10)")->check(CLI::Range(2, 1000));
    cmd->add_option("--frames-out", o->frames_out, "Folder for the morph meshes (default: RESULT's name + _frames)");
    add_force_flag(cmd, o->force);
    cmd->callback([&run, o] { run = [o] { return o->list_faces ? list_faces(*o) : fit_photo(*o); }; });
}

}  // namespace apathy::cli
