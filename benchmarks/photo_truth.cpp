// The photo benchmark with ground truth (docs/PHOTO_BENCHMARK.md): photo-like images of persons
// the built-in model was not trained on, at known emotions, levels, views and lights, put through
// the user's pipeline (dlib finds the face and its 68 points, fit_landmarks fits them), and
// scored against the truth: the emotion read at each level, the strength error, the fitted
// neutral face's 3D error over the face after a similarity alignment (as the NoW challenge
// aligns), and how far each fitted head lies from the training persons (person_typicality.hpp).
//
// The skin is real: each unseen head is painted with the colours of a dlib example photo's fitted
// face, so the detector sees photo skin, eyes and lips; the head is shaded by one of three lights
// and drawn over a soft background, rendered at twice the size and filtered down.
//
// Run: build/benchmarks/apathy_photo_truth [--persons N] [--views V] [--person-weights 300,1000] [--expression-weights 3,30]
//      [--method prop1|prop2] [--real-photos yes]   (the latter: the labelled real photos over the weights, then stop)
//      [--close-up-mm 400] [--pinhole-gains 0.02,0.05]   (the cameras' table on pinhole renders with the camera
//      that close, auto at each gain, then stop)
//      [--learn-correction N] [--variants no]   (a correction of dlib's points learned on N other persons' renders,
//      detector_correction.hpp, scored with each reading, and on the real photos with --real-photos yes; --variants no
//      skips the other variants' rows)
//      [--learn-landmarks yes] [--save DIR]
#include "apathy/face_detection.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/morph.hpp"
#include "apathy/person_typicality.hpp"
#include "apathy/photo_texture.hpp"
#include "detector_correction.hpp"
#include "sources.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {
using namespace apathy;
using benchmark::DetectorCorrection;

std::vector<std::string> g_confusions;  // one line per scored variant, printed after the table
const char* const kDefaultsRow = "the defaults (dlib's offsets, group spreads, fixed jaw, coordinates)";

const char* const kPhotoFolder = "/usr/share/doc/libdlib19.1/examples/faces/";
// Photos whose largest face is near frontal and uncovered, for the skin (not for scoring).
const std::vector<std::string> kSkinPhotos = {"2008_002470.jpg", "2009_004587.jpg", "2008_001322.jpg"};

struct View {
    double yaw, pitch;
    int light;
};
constexpr int kSize = 480;  // the renders' width and height
// What the command line sets for a photo of the renders' size: the focal length's least estimate.
const double kLeastFocalPx = least_focal_px(kSize, kSize);
// Yaw -40..40 and pitch -20..20 degrees, three lights: front, a key light from the upper left, and
// one from above (as a ceiling lamp).
const std::array<Eigen::Vector3f, 3> kLights = {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(-0.55f, 0.35f, 0.76f).normalized(),
                                                Eigen::Vector3f(0.1f, 0.7f, 0.7f).normalized()};

std::vector<View> all_views() {
    std::vector<View> out;
    int i = 0;
    for (double pitch : {0.0, -20.0, 20.0})
        for (double yaw : {0.0, -20.0, 20.0, -40.0, 40.0}) out.push_back({yaw, pitch, i++ % 3});
    return out;
}

// The head painted with `colours`, lit by `light` (camera coordinates), over a soft background:
// rendered at twice `size` and box-filtered down.
Image render_photo_like(const Model& model, const Eigen::VectorXd& shape, const Eigen::Matrix3Xf& colours, const PhotoCamera& camera,
                        const Eigen::Vector3f& light, int size, uint64_t seed) {
    const int big = 2 * size;
    PhotoCamera doubled = camera;
    doubled.scale *= 2;
    doubled.translation *= 2;
    const Raster raster = rasterize(shape, model.faces, doubled, big, big);
    Eigen::VectorXf normals;
    compute_vertex_normals(shape, model.faces, normals);
    const Eigen::Matrix3f R = camera.rotation.cast<float>();
    std::mt19937_64 random(seed);
    std::normal_distribution<float> grain(0, 0.012f);
    std::vector<Eigen::Vector3f> pixels(static_cast<size_t>(big) * static_cast<size_t>(big));
    for (int y = 0; y < big; ++y)
        for (int x = 0; x < big; ++x) {
            const size_t i = static_cast<size_t>(y) * static_cast<size_t>(big) + static_cast<size_t>(x);
            const int t = raster.triangle[i];
            if (t < 0) {  // a wall lit from one side
                const float g =
                    0.45f + 0.2f * static_cast<float>(x) / static_cast<float>(big) - 0.1f * static_cast<float>(y) / static_cast<float>(big);
                pixels[i] = Eigen::Vector3f(g, g * 0.97f, g * 0.92f);
                continue;
            }
            Eigen::Vector3f albedo = Eigen::Vector3f::Zero(), normal = Eigen::Vector3f::Zero();
            for (int c = 0; c < 3; ++c) {
                const int v = model.faces(c, t);
                albedo += raster.weights[i][c] * colours.col(v);
                normal += raster.weights[i][c] * normals.segment<3>(3 * static_cast<Eigen::Index>(v));
            }
            normal = (R * normal).normalized();  // camera axes: x right, y up, z towards the camera
            const float diffuse = std::max(0.0f, normal.dot(light));
            // The photo's colours are already lit once: a soft second light keeps them photo-like.
            pixels[i] = albedo * (0.55f + 0.6f * diffuse);
        }
    Image out;
    out.width = out.height = size;
    out.rgba.resize(static_cast<size_t>(size) * static_cast<size_t>(size) * 4);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            Eigen::Vector3f sum = Eigen::Vector3f::Zero();
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx)
                    sum += pixels[static_cast<size_t>(2 * y + dy) * static_cast<size_t>(big) + static_cast<size_t>(2 * x + dx)];
            const float noise = grain(random);
            uint8_t* q = &out.rgba[(static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x)) * 4];
            for (int c = 0; c < 3; ++c) q[c] = static_cast<uint8_t>(std::clamp(std::lround(255.0f * (sum[c] / 4 + noise)), 0L, 255L));
            q[3] = 255;
        }
    return out;
}

// Mean distance (mm) between corresponding vertices after the similarity transform that best maps
// `fitted` onto `truth` over `vertices` (Umeyama).
double aligned_error_mm(const Eigen::VectorXd& fitted, const Eigen::VectorXd& truth, const std::vector<int>& vertices) {
    const Eigen::Index n = static_cast<Eigen::Index>(vertices.size());
    // Dynamic sizes: GCC 12 misreads Umeyama's fixed 3-vector means under AVX-512 (-Warray-bounds).
    Eigen::MatrixXd a(3, n), b(3, n);
    for (Eigen::Index i = 0; i < n; ++i) {
        a.col(i) = fitted.segment<3>(3 * vertices[static_cast<size_t>(i)]);
        b.col(i) = truth.segment<3>(3 * vertices[static_cast<size_t>(i)]);
    }
    const Eigen::MatrixXd T = Eigen::umeyama(a, b, true);
    const Eigen::MatrixXd moved = (T.topLeftCorner(3, 3) * a).colwise() + T.topRightCorner(3, 1).col(0);
    return (moved - b).colwise().norm().mean();
}

double median(std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct Sample {
    int person, expression;
    View view;
    Eigen::Matrix2Xd points;  // dlib's 68
    PhotoCamera camera;       // the true one
    bool found = false;
};

struct Options {
    int persons = 6, views_per_face = 2;
    bool learn_landmarks = false, real_photos = false;
    int correction_persons = 0;         // > 0: learn the detector correction on a draw of this many persons
    int offset_persons = 0;             // > 0: learn the points' offsets from their vertices on a draw of this many persons
    bool skip_variants = false;         // --variants no: with a correction, the defaults' row and the corrected rows only
    double close_up_mm = 0;             // > 0: the close-up table only, the camera this far from the face
    std::vector<double> pinhole_gains;  // the close-up table's auto rows (empty: the default's)
    // Empty: the defaults' own (LandmarkFitOptions).
    std::vector<double> person_weights, expression_weights;
    std::string method;  // empty: the defaults' own
    std::string save;
};

std::vector<double> numbers(const std::string& list) {  // "3,30,300"
    std::vector<double> out;
    size_t start = 0;
    while (start < list.size()) {
        const size_t comma = list.find(',', start);
        out.push_back(std::stod(list.substr(start, comma - start)));
        start = comma == std::string::npos ? list.size() : comma + 1;
    }
    return out;
}

// The weights asked for, else the defaults' one.
std::vector<double> or_default(const std::vector<double>& asked, double fallback) {
    return asked.empty() ? std::vector<double>{fallback} : asked;
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string key = argv[i], value = argv[i + 1];
        if (key == "--persons")
            o.persons = std::stoi(value);
        else if (key == "--learn-landmarks")
            o.learn_landmarks = value == "yes";
        else if (key == "--variants")
            o.skip_variants = value == "no";
        else if (key == "--learn-correction")
            o.correction_persons = std::stoi(value);
        else if (key == "--learn-offsets")
            o.offset_persons = std::stoi(value);
        else if (key == "--views")
            o.views_per_face = std::stoi(value);
        else if (key == "--save")
            o.save = value;
        else if (key == "--person-weights")
            o.person_weights = numbers(value);
        else if (key == "--expression-weights")
            o.expression_weights = numbers(value);
        else if (key == "--method")
            o.method = value;
        else if (key == "--real-photos")
            o.real_photos = value == "yes";
        else if (key == "--close-up-mm")
            o.close_up_mm = std::stod(value);
        else if (key == "--pinhole-gains")
            o.pinhole_gains = numbers(value);
        else {
            std::fprintf(stderr, "unknown option %s\n", key.c_str());
            std::exit(2);
        }
    }
    return o;
}

// The images of one draw of unseen persons (the built-in cohort's recipe and modes, another seed),
// with dlib's points on each.
struct PhotoSet {
    IctCohort cohort;
    std::vector<Sample> samples;
    int found = 0;
};

// The true camera of a sample: the landmarks' centre at the image's centre, the face about 200 px
// wide there, orthographic or (close_up_mm > 0) a pinhole that far from the landmarks' centre.
PhotoCamera sample_camera(const View& view, const Eigen::Vector3d& centre, double close_up_mm, int size) {
    PhotoCamera camera = PhotoCamera::from_angles(view.yaw, view.pitch, 0, 1.45, Eigen::Vector2d::Zero());
    if (close_up_mm > 0) {
        const double centre_height = camera.rotation.row(2).dot(centre);  // towards the camera
        camera.distance = close_up_mm + centre_height;
        camera.scale = 1.45 * close_up_mm / camera.distance;
    }
    camera.translation = Eigen::Vector2d(size / 2.0, size / 2.0) - camera.project(centre);
    return camera;
}

PhotoSet make_photo_set(const Model& model, const std::vector<Eigen::Matrix3Xf>& skins, const Options& options, uint64_t seed,
                        const std::string& save) {
    PhotoSet set{builtin_cohort(options.persons, seed), {}, 0};
    const FactoredDataset& data = set.cohort.data;
    const std::vector<int>& landmark_vertices = model.landmarks.at("ibug68");
    const std::vector<View> views = all_views();
    for (int p = 0; p < data.person_count(); ++p)
        for (int e = 0; e < data.expression_count(); ++e) {
            const Eigen::VectorXd shape = data.shape(p, e);
            for (int k = 0; k < options.views_per_face; ++k) {
                Sample s;
                s.person = p, s.expression = e;
                s.view = views[static_cast<size_t>((p * 7 + e * options.views_per_face + k) % static_cast<int>(views.size()))];
                Eigen::Vector3d centre = Eigen::Vector3d::Zero();
                for (int v : landmark_vertices) centre += shape.segment<3>(3 * v);
                centre /= static_cast<double>(landmark_vertices.size());
                s.camera = sample_camera(s.view, centre, options.close_up_mm, kSize);
                const Image image =
                    render_photo_like(model, shape, skins[static_cast<size_t>(p) % skins.size()], s.camera,
                                      kLights[static_cast<size_t>(s.view.light)], kSize, seed * 100000 + set.samples.size());
                const std::string name = "s" + std::to_string(seed) + "_p" + std::to_string(p) + "_" +
                                         data.labels.expressions[static_cast<size_t>(e)].name() + "_" + std::to_string(k) + ".png";
                if (!save.empty() && k == 0 && (e % 4 == 0)) write_png(image, save + "/" + name, Existing::replace);
                try {
                    s.points = detect_face_landmarks(image, name).landmarks;
                    s.found = true;
                    ++set.found;
                } catch (const InputError&) {}
                set.samples.push_back(std::move(s));
            }
        }
    return set;
}

// For each of the 68 points, the face vertex whose projection through the true camera lies
// nearest dlib's point, in the mean over the set (the jaw's only in near-front views, where the
// contour does not slide far): where dlib's conventions put each point on these faces.
struct LearnedLandmarks {
    std::vector<int> vertices;
    std::vector<double> spread;  // each point's RMS distance from dlib's, relative (mean of 1/spread^2 = 1)
};
LearnedLandmarks learn_landmarks(const Model& model, const PhotoSet& set, const std::vector<int>& face_vertices) {
    const std::vector<int>& current = model.landmarks.at("ibug68");
    std::vector<int> out = current;
    const FactoredDataset& data = set.cohort.data;
    const Eigen::Index n = static_cast<Eigen::Index>(face_vertices.size());
    Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(n, 68);
    Eigen::VectorXi counts = Eigen::VectorXi::Zero(68);
    for (const Sample& s : set.samples) {
        if (!s.found) continue;
        const Eigen::VectorXd shape = data.shape(s.person, s.expression);
        const bool near_front = std::abs(s.view.yaw) <= 20;
        Eigen::Matrix2Xd projected(2, n);
        for (Eigen::Index i = 0; i < n; ++i)
            projected.col(i) = s.camera.project(shape.segment<3>(3 * face_vertices[static_cast<size_t>(i)]));
        for (int l = 0; l < 68; ++l) {
            if (l < 17 && !near_front) continue;
            cost.col(l) += (projected.colwise() - s.points.col(l)).colwise().squaredNorm().transpose() / (s.camera.scale * s.camera.scale);
            ++counts[l];
        }
    }
    double before = 0, after = 0, inverse_sum = 0;
    std::vector<double> spread(68, 1.0);
    for (int l = 0; l < 68; ++l) {
        if (counts[l] == 0) continue;
        Eigen::Index best = 0;
        cost.col(l).minCoeff(&best);
        out[static_cast<size_t>(l)] = face_vertices[static_cast<size_t>(best)];
        spread[static_cast<size_t>(l)] = std::sqrt(cost(best, l) / counts[l]);
        after += spread[static_cast<size_t>(l)];
        inverse_sum += 1 / (spread[static_cast<size_t>(l)] * spread[static_cast<size_t>(l)]);
        const auto it = std::find(face_vertices.begin(), face_vertices.end(), current[static_cast<size_t>(l)]);
        if (it != face_vertices.end()) before += std::sqrt(cost(it - face_vertices.begin(), l) / counts[l]);
    }
    std::printf("landmark vertices learned on the learning draw's images: RMS distance to dlib's points %.2f mm -> %.2f mm (mean of 68)\n",
                before / 68, after / 68);
    std::printf("learned ibug68 vertices:");
    for (int v : out) std::printf(" %d", v);
    std::printf("\nlearned spreads (mm):");
    for (double d : spread) std::printf(" %.2f", d);
    std::printf("\n");
    const double normaliser = std::sqrt(inverse_sum / 68);
    for (double& d : spread) d *= normaliser;
    return {out, spread};
}

void print_correspondence(const Model& model, const PhotoSet& set) {
    // Where dlib's points lie against the model's landmark vertices on the true face, near front
    // views (|yaw| <= 20, pitch 0), in mm of the face (x right, y up): the conventions' offsets.
    const std::vector<int>& landmark_vertices = model.landmarks.at("ibug68");
    const std::vector<std::pair<const char*, std::pair<int, int>>> groups = {
        {"jaw 0-16", {0, 17}},    {"brows 17-26", {17, 27}},      {"nose 27-35", {27, 36}},
        {"eyes 36-47", {36, 48}}, {"outer lips 48-59", {48, 60}}, {"inner lips 60-67", {60, 68}}};
    std::printf("\n| landmarks | mean dx mm | mean dy mm | mean |d| mm |\n| --- | --- | --- | --- |\n");
    for (const auto& g : groups) {
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        double length = 0;
        int count = 0;
        for (const Sample& s : set.samples) {
            if (!s.found || std::abs(s.view.yaw) > 20 || std::abs(s.view.pitch) > 0) continue;
            const Eigen::VectorXd shape = set.cohort.data.shape(s.person, s.expression);
            for (int i = g.second.first; i < g.second.second; ++i) {
                const Eigen::Vector2d truth = s.camera.project(shape.segment<3>(3 * landmark_vertices[static_cast<size_t>(i)]));
                Eigen::Vector2d d = (s.points.col(i) - truth) / s.camera.scale;
                d.y() = -d.y();
                sum += d, length += d.norm(), ++count;
            }
        }
        if (count) std::printf("| %s | %.2f | %.2f | %.2f |\n", g.first, sum.x() / count, sum.y() / count, length / count);
    }
}

// The model's 68 landmark vertices of `shape` seen through `camera`, each moved by noise() (a
// 2-vector): the points a detector of the model's own convention would give.
template <class Noise>
Eigen::Matrix2Xd model_points(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, Noise&& noise) {
    const std::vector<int>& vertices = model.landmarks.at("ibug68");
    Eigen::Matrix2Xd points(2, 68);
    for (int i = 0; i < 68; ++i) points.col(i) = camera.project(shape.segment<3>(3 * vertices[static_cast<size_t>(i)])) + noise();
    return points;
}

void print_score_header() {
    std::printf(
        "\n| landmarks | prior weights: person / expression | neutral read neutral | neutral read neutral or at strength <= 1.5 | level 1 "
        "| level 2 | "
        "level 3 | level 4 | strength "
        "error, median (levels 3-4) | "
        "neutral 3D error mm, median | head distance, median | max | within the farthest training person | reprojection px, median |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
}

// `ideal_noise_px` >= 0: instead of dlib's points, the model's landmark vertices of the true face
// projected through the true camera, plus Gaussian noise of that size (what the fit could do with
// points of the model's own convention).
void print_score(const Model& model, const PhotoSet& set, const std::vector<int>& face_vertices, const LandmarkFitOptions& fit_options,
                 const char* landmarks, double ideal_noise_px = -1, const DetectorCorrection* correction = nullptr) {
    std::mt19937_64 random(99);
    std::normal_distribution<double> noise(0, std::max(ideal_noise_px, 0.0));
    const PersonSpread spread = person_spread(model);
    const FactoredDataset& data = set.cohort.data;
    std::map<int, std::pair<int, int>> by_level;  // level -> (right, total)
    std::vector<double> strength_errors, neutral_errors, distances, reprojection;
    int within = 0, neutrals = 0, neutrals_weak = 0;
    std::map<std::string, int> misread;
    for (const Sample& s : set.samples) {
        if (!s.found) continue;
        const ExpressionLabel& label = data.labels.expressions[static_cast<size_t>(s.expression)];
        const Eigen::Matrix2Xd points = ideal_noise_px < 0 ? (correction ? correction->apply(s.points) : s.points)
                                                           : model_points(model, data.shape(s.person, s.expression), s.camera,
                                                                          [&] { return Eigen::Vector2d(noise(random), noise(random)); });
        LandmarkFitOptions with_size = fit_options;
        with_size.least_focal_px = kLeastFocalPx;
        const LandmarkFit fit = fit_landmarks(model, points, with_size);
        const StarReading& r = fit.shape.reading;
        const bool read_neutral = r.clarity == Clarity::neutral;
        const bool right = label.is_neutral() ? read_neutral : (!read_neutral && r.emotion == label.emotion);
        if (!right && label.level >= 3) ++misread[label.emotion + "->" + (read_neutral ? std::string("neutral") : r.emotion)];
        auto& tally = by_level[label.level];
        tally.first += right, ++tally.second;
        if (right && label.level >= 3) strength_errors.push_back(std::abs(r.strength - label.level));
        if (label.is_neutral()) neutrals_weak += read_neutral || std::abs(r.strength) <= 1.5, ++neutrals;
        if (label.is_neutral())
            neutral_errors.push_back(
                aligned_error_mm(model.synthesize(fit.shape.u2, fit.shape.u3), data.shape(s.person, s.expression), face_vertices));
        const double d = person_distance(spread, fit.shape.u2);
        distances.push_back(d);
        within += d <= spread.farthest;
        reprojection.push_back(fit.reprojection_error_px);
    }
    std::string confusion = std::string(landmarks) + ", " + std::to_string(static_cast<int>(fit_options.person_prior_weight)) + "/" +
                            std::to_string(static_cast<int>(fit_options.expression_prior_weight)) + ":";
    for (const auto& [pair, count] : misread) confusion += " " + pair + " " + std::to_string(count);
    g_confusions.push_back(confusion);
    auto share = [&](int level) {
        const auto& t = by_level[level];
        return t.second ? 100.0 * t.first / t.second : std::nan("");
    };
    std::printf("| %s | %g / %g | %.0f%% | %.0f%% | %.0f%% | %.0f%% | %.0f%% | %.0f%% | %.2f | %.2f | %.2f | %.2f | %.0f%% | %.2f |\n",
                landmarks, fit_options.person_prior_weight, fit_options.expression_prior_weight, share(0),
                100.0 * neutrals_weak / std::max(1, neutrals), share(1), share(2), share(3), share(4), median(strength_errors),
                median(neutral_errors), median(distances),
                distances.empty() ? std::nan("") : *std::max_element(distances.begin(), distances.end()),
                100.0 * within / std::max<size_t>(1, distances.size()), median(reprojection));
}

// The labelled real photos (tests/photos/expressions.csv): each labelled face's dlib points.
struct LabelledPoints {
    std::string label;
    Eigen::Matrix2Xd points;
    int width, height;  // the photo's
};
std::vector<LabelledPoints> labelled_photo_points() {
    std::ifstream in(std::string(APATHY_SOURCE_DIR) + "/tests/photos/expressions.csv");
    std::map<std::string, std::pair<Image, std::vector<FaceBox>>> photos;
    std::vector<LabelledPoints> out;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#' || line.rfind("photo,", 0) == 0) continue;
        std::istringstream fields(line);
        std::vector<std::string> f;
        for (std::string field; std::getline(fields, field, ',');) f.push_back(field);
        auto& [photo, boxes] = photos[f[0]];
        if (photo.width == 0) photo = read_image(kPhotoFolder + f[0]), boxes = detect_faces(photo, f[0]);
        out.push_back({f[6], face_landmarks(photo, boxes, std::stoi(f[1]), f[0]).landmarks, photo.width, photo.height});
    }
    return out;
}

void print_real_photos(const Model& model, const std::vector<LabelledPoints>& faces, const LandmarkFitOptions& options, const char* name,
                       const DetectorCorrection* correction = nullptr) {
    int smiles = 0, smiles_read = 0, neutrals = 0, neutrals_weak = 0, pinholes = 0;
    double smile_strength = 0;
    for (const LabelledPoints& face : faces) {
        LandmarkFitOptions with_size = options;
        with_size.least_focal_px = least_focal_px(face.width, face.height);
        const LandmarkFit fit = fit_landmarks(model, correction ? correction->apply(face.points) : face.points, with_size);
        const StarReading& r = fit.shape.reading;
        pinholes += fit.camera.perspective();
        // As the user reads it: a face read as neutral is no smile, and is weak whatever its line's strength.
        const bool read_neutral = r.clarity == Clarity::neutral, read_happy = !read_neutral && r.emotion == "happiness";
        if (face.label == "smile") ++smiles, smiles_read += read_happy, smile_strength += read_happy ? r.strength : 0;
        if (face.label == "neutral") ++neutrals, neutrals_weak += read_neutral || std::abs(r.strength) <= 1.5;
    }
    std::printf("| %s | %s | %g / %g | %d of %d | %.2f | %d of %d | %d of %zu |\n", name, fit_method_name(options.method),
                options.person_prior_weight, options.expression_prior_weight, smiles_read, smiles,
                smiles_read ? smile_strength / smiles_read : 0.0, neutrals_weak, neutrals, pinholes, faces.size());
}

// Skin from real photos: each photo's face fitted, its seen colours kept. The fit's options are
// spelled out, so that the images stay the same when the defaults under test change.
std::vector<Eigen::Matrix3Xf> photo_skins(const Model& model) {
    std::vector<Eigen::Matrix3Xf> skins;
    LandmarkFitOptions skin_fit;
    skin_fit.method = FitMethod::prop1;
    skin_fit.slide_contour = false;
    skin_fit.person_prior_weight = 3000;
    skin_fit.expression_prior_weight = 300;
    skin_fit.camera = CameraModel::orthographic;
    skin_fit.detector_offsets = false;
    for (const auto& [count, spread] : std::vector<std::pair<int, double>>{{17, 9}, {10, 5}, {9, 3}, {12, 3.5}, {20, 3}})
        skin_fit.point_spread.insert(skin_fit.point_spread.end(), static_cast<size_t>(count), spread);
    for (const std::string& name : kSkinPhotos) {
        const Image photo = read_image(kPhotoFolder + name);
        const DetectedFace face = detect_face_landmarks(photo, name);
        const LandmarkFit fit = fit_landmarks(model, face.landmarks, skin_fit);
        skins.push_back(extract_texture(model, model.synthesize(fit.shape.u2, fit.shape.u3), fit.camera, photo, 0).vertex_colours);
    }
    return skins;
}

const char* corrected_name(LandmarkReading reading) {
    switch (reading) {
        case LandmarkReading::coordinates:
            return "corrected points, coordinates";
        case LandmarkReading::points:
            return "corrected points, star";
        case LandmarkReading::face:
            return "corrected points, the fitted face's star";
        case LandmarkReading::line_from_coordinates:
            return "corrected points, the coordinates' line read on the star";
    }
    return "";
}

// The rows scored with the learned point offsets: each reading.
std::vector<std::pair<LandmarkReading, const char*>> offset_rows() {
    return {{LandmarkReading::coordinates, "offsets learned now, coordinates"},
            {LandmarkReading::points, "offsets learned now, star"},
            {LandmarkReading::face, "offsets learned now, the fitted face's star"},
            {LandmarkReading::line_from_coordinates, "offsets learned now, the coordinates' line read on the star"}};
}

// The labelled real photos (tests/photos/expressions.csv): the defaults, then the methods and weights asked for.
int real_photo_table(const Model& model, const Options& options, const DetectorCorrection& correction,
                     const std::vector<Eigen::Vector3d>& offsets) {
    const std::vector<LabelledPoints> faces = labelled_photo_points();
    std::printf(
        "\nlabelled real photos (tests/photos/expressions.csv), %zu faces:\n\n| fit | method | prior weights: person / "
        "expression | smiles read as happiness | their mean strength | neutral faces read neutral or at strength <= 1.5 | pinhole kept "
        "|\n| --- | --- "
        "| --- | --- | --- | --- | --- |\n",
        faces.size());
    print_real_photos(model, faces, LandmarkFitOptions{}, "the defaults");
    if (!correction.empty())
        for (const LandmarkReading reading : {LandmarkReading::coordinates, LandmarkReading::points, LandmarkReading::face}) {
            LandmarkFitOptions o;
            o.reading = reading;
            o.detector_offsets = false;  // the correction maps dlib's points onto the vertices
            print_real_photos(model, faces, o, corrected_name(reading), &correction);
        }
    LandmarkFitOptions on_vertices;
    on_vertices.detector_offsets = false;
    print_real_photos(model, faces, on_vertices, "the defaults on the vertices (no offsets)");
    for (const auto& [reading, name] : std::vector<std::pair<LandmarkReading, const char*>>{
             {LandmarkReading::points, "the defaults, star"},
             {LandmarkReading::face, "the defaults, the fitted face's star"},
             {LandmarkReading::line_from_coordinates, "the defaults, the coordinates' line read on the star"}}) {
        LandmarkFitOptions o;
        o.reading = reading;
        print_real_photos(model, faces, o, name);
    }
    if (!offsets.empty())
        for (const auto& [reading, name] : offset_rows()) {
            LandmarkFitOptions o;
            o.reading = reading;
            o.point_offsets = offsets;
            print_real_photos(model, faces, o, name);
        }
    for (double gain : options.pinhole_gains) {
        LandmarkFitOptions o;
        o.pinhole_gain = gain;
        const std::string name = "the defaults, pinhole kept at a " + std::to_string(static_cast<int>(std::lround(100 * gain))) + "% gain";
        print_real_photos(model, faces, o, name.c_str());
    }
    for (const char* method : {"prop1", "prop2"})
        for (double person_weight : or_default(options.person_weights, LandmarkFitOptions{}.person_prior_weight))
            for (double expression_weight : or_default(options.expression_weights, LandmarkFitOptions{}.expression_prior_weight)) {
                LandmarkFitOptions o;
                o.method = parse_fit_method(method);
                o.person_prior_weight = person_weight, o.expression_prior_weight = expression_weight;
                print_real_photos(model, faces, o, "group spreads, fixed jaw, coordinates");
            }
    return 0;
}

// Both landmark sets on the mean face, front view: the model's green, the learned red.
void save_landmark_sets(const Model& model, const LearnedLandmarks& learned, const std::vector<Eigen::Matrix3Xf>& skins,
                        const std::string& save) {
    const Eigen::VectorXd face = model.synthesize(person_spread(model).mean, model.expression_coefficients(model.neutral_index()));
    PhotoCamera front = PhotoCamera::from_angles(0, 0, 0, 2.6, Eigen::Vector2d::Zero());
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int v : learned.vertices) centre += face.segment<3>(3 * v) / 68.0;
    front.translation = Eigen::Vector2d(300, 300) - front.project(centre);
    Image image = render_photo_like(model, face, skins[0], front, kLights[0], 600, 1);
    auto mark = [&](int vertex, uint8_t r, uint8_t g) {
        const Eigen::Vector2d q = front.project(face.segment<3>(3 * vertex));
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) {
                const long x = std::lround(q.x()) + dx, y = std::lround(q.y()) + dy;
                if (x < 0 || y < 0 || x >= 600 || y >= 600) continue;
                uint8_t* c = &image.rgba[(static_cast<size_t>(y) * 600 + static_cast<size_t>(x)) * 4];
                c[0] = r, c[1] = g, c[2] = 0;
            }
    };
    for (int l = 0; l < 68; ++l)
        mark(model.landmarks.at("ibug68")[static_cast<size_t>(l)], 0, 255), mark(learned.vertices[static_cast<size_t>(l)], 255, 0);
    write_png(image, save + "/landmark_sets.png", Existing::replace);
}

// What knowing nothing gives: the mean training person's neutral face against each true neutral.
void print_mean_neutral_error(const Model& model, const PhotoSet& test, const std::vector<int>& face_vertices) {
    const Eigen::VectorXd mean_neutral = model.synthesize(person_spread(model).mean, model.expression_coefficients(model.neutral_index()));
    std::vector<double> errors;
    for (const Sample& s : test.samples)
        if (s.found && test.cohort.data.labels.expressions[static_cast<size_t>(s.expression)].is_neutral())
            errors.push_back(aligned_error_mm(mean_neutral, test.cohort.data.shape(s.person, s.expression), face_vertices));
    std::printf("the mean training person's neutral face: %.2f mm median neutral 3D error over the %zu neutral images found\n",
                median(errors), errors.size());
}

// The close-up set through each camera: dlib's points, and the model's landmark vertices projected
// through the true pinhole, exact and with 1 px noise (what the camera alone changes, without the
// detector's conventions).
void print_camera_table(const Model& model, const PhotoSet& set, const std::vector<int>& face_vertices, const Options& options) {
    struct Camera {
        std::string name;
        CameraModel model;
        bool true_focal;
        double gain;
    };
    const double default_gain = LandmarkFitOptions{}.pinhole_gain;
    std::vector<Camera> cameras = {{"orthographic", CameraModel::orthographic, false, 0},
                                   {"pinhole, focal length estimated", CameraModel::pinhole, false, 0},
                                   {"pinhole, the true focal length (--focal-px)", CameraModel::pinhole, true, 0}};
    for (double gain : options.pinhole_gains.empty() ? std::vector<double>{default_gain} : options.pinhole_gains) {
        char name[64];
        std::snprintf(name, sizeof name, "auto, pinhole kept at a %.0f%% gain%s", 100 * gain, gain == default_gain ? " (the default)" : "");
        cameras.push_back({name, CameraModel::automatic, false, gain});
    }
    const double close_up_mm = options.close_up_mm;
    std::printf("\nclose-up renders, the camera %.0f mm from the face: %d of %zu faces found\n\n", close_up_mm, set.found,
                set.samples.size());
    std::printf("| points | camera | reprojection px, median | pinhole kept | levels 3-4 read right | neutral 3D error mm, median |\n");
    std::printf("| --- | --- | --- | --- | --- | --- |\n");
    std::mt19937_64 random(7);
    std::normal_distribution<double> noise(0, 1);
    const FactoredDataset& data = set.cohort.data;
    // Noise < 0: dlib's points; else the model's vertices with that much noise.
    for (double ideal_noise_px : {-1.0, 0.0, 1.0})
        for (const Camera& camera : cameras) {
            const bool ideal = ideal_noise_px >= 0;
            std::vector<double> reprojection, neutral_errors;
            int kept = 0, right = 0, strong = 0;
            for (const Sample& s : set.samples) {
                if (!s.found) continue;
                const Eigen::Matrix2Xd points = !ideal ? s.points : model_points(model, data.shape(s.person, s.expression), s.camera, [&] {
                    return Eigen::Vector2d(ideal_noise_px * Eigen::Vector2d(noise(random), noise(random)));
                });
                LandmarkFitOptions o = ideal ? exact_point_options() : LandmarkFitOptions{};
                o.camera = camera.model;
                o.pinhole_gain = camera.gain;
                o.least_focal_px = kLeastFocalPx;
                if (camera.true_focal) o.focal_px = s.camera.focal_px();
                const LandmarkFit fit = fit_landmarks(model, points, o);
                reprojection.push_back(fit.reprojection_error_px);
                kept += fit.camera.perspective();
                const ExpressionLabel& label = data.labels.expressions[static_cast<size_t>(s.expression)];
                const StarReading& r = fit.shape.reading;
                if (label.level >= 3) ++strong, right += r.clarity != Clarity::neutral && r.emotion == label.emotion;
                if (label.is_neutral())
                    neutral_errors.push_back(
                        aligned_error_mm(model.synthesize(fit.shape.u2, fit.shape.u3), data.shape(s.person, s.expression), face_vertices));
            }
            const std::string points_name = !ideal ? std::string("dlib's")
                                            : ideal_noise_px == 0
                                                ? std::string("model's vertices, exact")
                                                : "model's vertices + " + std::to_string(static_cast<int>(ideal_noise_px)) + " px noise";
            std::printf("| %s | %s | %.2f | %d of %zu | %.0f%% | %.2f |\n", points_name.c_str(), camera.name.c_str(), median(reprojection),
                        kept, reprojection.size(), 100.0 * right / std::max(1, strong), median(neutral_errors));
        }
}

// The scores of the defaults and of every variant of points, spreads, jaw and reading, at the
// weights asked for.
void print_variants(Model& model, const PhotoSet& test, const std::vector<int>& face_vertices, const LearnedLandmarks& learned,
                    const Options& options) {
    print_score_header();
    enum class Spread { alike, groups, learned };
    struct Variant {
        const char* name;
        bool learned;
        Spread spread;
        bool slide;
        LandmarkReading reading;
        double ideal_noise_px = -1;
        bool offsets = false;  // dlib's offsets from the vertices (ibug68_detector_offsets)
    };
    using R = LandmarkReading;
    const std::vector<Variant> variants = {
        {"ideal points, 2 px noise, coordinates", false, Spread::alike, false, R::coordinates, 2},
        {"ideal points, 2 px noise, star", false, Spread::alike, false, R::points, 2},
        {"ideal points, 2 px noise, the fitted face's star", false, Spread::alike, false, R::face, 2},
        {"model's points, sliding jaw, coordinates", false, Spread::alike, true, R::coordinates},
        {"model's points, coordinates", false, Spread::alike, false, R::coordinates},
        {"model's points, group spreads, coordinates", false, Spread::groups, false, R::coordinates},
        {"model's points, group spreads, star", false, Spread::groups, false, R::points},
        {"model's points, group spreads, the fitted face's star", false, Spread::groups, false, R::face},
        {"model's points, group spreads, the coordinates' line read on the star", false, Spread::groups, false, R::line_from_coordinates},
        {"ideal points, 2 px noise, the coordinates' line read on the star", false, Spread::alike, false, R::line_from_coordinates, 2},
        {"learned points, group spreads, coordinates", true, Spread::groups, false, R::coordinates},
        {"learned points, group spreads, star", true, Spread::groups, false, R::points},
        {"learned points and spreads, coordinates", true, Spread::learned, false, R::coordinates},
        {"learned points and spreads, star", true, Spread::learned, false, R::points},
        {"dlib's offsets, group spreads, coordinates", false, Spread::groups, false, R::coordinates, -1, true},
        {"dlib's offsets, group spreads, star", false, Spread::groups, false, R::points, -1, true},
        {"dlib's offsets, group spreads, the fitted face's star", false, Spread::groups, false, R::face, -1, true},
        {"dlib's offsets, group spreads, the coordinates' line read on the star", false, Spread::groups, false, R::line_from_coordinates,
         -1, true}};
    const std::vector<int> original = model.landmarks.at("ibug68");
    const LandmarkFitOptions defaults;
    const std::vector<double> person_weights = or_default(options.person_weights, defaults.person_prior_weight);
    const std::vector<double> expression_weights = or_default(options.expression_weights, defaults.expression_prior_weight);
    print_score(model, test, face_vertices, defaults, kDefaultsRow);
    for (const Variant& v : variants) {
        if (v.learned && learned.vertices.empty()) continue;
        model.landmarks["ibug68"] = v.learned ? learned.vertices : original;
        for (double person_weight : person_weights)
            for (double expression_weight : expression_weights) {
                LandmarkFitOptions fit_options;
                if (!options.method.empty()) fit_options.method = parse_fit_method(options.method);
                fit_options.person_prior_weight = person_weight;
                fit_options.expression_prior_weight = expression_weight;
                fit_options.slide_contour = v.slide;
                fit_options.reading = v.reading;
                if (v.spread == Spread::alike) fit_options.point_spread.assign(68, 1.0);
                fit_options.detector_offsets = v.offsets;
                if (v.spread == Spread::learned) fit_options.point_spread = learned.spread;
                print_score(model, test, face_vertices, fit_options, v.name, v.ideal_noise_px);
            }
    }
}

// dlib's points fitted with the learned offsets, each reading, at the defaults' weights (a table of its own).
void print_offset_scores(const Model& model, const PhotoSet& test, const std::vector<int>& face_vertices,
                         const std::vector<Eigen::Vector3d>& offsets) {
    print_score_header();
    print_score(model, test, face_vertices, LandmarkFitOptions{}, kDefaultsRow);
    for (const auto& [reading, name] : offset_rows()) {
        LandmarkFitOptions o;
        o.reading = reading;
        o.point_offsets = offsets;
        print_score(model, test, face_vertices, o, name);
    }
}

// dlib's points through the learned correction, each reading, at the weights asked for.
void print_corrected(const Model& model, const PhotoSet& test, const std::vector<int>& face_vertices, const DetectorCorrection& correction,
                     const Options& options) {
    print_score_header();
    const LandmarkFitOptions defaults;
    if (options.skip_variants) print_score(model, test, face_vertices, defaults, kDefaultsRow);  // else print_variants' first row
    const std::vector<double> person_weights = or_default(options.person_weights, defaults.person_prior_weight);
    const std::vector<double> expression_weights = or_default(options.expression_weights, defaults.expression_prior_weight);
    for (double person_weight : person_weights)
        for (double expression_weight : expression_weights)
            for (const LandmarkReading reading : {LandmarkReading::coordinates, LandmarkReading::points, LandmarkReading::face}) {
                LandmarkFitOptions o;
                o.reading = reading;
                o.detector_offsets = false;  // the correction maps dlib's points onto the vertices
                o.person_prior_weight = person_weight, o.expression_prior_weight = expression_weight;
                if (!options.method.empty()) o.method = parse_fit_method(options.method);
                print_score(model, test, face_vertices, o, corrected_name(reading), -1, &correction);
            }
}

// A detector's convention has no side: each point's offset is averaged with its mirror point's
// (x negated), after the mean sideways shift of the face's points, which the camera's translation
// takes up in any fit, is removed.
void symmetrise_offsets(std::vector<Eigen::Vector3d>& offsets) {
    static const std::array<int, 68> mirror = {16, 15, 14, 13, 12, 11, 10, 9,  8,  7,  6,  5,  4,  3,  2,  1,  0,  26, 25, 24, 23, 22, 21,
                                               20, 19, 18, 17, 27, 28, 29, 30, 35, 34, 33, 32, 31, 45, 44, 43, 42, 47, 46, 39, 38, 37, 36,
                                               41, 40, 54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55, 64, 63, 62, 61, 60, 67, 66, 65};
    double shift = 0;
    for (size_t l = 17; l < 68; ++l) shift += offsets[l].x() / 51;
    for (Eigen::Vector3d& o : offsets) o.x() -= shift;
    const std::vector<Eigen::Vector3d> sided = offsets;
    for (size_t l = 0; l < 68; ++l) {
        const Eigen::Vector3d& other = sided[static_cast<size_t>(mirror[l])];
        offsets[l] = 0.5 * (sided[l] + Eigen::Vector3d(-other.x(), other.y(), other.z()));
    }
}

// Where dlib puts each point against its landmark vertex on the true faces of a draw of
// `offset_persons` other persons (seed 4049), in the model's coordinates: for each point the 3D
// offset whose projections through the true cameras lie nearest dlib's points, by least squares
// over the views (their yaw and pitch make the depth seen; the jaw's only within 20 degrees of
// frontal, where the contour does not slide far).
std::vector<Eigen::Vector3d> learned_offsets(const Model& model, const std::vector<Eigen::Matrix3Xf>& skins, const Options& options) {
    Options learning_options = options;
    learning_options.persons = options.offset_persons;
    const PhotoSet set = make_photo_set(model, skins, learning_options, 4049, "");
    std::printf("offset draw: %zu images of %d persons (seed 4049), dlib found %d faces\n", set.samples.size(), options.offset_persons,
                set.found);
    const std::vector<int>& landmarks = model.landmarks.at("ibug68");
    std::vector<Eigen::Matrix3d> normal(68, Eigen::Matrix3d::Zero());
    std::vector<Eigen::Vector3d> rhs(68, Eigen::Vector3d::Zero());
    double before = 0, after = 0;
    int terms = 0;
    for (const Sample& s : set.samples) {
        if (!s.found) continue;
        const Eigen::VectorXd shape = set.cohort.data.shape(s.person, s.expression);
        for (size_t l = 0; l < 68; ++l) {
            if (l < 17 && std::abs(s.view.yaw) > 20) continue;
            const Eigen::Vector3d X = shape.segment<3>(3 * static_cast<Eigen::Index>(landmarks[l]));
            const Eigen::Matrix<double, 2, 3> A = s.camera.jacobian(X) / s.camera.scale;  // mm on the face
            const Eigen::Vector2d d = (s.points.col(static_cast<Eigen::Index>(l)) - s.camera.project(X)) / s.camera.scale;
            normal[l] += A.transpose() * A;
            rhs[l] += A.transpose() * d;
        }
    }
    std::vector<Eigen::Vector3d> offsets(68);
    for (size_t l = 0; l < 68; ++l)  // a light ridge keeps the depth of points seen from near the front
        offsets[l] = (normal[l] + 1e-2 * normal[l].trace() / 3 * Eigen::Matrix3d::Identity()).ldlt().solve(rhs[l]);
    symmetrise_offsets(offsets);
    for (const Sample& s : set.samples) {
        if (!s.found) continue;
        const Eigen::VectorXd shape = set.cohort.data.shape(s.person, s.expression);
        for (size_t l = 17; l < 68; ++l, ++terms) {
            const Eigen::Vector3d X = shape.segment<3>(3 * static_cast<Eigen::Index>(landmarks[l]));
            const Eigen::Vector2d p = s.points.col(static_cast<Eigen::Index>(l));
            before += (p - s.camera.project(X)).squaredNorm() / (s.camera.scale * s.camera.scale);
            after += (p - s.camera.project(X + offsets[l])).squaredNorm() / (s.camera.scale * s.camera.scale);
        }
    }
    std::printf("offsets learned: dlib's points 17-67 from the true faces' landmarks, RMS %.2f mm -> %.2f mm with the offsets\n",
                std::sqrt(before / std::max(1, terms)), std::sqrt(after / std::max(1, terms)));
    // The jaw's offsets are printed but left at zero, as ibug68_detector_offsets() leaves them.
    std::printf("offsets (mm, x right, y up, z out of the face; vertex: x y z):\n");
    for (size_t l = 0; l < 68; ++l)
        std::printf("    {%d, %.2f, %.2f, %.2f},%s", landmarks[l], offsets[l].x(), offsets[l].y(), offsets[l].z(), l % 3 == 2 ? "\n" : "");
    std::printf("\n");
    for (size_t l = 0; l < 17; ++l) offsets[l].setZero();
    return offsets;
}

// dlib's points on a draw of `correction_persons` other persons (seed 4049) against the model's
// landmark vertices of the true faces: the correction learned at the ridge that predicts the last
// third of those persons best, then on all of them.
DetectorCorrection learned_correction(const Model& model, const std::vector<Eigen::Matrix3Xf>& skins, const Options& options) {
    Options learning_options = options;
    learning_options.persons = options.correction_persons;
    const PhotoSet learning = make_photo_set(model, skins, learning_options, 4049, "");
    std::printf("correction draw: %zu images of %d persons (seed 4049), dlib found %d faces\n", learning.samples.size(),
                options.correction_persons, learning.found);
    std::vector<benchmark::CorrectionSample> samples;
    for (const Sample& s : learning.samples)
        if (s.found) {
            const Eigen::VectorXd shape = learning.cohort.data.shape(s.person, s.expression);
            samples.push_back({s.points, model_points(model, shape, s.camera, [] { return Eigen::Vector2d::Zero(); }), s.person});
        }
    std::vector<int> held;
    for (int p = 2 * options.correction_persons / 3; p < options.correction_persons; ++p) held.push_back(p);
    double best = std::numeric_limits<double>::infinity(), best_ridge = 0;
    for (double ridge : {1e-4, 1e-3, 1e-2, 3e-2, 1e-1, 3e-1, 1.0}) {
        double before = 0, after = 0;
        benchmark::learn_correction(samples, ridge, held, &before, &after);
        std::printf("ridge %g: the held-out persons' RMS offset from the model's points %.4f -> %.4f (template units)\n", ridge, before,
                    after);
        if (after < best) best = after, best_ridge = ridge;
    }
    std::printf("correction learned at ridge %g on every person of the draw\n", best_ridge);
    return benchmark::learn_correction(samples, best_ridge, {});
}

}  // namespace

int main(int argc, char** argv) {
    const Options options = parse(argc, argv);
    if (!face_detection_available()) {
        std::fprintf(stderr, "apathy_photo_truth: this build has no dlib\n");
        return 2;
    }
    Model model = load_source("builtin");
    std::vector<int> face_vertices = model.parts.vertices_of("skin");
    const std::vector<int> lips = model.parts.vertices_of("lips");
    face_vertices.insert(face_vertices.end(), lips.begin(), lips.end());

    const std::vector<Eigen::Matrix3Xf> skins = photo_skins(model);
    const PersonSpread spread = person_spread(model);
    std::printf("training persons: farthest at %.2f x their RMS distance from the mean person (%.2f mm per vertex)\n", spread.farthest,
                spread.rms_mm / std::sqrt(static_cast<double>(model.vertex_count())));

    const DetectorCorrection correction = options.correction_persons > 0 ? learned_correction(model, skins, options) : DetectorCorrection{};
    const std::vector<Eigen::Vector3d> offsets =
        options.offset_persons > 0 ? learned_offsets(model, skins, options) : std::vector<Eigen::Vector3d>{};
    if (options.real_photos) return real_photo_table(model, options, correction, offsets);
    if (options.close_up_mm > 0) {
        const PhotoSet close = make_photo_set(model, skins, options, 2027, options.save);
        print_camera_table(model, close, face_vertices, options);
        return 0;
    }
    const PhotoSet test = make_photo_set(model, skins, options, 2027, options.save);
    std::printf("test: %zu images of %d unseen persons (seed 2027), dlib found %d faces\n", test.samples.size(),
                test.cohort.data.person_count(), test.found);
    print_correspondence(model, test);
    LearnedLandmarks learned;
    if (options.learn_landmarks) {
        // Learned on another draw than the one scored.
        const PhotoSet learning = make_photo_set(model, skins, options, 4049, "");
        learned = learn_landmarks(model, learning, face_vertices);
        if (!options.save.empty()) save_landmark_sets(model, learned, skins, options.save);
    }
    print_mean_neutral_error(model, test, face_vertices);
    if (!correction.empty()) print_corrected(model, test, face_vertices, correction, options);
    if (!offsets.empty()) print_offset_scores(model, test, face_vertices, offsets);
    if (!options.skip_variants) print_variants(model, test, face_vertices, learned, options);
    std::printf("\nmisread at levels 3-4 (truth -> read: count), per variant and weight:\n");
    for (const std::string& line : g_confusions) std::printf("%s\n", line.c_str());
    return 0;
}
