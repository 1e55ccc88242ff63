// The photo on the fitted face and the photo edited to a new expression, on planted photos whose
// answer is known and on the real photographs Debian's libdlib19.1 ships (PASCAL VOC images with
// 68 points per face in testing/training_with_face_landmarks.xml).
#include "apathy/atomic_file.hpp"
#include "apathy/face_detection.hpp"
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/photo_texture.hpp"
#include "fixtures.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

using namespace apathy;
using apathy::testing::builtin_model;
namespace fs = std::filesystem;

namespace {

const fs::path kFaces = "/usr/share/doc/libdlib19.1/examples/faces";

struct AnnotatedFace {
    std::string image;
    FaceBox box;
    Eigen::Matrix2Xd points;
};

// The two XML files' faces: <image file=...><box top left width height><part name x y/>...
std::vector<AnnotatedFace> annotated_faces() {
    std::vector<AnnotatedFace> faces;
    for (const char* file : {"testing_with_face_landmarks.xml", "training_with_face_landmarks.xml"}) {
        std::ifstream in(kFaces / file);
        std::stringstream text;
        text << in.rdbuf();
        const std::string xml = text.str();
        const std::regex image("<image file='([^']+)'"), box("<box top='(-?\\d+)' left='(-?\\d+)' width='(\\d+)' height='(\\d+)'"),
            part("<part name='(\\d+)' x='(-?\\d+)' y='(-?\\d+)'/>");
        std::string current;
        std::istringstream lines(xml);
        for (std::string line; std::getline(lines, line);) {
            std::smatch m;
            if (std::regex_search(line, m, image)) current = m[1];
            if (std::regex_search(line, m, box)) {
                faces.push_back(
                    {current, {std::stoi(m[2]), std::stoi(m[1]), std::stoi(m[3]), std::stoi(m[4]), 0}, Eigen::Matrix2Xd(2, 68)});
            }
            if (std::regex_search(line, m, part)) faces.back().points.col(std::stoi(m[1])) << std::stod(m[2]), std::stod(m[3]);
        }
    }
    return faces;
}

double overlap(const FaceBox& a, const FaceBox& b) {  // intersection over union
    const int x0 = std::max(a.left, b.left), x1 = std::min(a.left + a.width, b.left + b.width);
    const int y0 = std::max(a.top, b.top), y1 = std::min(a.top + a.height, b.top + b.height);
    const double inter = std::max(0, x1 - x0) * static_cast<double>(std::max(0, y1 - y0));
    return inter / (a.width * static_cast<double>(a.height) + b.width * static_cast<double>(b.height) - inter);
}

// The order statistic at or below the q-quantile (no interpolation).
double lower_quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

// A planted photo: the face seen by a known camera over a background whose colour encodes the
// position (red = x / width, green = y / height, blue 0.5), so that a vertex's colour says where
// the texture sampled it.
Image position_photo(int width, int height) {
    Image photo{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height * 4, 255)};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            uint8_t* p = &photo.rgba[(static_cast<size_t>(y) * width + x) * 4];
            p[0] = static_cast<uint8_t>(255 * x / (width - 1)), p[1] = static_cast<uint8_t>(255 * y / (height - 1)), p[2] = 128;
        }
    return photo;
}

}  // namespace

TEST_CASE("texture: the planted photo's colour where the face is seen, the part's material where it is not") {
    const Model& model = builtin_model();
    const Eigen::VectorXd shape = model.synthesize(model.person_coefficients(5), model.apathy_coefficients());  // lips closed
    const PhotoCamera camera = PhotoCamera::from_angles(20, 5, 0, 1.6, {256, 256});
    const Image photo = position_photo(512, 512);
    const FaceTexture texture = extract_texture(model, shape, camera, photo);
    REQUIRE(texture.vertex_colours.cols() == model.vertex_count());
    int checked = 0;
    double worst = 0;
    for (Eigen::Index v = 0; v < model.vertex_count(); ++v) {
        if (!texture.seen[static_cast<size_t>(v)]) continue;
        const Eigen::Vector2d at = camera.project(shape.segment<3>(3 * v));
        worst =
            std::max({worst, std::abs(texture.vertex_colours(0, v) - at.x() / 511), std::abs(texture.vertex_colours(1, v) - at.y() / 511)});
        ++checked;
    }
    MESSAGE(checked << " vertices seen; worst colour error " << worst << " (1/255 = 0.0039)");
    CHECK(checked > 3000);
    CHECK(worst < 0.006);
    // Hidden: the gums and mouth behind the lips, the teeth but for a few incisor vertices
    // between them (the kit's neutral parts the lips a little), and the scalp and neck, which
    // never take the photo (a photo shows hair and clothes there).
    std::map<std::string, int> seen;
    for (const std::string part : {"teeth", "gums", "mouth", "head"})
        for (int v : model.parts.vertices_of(part)) seen[part] += texture.seen[static_cast<size_t>(v)];
    MESSAGE("seen: teeth " << seen["teeth"] << " of 4412, gums " << seen["gums"] << ", mouth " << seen["mouth"] << ", head "
                           << seen["head"]);
    CHECK(seen["teeth"] < 110);  // 2.5%: the front incisors between the parted lips, no more
    CHECK(seen["gums"] == 0);
    CHECK(seen["mouth"] == 0);
    CHECK(seen["head"] == 0);
    // The atlas: one 512-pixel tile per UV tile and one for the eyes; the seen face is the photo's.
    CHECK(texture.atlas.height == 512);
    CHECK(texture.atlas.width == 5 * 512);
    CHECK(texture.atlas_face_uv.cols() == model.faces.cols());
    CHECK(texture.atlas_uv.minCoeff() >= -0.01);
    CHECK(texture.atlas_uv.maxCoeff() <= 1.01);
}

TEST_CASE("rasterize: the nearer of two overlapping triangles wins, pixel centres at integers") {
    Eigen::VectorXd shape(18);
    shape << 0, 0, 0, 10, 0, 0, 0, 10, 0,  // z = 0
        0, 0, 5, 10, 0, 5, 0, 10, 5;       // the same, nearer
    Eigen::Matrix3Xi faces(3, 2);
    faces << 0, 3, 1, 4, 2, 5;
    const PhotoCamera camera = PhotoCamera::from_angles(0, 0, 0, 1, {0, 10});  // x right, y down from 10
    const Raster r = rasterize(shape, faces, camera, 12, 12);
    CHECK(r.at(1, 8) == 1);  // inside both: the nearer
    CHECK(r.at(11, 11) == -1);
    CHECK(r.at(0, 10) == 1);  // the corner (0, 0) -> pixel (0, 10)
    CHECK(r.at(9, 1) == -1);  // outside the hypotenuse
}

// The raster against its definition: every triangle tried at every pixel centre of its box and
// the nearest kept. The rasteriser skips triangles its first pass proves hidden; seen from behind
// (the back of the head faces the camera) and from below (into the open neck) nothing may go.
TEST_CASE("rasterize: the front surface of trying every triangle at every pixel, from every side") {
    const Model& model = builtin_model();
    const Eigen::VectorXd shape = model.synthesize(model.person_coefficients(5), model.emotion_coefficients("surprise", 4));
    constexpr int kSize = 200;
    for (const auto& view : std::vector<std::pair<double, double>>{{0, 0}, {40, -15}, {180, 0}, {0, -75}, {150, 60}}) {
        const double yaw = view.first, pitch = view.second;  // named, not bound: clang's CAPTURE cannot take a binding
        const PhotoCamera camera = PhotoCamera::from_angles(yaw, pitch, 0, 0.6, {kSize / 2.0, kSize / 2.0});
        const Raster fast = rasterize(shape, model.faces, camera, kSize, kSize);
        std::vector<float> depth(kSize * kSize, -std::numeric_limits<float>::infinity());
        std::vector<int> nearest(kSize * kSize, -1);
        for (Eigen::Index t = 0; t < model.faces.cols(); ++t) {
            Eigen::Vector2d p[3];
            double z[3];
            for (int k = 0; k < 3; ++k) {
                const Eigen::Vector3d x = shape.segment<3>(3 * model.faces(k, t));
                p[k] = camera.project(x), z[k] = camera.scale * camera.rotation.row(2).dot(x);
            }
            const double area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
            if (std::abs(area) < 1e-9) continue;
            for (int y = std::max(0, static_cast<int>(std::ceil(std::min({p[0].y(), p[1].y(), p[2].y()}))));
                 y <= std::min(kSize - 1, static_cast<int>(std::floor(std::max({p[0].y(), p[1].y(), p[2].y()})))); ++y)
                for (int x = std::max(0, static_cast<int>(std::ceil(std::min({p[0].x(), p[1].x(), p[2].x()}))));
                     x <= std::min(kSize - 1, static_cast<int>(std::floor(std::max({p[0].x(), p[1].x(), p[2].x()})))); ++x) {
                    auto edge = [&](int i, int j) { return (p[j] - p[i]).x() * (y - p[i].y()) - (p[j] - p[i]).y() * (x - p[i].x()); };
                    const double w0 = edge(1, 2) / area, w1 = edge(2, 0) / area, w2 = 1 - w0 - w1;
                    const double d = w0 * z[0] + w1 * z[1] + w2 * z[2];
                    const size_t i = static_cast<size_t>(y) * kSize + static_cast<size_t>(x);
                    if (w0 < -1e-6 || w1 < -1e-6 || w2 < -1e-6 || d <= depth[i]) continue;
                    depth[i] = static_cast<float>(d), nearest[i] = static_cast<int>(t);
                }
        }
        // Pixel centres on an edge (to float rounding) may go to either triangle or to none.
        long covered = 0, differ = 0, deeper = 0;
        for (size_t i = 0; i < nearest.size(); ++i) {
            covered += nearest[i] >= 0;
            differ += nearest[i] != fast.triangle[i];
            deeper += nearest[i] >= 0 && fast.triangle[i] >= 0 && std::abs(depth[i] - fast.depth[i]) > 0.01f;
        }
        CAPTURE(yaw);
        CAPTURE(pitch);
        MESSAGE("yaw " << yaw << ", pitch " << pitch << ": " << covered << " pixels covered, " << differ << " with another triangle, "
                       << deeper << " at another depth");
        CHECK(covered > 5000);
        CHECK(differ <= covered / 1000);
        CHECK(deeper <= covered / 1000);
    }
}

TEST_CASE("real photos: faces ranked by confidence match the annotated ones, and every annotated face fits") {
    if (!fs::exists(kFaces / "testing_with_face_landmarks.xml")) {
        MESSAGE("skipped: Debian's libdlib19.1 examples (" << kFaces.string() << ") are not installed");
        return;
    }
    const std::vector<AnnotatedFace> faces = annotated_faces();
    REQUIRE(faces.size() == 43);
    const Model& model = builtin_model();
    std::vector<double> errors, relative;
    for (const AnnotatedFace& face : faces) {
        const LandmarkFit fit = fit_landmarks(model, face.points);
        errors.push_back(fit.reprojection_error_px);
        relative.push_back(fit.reprojection_error_px / face.box.width);
    }
    MESSAGE("43 annotated faces (boxes " << 37 << "-" << 180 << " px): reprojection error median " << lower_quantile(errors, 0.5)
                                         << " px, p90 " << lower_quantile(errors, 0.9) << ", max " << lower_quantile(errors, 1.0)
                                         << "; relative to the box width median " << lower_quantile(relative, 0.5) << ", max "
                                         << lower_quantile(relative, 1.0));
    CHECK(lower_quantile(relative, 0.5) < 0.04);
    CHECK(lower_quantile(relative, 1.0) < 0.12);
    if (!face_detection_available()) {
        MESSAGE("skipped the detector's part: this build has no dlib");
        return;
    }
    int matched = 0;
    std::string image_seen;
    for (const AnnotatedFace& face : faces) {
        const Image photo = read_image((kFaces / face.image).string());
        const std::vector<FaceBox> found = detect_faces(photo, face.image);
        for (size_t i = 1; i < found.size(); ++i) CHECK(found[i - 1].confidence >= found[i].confidence);
        double best = 0;
        for (const FaceBox& f : found) best = std::max(best, overlap(f, face.box));
        matched += best > 0.5;
    }
    MESSAGE(matched << " of 43 annotated faces found by the detector (box overlap > 0.5)");
    CHECK(matched >= 40);
}

TEST_CASE("photo edit on real photos: a round trip returns the photo, and the background stays untouched") {
    if (!fs::exists(kFaces / "testing_with_face_landmarks.xml")) {
        MESSAGE("skipped: Debian's libdlib19.1 examples are not installed");
        return;
    }
    const Model& model = builtin_model();
    const std::vector<AnnotatedFace> faces = annotated_faces();
    for (const AnnotatedFace& face : faces) {
        if (face.image != "2008_001322.jpg" && face.image != "2009_004587.jpg") continue;
        CAPTURE(face.image);
        const Image photo = read_image((kFaces / face.image).string());
        const LandmarkFit fit = fit_landmarks(model, face.points);
        const Eigen::VectorXd fitted = model.synthesize(fit.shape.u2, fit.shape.u3);
        // The round trip: no new expression, the photo itself, byte for byte ...
        CHECK(edit_photo(model, fitted, fitted, fit.camera, photo).rgba == photo.rgba);
        // ... and the re-render alone, before any blending, is the photo wherever it covers.
        const PhotoRender same = render_with_photo(model, fitted, fitted, fit.camera, photo);
        // (Pixels where the fitted face hid part of itself, beside the nose and inside the lips,
        // take the filled texture, and so do occluders, whose colours are not the face's: the
        // rest take their own pixel.)
        const std::vector<char> occluders = find_occluders(model, fitted, fit.camera, photo);
        int covered = 0, off = 0;
        for (size_t i = 0; i < photo.rgba.size(); i += 4) {
            if (!same.image.rgba[i + 3] || (!occluders.empty() && occluders[i / 4])) continue;
            int worst = 0;
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst,
                                 std::abs(int(same.image.rgba[i + static_cast<size_t>(c)]) - int(photo.rgba[i + static_cast<size_t>(c)])));
            off += worst > 2;
            ++covered;
        }
        MESSAGE(covered << " pixels covered; " << off << " of them off the photo by more than 2 levels in the unblended re-render");
        CHECK(covered > 1000);
        CHECK(off == 0);
        // A new expression changes the face and nothing far from it.
        const Eigen::VectorXd surprised = model.synthesize(fit.shape.u2, model.emotion_coefficients("surprise", 4));
        const Image edited = edit_photo(model, fitted, surprised, fit.camera, photo);
        const Raster cover = rasterize(surprised, model.faces, fit.camera, photo.width, photo.height);
        const int margin = 2 * PhotoEditOptions{}.feather_pixels + 2;
        long changed_inside = 0, changed_far = 0;
        for (int y = 0; y < photo.height; ++y)
            for (int x = 0; x < photo.width; ++x) {
                bool near = false;
                for (int dy = -margin; dy <= margin && !near; dy += margin)
                    for (int dx = -margin; dx <= margin && !near; dx += margin) {
                        const int nx = std::clamp(x + dx, 0, photo.width - 1), ny = std::clamp(y + dy, 0, photo.height - 1);
                        near = cover.at(nx, ny) >= 0;
                    }
                const size_t i = 4 * (static_cast<size_t>(y) * photo.width + x);
                const bool differs =
                    edited.rgba[i] != photo.rgba[i] || edited.rgba[i + 1] != photo.rgba[i + 1] || edited.rgba[i + 2] != photo.rgba[i + 2];
                if (cover.at(x, y) >= 0)
                    changed_inside += differs;
                else if (!near)
                    changed_far += differs;
            }
        MESSAGE("surprise 4: " << changed_inside << " pixels changed on the face, " << changed_far << " far from it");
        CHECK(changed_inside > 200);
        CHECK(changed_far == 0);
    }
}

// The two example photos whose small faces showed the most specks (single pixels along a dropped
// jaw and in the hair over a brow, left when a repair changed a neighbour's neighbourhood), fitted
// to their annotated points and edited to every emotion at level 4.
TEST_CASE("photo edit on real photos: no specks on any edit of the small faces of two crowded photos") {
    if (!fs::exists(kFaces / "testing_with_face_landmarks.xml")) {
        MESSAGE("skipped: Debian's libdlib19.1 examples are not installed");
        return;
    }
    const Model& model = builtin_model();
    double worst = 0;
    int edits = 0;
    for (const AnnotatedFace& face : annotated_faces()) {
        if (face.image != "2008_004176.jpg" && face.image != "2008_007676.jpg") continue;
        CAPTURE(face.image);
        const Image photo = read_image((kFaces / face.image).string());
        const LandmarkFit fit = fit_landmarks(model, face.points);
        const PhotoEditor editor(model, model.synthesize(fit.shape.u2, fit.shape.u3), fit.camera, photo);
        for (const std::string emotion : {"anger", "disgust", "fear", "happiness", "sadness", "surprise"}) {
            CAPTURE(emotion);
            const Eigen::VectorXd edited = model.synthesize(fit.shape.u2, model.emotion_coefficients(emotion, 4));
            const double specks =
                speckle_fraction(photo, editor.edit(edited), mouth_pixels(model, edited, fit.camera, photo.width, photo.height));
            CHECK(specks <= 0.001);
            worst = std::max(worst, specks), ++edits;
        }
    }
    MESSAGE(edits << " edits, the worst with " << 100 * worst << "% specks");
    CHECK(edits >= 60);
}

TEST_CASE("textured OBJ: an atlas with vt where the model has UVs, per-vertex colours where it has none") {
    const fs::path d = fs::temp_directory_path() / ("apathy_textured_" + std::to_string(::getpid()));
    fs::create_directories(d);
    const Image photo = position_photo(256, 256);
    const PhotoCamera camera = PhotoCamera::from_angles(0, 0, 0, 0.8, {128, 128});
    const Model procedural = train_on_data("procedural");  // no UV layout
    const Eigen::VectorXd shape = procedural.synthesize(procedural.person_coefficients(0), procedural.apathy_coefficients());
    const FaceTexture plain = extract_texture(procedural, shape, camera, photo);
    CHECK(plain.atlas.width == 0);
    write_textured_obj((d / "plain.obj").string(), shape, procedural.faces, plain);
    CHECK(fs::exists(d / "plain.mtl"));
    CHECK_FALSE(fs::exists(d / "plain.png"));
    std::ifstream in(d / "plain.obj");
    std::string line;
    int coloured = 0, vt = 0;
    while (std::getline(in, line)) {
        double x, y, z, r, g, b;
        coloured += std::sscanf(line.c_str(), "v %lf %lf %lf %lf %lf %lf", &x, &y, &z, &r, &g, &b) == 6;
        vt += line.rfind("vt ", 0) == 0;
    }
    CHECK(coloured == procedural.vertex_count());
    CHECK(vt == 0);
    CHECK_THROWS_AS(write_textured_obj((d / "plain.obj").string(), shape, procedural.faces, plain),
                    FileExistsError);  // never replaced unasked
    fs::remove_all(d);
}
