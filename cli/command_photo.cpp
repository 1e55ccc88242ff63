// `apathy fit-landmarks`: 68 points on a photo (a .pts file, or found by dlib) to camera,
// person and expression (paper Sec. VI), then optionally the mesh, an overlay and morph frames
// from the fitted expression towards training expressions (Fig. 7).
#include "commands.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/face_detection.hpp"
#include "apathy/figures.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/sources.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

namespace apathy::cli {

void register_fit_landmarks(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("fit-landmarks", "Fit camera, person and expression to 68 landmarks on a photo (Sec. VI)");
    struct Options {
        std::string model, data, landmarks, image, method = "prop1", out, mesh, overlay, morph_to, frames_out;
        int frames = 10;
        bool fixed_contour = false, force = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--model", o->model, "Model file");
    cmd->add_option("--data", o->data, "Train in memory on a dataset folder or 'builtin' instead");
    cmd->add_option("--landmarks", o->landmarks, "68 points in the iBUG .pts format (pixels)");
    cmd->add_option("--image", o->image,
                    std::string("Photo (PNG, JPEG): ") +
                        (face_detection_available() ? "its face and 68 points are found with dlib, unless --landmarks gives them; the overlay's background"
                                                    : "this build has no dlib, so give --landmarks; the overlay's background"));
    cmd->add_option("--method", o->method, "prop1 (Eq. 5) or prop2 (on the apathy-centred axes)")->check(CLI::IsMember({"prop1", "prop2"}));
    cmd->add_option("--out", o->out, "RESULT.json: camera, coefficients, reprojection_error_px, emotion, strength")->required();
    cmd->add_flag("--fixed-contour", o->fixed_contour,
                  "Keep the jaw points (0-16) on their vertices instead of sliding them to the silhouette (for points that are projected model vertices, not a detector's)");
    cmd->add_option("--mesh", o->mesh, "Write the fitted mesh as OBJ");
    cmd->add_option("--overlay", o->overlay, "Write a PNG of the landmarks and the projected fitted mesh over the photo");
    cmd->add_option("--morph-to", o->morph_to, "Training expressions to morph to from the fit, e.g. happiness_4,sadness_4");
    cmd->add_option("--frames", o->frames, "Frames per morph, the fit and the target included (default 10)")->check(CLI::Range(2, 1000));
    cmd->add_option("--frames-out", o->frames_out, "Folder for the morph meshes (default: RESULT's name + _frames)");
    add_force_flag(cmd, o->force);
    cmd->callback([&run, o] {
        run = [o] {
            const Existing existing = existing_policy(o->force);
            if (o->landmarks.empty() && o->image.empty()) throw InputError("fit-landmarks needs --landmarks FILE.pts or --image PHOTO");
            Model model = load_or_train(o->model, o->data);
            // Check the morph targets before any work, so a typo costs nothing.
            const auto targets = named_expressions(model, o->morph_to);
            std::string frames_folder = o->frames_out;
            if (frames_folder.empty())
                frames_folder = (std::filesystem::path(o->out).parent_path() / std::filesystem::path(o->out).stem()).string() + "_frames";
            auto frame_file = [&](const std::string& target, int k) {
                char file[64];
                std::snprintf(file, sizeof file, "/%s_%03d.obj", target.c_str(), k);
                return frames_folder + file;
            };
            std::vector<std::string> outputs = {o->out};
            if (!o->mesh.empty()) outputs.push_back(o->mesh);
            if (!o->overlay.empty()) outputs.push_back(o->overlay);
            for (const auto& target : targets)
                for (int k = 0; k < o->frames; ++k) outputs.push_back(frame_file(target.first, k));
            refuse_existing(outputs, existing);
            Image photo;
            if (!o->image.empty()) photo = read_png(o->image);
            Eigen::Matrix2Xd points;
            std::string points_source;
            if (!o->landmarks.empty()) {
                points = read_pts(o->landmarks);
                points_source = o->landmarks;
                const auto set = model.landmarks.find("ibug68");
                if (set != model.landmarks.end() && points.cols() != static_cast<Eigen::Index>(set->second.size()))
                    throw InputError(o->landmarks, std::to_string(points.cols()) + " points, the model's ibug68 set has " +
                                                       std::to_string(set->second.size()));
            } else {
                points = detect_face_landmarks(photo, o->image).landmarks;
                points_source = "dlib on " + o->image;
            }
            LandmarkFitOptions options;
            options.method = parse_fit_method(o->method);
            options.slide_contour = !o->fixed_contour;
            const LandmarkFit fit = fit_landmarks(model, points, options);

            nlohmann::json result = nlohmann::json::parse(landmark_fit_json(model, fit));
            result["landmarks_from"] = points_source;
            if (!o->image.empty()) result["image"] = {{"path", o->image}, {"width", photo.width}, {"height", photo.height}};
            if (!o->mesh.empty()) write_obj(o->mesh, model.synthesize(fit.shape.u2, fit.shape.u3), model.faces, existing);
            if (!o->overlay.empty()) {
                int width = photo.width, height = photo.height;
                if (photo.width == 0) {  // no photo: a white canvas that holds the points
                    width = static_cast<int>(std::ceil(points.row(0).maxCoeff() + 20));
                    height = static_cast<int>(std::ceil(points.row(1).maxCoeff() + 20));
                }
                write_png(landmark_fit_overlay(model, fit, points, width, height).raster(photo), o->overlay, existing);
            }
            if (!targets.empty()) {
                std::error_code ec;
                std::filesystem::create_directories(frames_folder, ec);
                if (ec) throw InputError(frames_folder, "cannot create folder: " + ec.message());
                for (const auto& [name, target] : targets) {
                    std::vector<std::string> files;
                    for (int k = 0; k < o->frames; ++k) {
                        const double t = static_cast<double>(k) / (o->frames - 1);
                        const std::string file = frame_file(name, k);
                        write_obj(file, model.synthesize(fit.shape.u2, (1 - t) * fit.shape.u3 + t * target), model.faces, existing);
                        files.push_back(file);
                    }
                    result["morph"].push_back({{"to", name}, {"frames", files}});
                }
            }
            write_file_atomically(o->out, result.dump(2) + "\n", existing);
            const Eigen::Vector3d angles = fit.camera.yaw_pitch_roll();
            std::printf("camera: yaw %.1f, pitch %.1f, roll %.1f degrees, scale %.4g px per unit\n", angles[0], angles[1], angles[2],
                        fit.camera.scale);
            std::printf("reprojection error %.3f px (RMS over %d landmarks, %d alternations)\n", fit.reprojection_error_px,
                        static_cast<int>(points.cols()), fit.iterations);
            if (result.contains("emotion"))
                std::printf("nearest emotion %s at strength %.3f\n", result["emotion"].get<std::string>().c_str(), fit.shape.reading.strength);
            std::printf("wrote %s\n", o->out.c_str());
            return 0;
        };
    });
}

}  // namespace apathy::cli
