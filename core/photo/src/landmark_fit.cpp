#include "apathy/landmark_fit.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/person_typicality.hpp"
#include "apathy/reading.hpp"
#include "apathy/reading_json.hpp"
#include "apathy/values.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>

namespace apathy {
namespace {

constexpr int kContourPoints = 17;  // iBUG 0-16

// W0 and M restricted to a list of vertices: 3 rows each, so any vertex's position for
// coefficients k = u3 (x) u2 costs 3 x L2*L3.
struct VertexRows {
    std::vector<int> vertices;
    std::vector<int> slot_of;  // vertex -> row block, -1 when absent
    Eigen::MatrixXd basis;     // 3n x r
    Eigen::VectorXd mean;      // 3n

    VertexRows(const Model& m, std::vector<int> list) : vertices(std::move(list)), slot_of(static_cast<size_t>(m.vertex_count()), -1) {
        const Eigen::Index n = static_cast<Eigen::Index>(vertices.size());
        basis.resize(3 * n, m.hosvd().projected.cols());
        mean.resize(3 * n);
        for (Eigen::Index i = 0; i < n; ++i) {
            const int v = vertices[static_cast<size_t>(i)];
            slot_of[static_cast<size_t>(v)] = static_cast<int>(i);
            basis.middleRows(3 * i, 3) = m.hosvd().projected.middleRows(3 * static_cast<Eigen::Index>(v), 3);
            mean.segment(3 * i, 3) = m.hosvd().mean_shape.segment(3 * static_cast<Eigen::Index>(v), 3);
        }
    }
    /// Every listed vertex's position for coefficients k (3n), in one product.
    Eigen::VectorXd positions(const Eigen::VectorXd& k) const { return mean + basis * k; }
    Eigen::Vector3d position(int vertex, const Eigen::VectorXd& all) const {
        return all.segment<3>(3 * slot_of[static_cast<size_t>(vertex)]);
    }
};

template <class Position>
std::vector<int> choose_visible(Position&& position, const std::vector<int>& landmarks, const std::vector<std::vector<int>>& candidates,
                                const PhotoCamera& camera) {
    std::vector<int> chosen = landmarks;
    if (candidates.empty()) return chosen;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (size_t i = kContourPoints; i < landmarks.size(); ++i) centre += camera.project(position(landmarks[i]));
    centre /= static_cast<double>(landmarks.size() - kContourPoints);
    for (size_t i = 0; i < candidates.size(); ++i) {
        const Eigen::Vector2d outward = (camera.project(position(landmarks[i])) - centre).normalized();
        double best = -std::numeric_limits<double>::infinity();
        for (int v : candidates[i]) {
            const double reach = (camera.project(position(v)) - centre).dot(outward);
            if (reach > best) best = reach, chosen[i] = v;
        }
    }
    return chosen;
}

}  // namespace

std::vector<std::vector<int>> contour_candidates(const Model& m, const std::vector<int>& landmarks) {
    if (landmarks.size() != 68) return {};
    const auto position = [&](int v) { return Eigen::Vector3d(m.hosvd().mean_shape.segment<3>(3 * static_cast<Eigen::Index>(v))); };
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (int v : landmarks) {
        centre += position(v).head<2>();
        low = std::min(low, position(v).y()), high = std::max(high, position(v).y());
    }
    centre /= static_cast<double>(landmarks.size());
    const double height = std::max(high - low, 1e-12);
    const double wedge = 3.0 * 3.141592653589793 / 180;  // a quarter of the spacing of the 17 contour points
    // Every vertex's angle and distance about the centre in front view, once for all 17 wedges.
    const Eigen::Index N = m.vertex_count();
    Eigen::ArrayXd angle(N), radius(N), depth(N);
    for (Eigen::Index v = 0; v < N; ++v) {
        const Eigen::Vector3d p = position(static_cast<int>(v));
        angle[v] = std::atan2(p.y() - centre.y(), p.x() - centre.x());
        radius[v] = (p.head<2>() - centre).norm();
        depth[v] = p.z();
    }
    // On a whole head the wedges would reach the neck below the chin and the ears beside the
    // jaw, which project further out than any jaw point: where the model names its parts, the
    // contour slides over the face's own skin only.
    std::vector<char> on_face(static_cast<size_t>(N), 1);
    if (!m.parts.empty())
        for (Eigen::Index v = 0; v < N; ++v) {
            const std::string& part = m.parts.names[static_cast<size_t>(m.parts.of_vertex[static_cast<size_t>(v)])];
            on_face[static_cast<size_t>(v)] = part == "skin" || part == "lips";
        }
    std::vector<std::vector<int>> out(kContourPoints);
    for (int i = 0; i < kContourPoints; ++i) {
        const int l = landmarks[static_cast<size_t>(i)];
        out[static_cast<size_t>(i)].push_back(l);
        for (Eigen::Index v = 0; v < N; ++v) {
            if (!on_face[static_cast<size_t>(v)]) continue;
            double difference = std::abs(angle[v] - angle[l]);
            difference = std::min(difference, 2 * 3.141592653589793 - difference);
            if (difference < wedge && radius[v] >= radius[l] - 0.01 * height && depth[v] >= depth[l] - 0.5 * height && v != l)
                out[static_cast<size_t>(i)].push_back(static_cast<int>(v));
        }
    }
    return out;
}

std::vector<int> visible_landmark_vertices(const Eigen::VectorXd& shape, const std::vector<int>& landmarks,
                                           const std::vector<std::vector<int>>& candidates, const PhotoCamera& camera) {
    return choose_visible([&](int v) { return Eigen::Vector3d(shape.segment<3>(3 * static_cast<Eigen::Index>(v))); }, landmarks, candidates,
                          camera);
}

LandmarkFitOptions exact_point_options() {
    LandmarkFitOptions options;
    options.method = FitMethod::prop1;
    options.person_prior_weight = 3;
    options.expression_prior_weight = 3;
    options.equal_spreads = true;
    options.detector_offsets = false;
    return options;
}

std::vector<double> ibug68_detector_spread() {
    // Rounded group means of the per-point RMS distances the benchmark's --learn-landmarks prints.
    std::vector<double> spread;
    spread.insert(spread.end(), 17, 9.0);  // 0-16 jaw
    spread.insert(spread.end(), 10, 5.0);  // 17-26 brows
    spread.insert(spread.end(), 9, 3.0);   // 27-35 nose
    spread.insert(spread.end(), 12, 3.5);  // 36-47 eyes
    spread.insert(spread.end(), 20, 3.0);  // 48-67 lips
    return spread;
}

namespace {

// Each point's expected error in pixels (the options', the detector's, or one each), checked.
std::vector<double> point_spreads(const LandmarkFitOptions& o, size_t landmark_count) {
    std::vector<double> spread = !o.point_spread.empty()                    ? o.point_spread
                                 : landmark_count == 68 && !o.equal_spreads ? ibug68_detector_spread()
                                                                            : std::vector<double>(landmark_count, 1.0);
    if (spread.size() != landmark_count)
        throw InputError(std::to_string(spread.size()) + " point spreads given for " + std::to_string(landmark_count) + " landmarks");
    if (std::any_of(spread.begin(), spread.end(), [](double d) { return !(d > 0) || !std::isfinite(d); }))
        throw InputError("a point spread is not a positive number");
    return spread;
}

// The options' point offsets, checked; the detector's for a model that has them; else zeros.
std::vector<Eigen::Vector3d> point_offsets(const Model& m, const LandmarkFitOptions& o, size_t landmark_count) {
    if (o.point_offsets.empty()) {
        std::vector<Eigen::Vector3d> detector =
            o.detector_offsets ? ibug68_detector_offsets(m, o.landmark_set) : std::vector<Eigen::Vector3d>{};
        return detector.size() == landmark_count ? detector : std::vector<Eigen::Vector3d>(landmark_count, Eigen::Vector3d::Zero());
    }
    if (o.point_offsets.size() != landmark_count)
        throw InputError(std::to_string(o.point_offsets.size()) + " point offsets given for " + std::to_string(landmark_count) +
                         " landmarks");
    if (std::any_of(o.point_offsets.begin(), o.point_offsets.end(), [](const Eigen::Vector3d& d) { return !d.allFinite(); }))
        throw InputError("a point offset is not a finite number");
    return o.point_offsets;
}

// The vertices a fit reads: the landmarks and every contour candidate, each once.
std::vector<int> active_vertices(const std::vector<int>& landmarks, const std::vector<std::vector<int>>& candidates) {
    std::vector<int> active = landmarks;
    for (const auto& list : candidates) active.insert(active.end(), list.begin(), list.end());
    std::sort(active.begin(), active.end());
    active.erase(std::unique(active.begin(), active.end()), active.end());
    return active;
}

// With the camera fixed the projected landmarks are linear in the core coefficients k for the
// orthographic camera, and for the pinhole nearly so about the current shape (its Jacobian J at
// each point): B k + offset, so the data term is |B k - y|^2 with H = B^T B (each point's rows
// over its spread). A point's offset from its vertex moves it by a constant. Alternation
// re-linearises at every round.
struct LinearisedPoints {
    Eigen::MatrixXd B, H;
    Eigen::VectorXd y;
    void at(const PhotoCamera& camera, const std::vector<int>& vertices, const VertexRows& rows, const Eigen::VectorXd& current,
            const Eigen::Matrix2Xd& points, const std::vector<double>& spread, const std::vector<Eigen::Vector3d>& point_offsets) {
        const Eigen::Index n = points.cols(), r = rows.basis.cols();
        B.resize(2 * n, r), H.resize(r, r), y.resize(2 * n);
        Eigen::MatrixXd J(2, 3);  // dynamic, element by element: GCC 12 misreads a fixed 2x3's AVX-512 copy
        for (Eigen::Index i = 0; i < n; ++i) {
            const int vertex = vertices[static_cast<size_t>(i)];
            const Eigen::Index s = 3 * rows.slot_of[static_cast<size_t>(vertex)];
            const Eigen::Vector3d& shift = point_offsets[static_cast<size_t>(i)];
            const Eigen::Vector3d x = rows.position(vertex, current) + shift;
            const Eigen::Matrix<double, 2, 3> jacobian = camera.jacobian(x);
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 3; ++b) J(a, b) = jacobian(a, b);
            const Eigen::Vector2d offset = camera.project(x) - J * x;
            B.middleRows(2 * i, 2).noalias() = J * rows.basis.middleRows(s, 3);
            y.segment<2>(2 * i) = points.col(i) - J * (rows.mean.segment<3>(s) + shift) - offset;
            B.middleRows(2 * i, 2) /= spread[static_cast<size_t>(i)];
            y.segment<2>(2 * i) /= spread[static_cast<size_t>(i)];
        }
        H.setZero();
        H.selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
        H = H.selfadjointView<Eigen::Lower>();
    }
};

// The model's vertices the points are of (the options' landmark set), checked against the points.
const std::vector<int>& landmarks_of_points(const Model& m, const Eigen::Matrix2Xd& points, const LandmarkFitOptions& o) {
    const auto set = m.landmarks.find(o.landmark_set);
    if (set == m.landmarks.end()) throw InputError("the model has no '" + o.landmark_set + "' landmarks to fit to");
    if (points.cols() != static_cast<Eigen::Index>(set->second.size()))
        throw InputError(std::to_string(points.cols()) + " points given, the model's " + o.landmark_set + " set has " +
                         std::to_string(set->second.size()));
    if (!points.allFinite()) throw InputError("a landmark has a non-finite coordinate");
    return set->second;
}

// One landmark fit's fixed parts: the points, their spreads and vertices, and the rows of the model
// they read; `alternate` fits camera and shape in turn with one kind of camera.
struct LandmarkProblem {
    const Model& m;
    const Eigen::Matrix2Xd& points;
    const LandmarkFitOptions& o;
    const std::vector<int>& landmarks;
    std::vector<double> spread;
    std::vector<Eigen::Vector3d> offsets;
    std::vector<std::vector<int>> candidates;
    VertexRows rows;
    double training_shapes;

    LandmarkProblem(const Model& model, const Eigen::Matrix2Xd& p, const LandmarkFitOptions& options)
        : m(model),
          points(p),
          o(options),
          landmarks(landmarks_of_points(model, p, options)),
          spread(point_spreads(options, landmarks.size())),
          offsets(point_offsets(model, options, landmarks.size())),
          candidates(options.slide_contour ? contour_candidates(model, landmarks) : std::vector<std::vector<int>>{}),
          rows(model, active_vertices(landmarks, candidates)),
          training_shapes(static_cast<double>(std::max(1, model.person_count() * model.expression_count()))) {}

    Eigen::Matrix3Xd positions(const std::vector<int>& vertices, const Eigen::VectorXd& current) const {
        Eigen::Matrix3Xd X(3, points.cols());
        for (Eigen::Index i = 0; i < points.cols(); ++i)
            X.col(i) = rows.position(vertices[static_cast<size_t>(i)], current) + offsets[static_cast<size_t>(i)];
        return X;
    }
    double rms_error(const LandmarkFit& fit, const Eigen::VectorXd& current) const {
        const Eigen::Matrix3Xd X = positions(fit.vertices, current);
        double sum = 0;
        for (Eigen::Index i = 0; i < points.cols(); ++i) sum += (fit.camera.project(X.col(i)) - points.col(i)).squaredNorm();
        return std::sqrt(sum / static_cast<double>(points.cols()));
    }
    PhotoCamera camera_for(const Eigen::Matrix3Xd& X, bool pinhole) const {
        return pinhole ? estimate_pinhole_camera(X, points, o.focal_px, o.least_focal_px) : estimate_camera(X, points);
    }
    // This shape's best camera (and contour): it can only lower the error.
    void update_camera(LandmarkFit& fit, const Eigen::VectorXd& current, bool pinhole) const {
        fit.camera = camera_for(positions(fit.vertices, current), pinhole);
        if (candidates.empty()) return;
        fit.vertices = choose_visible([&](int v) { return rows.position(v, current); }, landmarks, candidates, fit.camera);
        fit.camera = camera_for(positions(fit.vertices, current), pinhole);
    }
    // A typical training shape's data term: the mean of |B k|^2 over the training rows,
    // trace(H) / (P E) since those k are orthonormal; the priors scale with it as in a dense
    // fit, times the options' weights for the detector's few, biased points.
    double prior_scale(const LinearisedPoints& linear, double weight) const {
        return std::max(weight * linear.H.trace() / training_shapes, 1e-300);
    }
    LandmarkFit alternate(bool pinhole) const;
    void read(LandmarkFit& fit) const;
};

// The contour points' switching between vertices makes the error not quite monotone: keep the
// best iterate. Alternation gains most in its first steps and then crawls along the camera-shape
// valley (0.2% an iteration on the cohort), so it stops below a 1% gain.
LandmarkFit LandmarkProblem::alternate(bool pinhole) const {
    LandmarkFit fit, best;
    Eigen::VectorXd current = rows.positions(Eigen::VectorXd::Zero(m.hosvd().projected.cols()));  // the mean shape to begin with
    fit.vertices = landmarks;
    best.reprojection_error_px = std::numeric_limits<double>::infinity();
    update_camera(fit, current, pinhole);
    LinearisedPoints linear;
    for (fit.iterations = 1; fit.iterations <= o.max_iterations; ++fit.iterations) {
        linear.at(fit.camera, fit.vertices, rows, current, points, spread, offsets);
        const Eigen::VectorXd g = linear.B.transpose() * linear.y;
        FitOptions unread;  // read once, at the best iterate
        unread.reading = FitReading::none;
        fit.shape = fit_reduced(m,
                                {linear.H, g, linear.y.squaredNorm(), prior_scale(linear, o.person_prior_weight),
                                 prior_scale(linear, o.expression_prior_weight)},
                                o.method, unread);
        current = rows.positions(core_kron(fit.shape.u2, fit.shape.u3));
        update_camera(fit, current, pinhole);
        fit.reprojection_error_px = rms_error(fit, current);
        const double gain = best.reprojection_error_px - fit.reprojection_error_px;
        if (gain > 0) best = fit;
        if (gain < 1e-2 * fit.reprojection_error_px) break;
    }
    best.iterations = std::min(fit.iterations, o.max_iterations);
    return best;
}

void LandmarkProblem::read(LandmarkFit& fit) const {
    if (o.reading == LandmarkReading::face && m.star().available) {
        fit.shape.reading = read_face(m, fit.shape.u2, fit.shape.u3);
    } else if ((o.reading == LandmarkReading::points || o.reading == LandmarkReading::line_from_coordinates) && m.star().available) {
        const Eigen::VectorXd current = rows.positions(core_kron(fit.shape.u2, fit.shape.u3));
        LinearisedPoints linear;
        linear.at(fit.camera, fit.vertices, rows, current, points, spread, offsets);
        const Eigen::VectorXd g = linear.B.transpose() * linear.y;
        const PersonPrior prior = person_prior(m, prior_scale(linear, o.person_prior_weight));
        const int line = o.reading == LandmarkReading::line_from_coordinates ? read_star(m.star(), fit.shape.u3).line : -1;
        fit.shape.reading = read_expression(m, {linear.H, g, linear.y.squaredNorm(), prior_scale(linear, o.expression_prior_weight)},
                                            fit.shape.u2, &prior, o.anchor, line);
    } else {
        fit.shape.reading = read_star(m.star(), fit.shape.u3);
    }
    const PersonSpread persons = person_spread(m);
    fit.head_distance = person_distance(persons, fit.shape.u2);
    fit.farthest_training_person = persons.farthest;
}

}  // namespace

LandmarkFit fit_landmarks(const Model& m, const Eigen::Matrix2Xd& points, const LandmarkFitOptions& o) {
    if (!(o.focal_px >= 0) || !std::isfinite(o.focal_px)) throw InputError("the focal length is not a positive number of pixels");
    if (o.focal_px > 0 && o.camera == CameraModel::orthographic) throw InputError("a focal length is given for the orthographic camera");
    const LandmarkProblem problem(m, points, o);
    const bool pinhole = o.camera == CameraModel::pinhole || o.focal_px > 0;
    LandmarkFit fit = problem.alternate(pinhole);
    if (o.camera == CameraModel::automatic && !pinhole) {
        // Both cameras: the pinhole kept only where it draws the points clearly closer.
        LandmarkFit close = problem.alternate(true);
        const double orthographic_error = fit.reprojection_error_px;
        if (close.camera.perspective() && close.reprojection_error_px < (1 - o.pinhole_gain) * orthographic_error) fit = std::move(close);
        fit.orthographic_error_px = orthographic_error;
    }
    fit.point_offsets = problem.offsets;
    problem.read(fit);
    return fit;
}

namespace {

nlohmann::json landmark_fit_document(const Model& m, const LandmarkFit& fit, const LandmarkFitRecord& record) {
    nlohmann::json j;
    std::vector<std::vector<double>> rotation(3, std::vector<double>(3));
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) rotation[static_cast<size_t>(a)][static_cast<size_t>(b)] = fit.camera.rotation(a, b);
    const Eigen::Vector3d angles = fit.camera.yaw_pitch_roll();
    j["camera"] = {
        {"model", fit.camera.perspective()
                      ? "pinhole: image = scale * distance / (distance - q.z) * [1 0 0; 0 -1 0] * q + translation, q = rotation * X"
                      : "scaled orthographic: image = scale * [1 0 0; 0 -1 0] * rotation * X + translation"},
        {"rotation", rotation},
        {"yaw_pitch_roll_degrees", {angles[0], angles[1], angles[2]}},
        {"scale", fit.camera.scale},
        {"translation", {fit.camera.translation[0], fit.camera.translation[1]}}};
    if (fit.camera.perspective()) j["camera"]["distance"] = fit.camera.distance, j["camera"]["focal_px"] = fit.camera.focal_px();
    if (fit.orthographic_error_px > 0) j["camera"]["orthographic_error_px"] = fit.orthographic_error_px;
    j["method"] = fit_method_name(fit.shape.method);
    j["person_coefficients"] = values_of(fit.shape.u2);
    j["expression_coefficients"] = values_of(fit.shape.u3);
    if (fit.shape.p2.size()) j["person_weights"] = values_of(fit.shape.p2);
    j["reprojection_error_px"] = fit.reprojection_error_px;
    j["iterations"] = fit.iterations;
    j["head_distance"] = {{"from_mean_person", fit.head_distance},
                          {"farthest_training_person", fit.farthest_training_person},
                          {"unit", "the training persons' RMS distance of their apathy faces from the mean person's"}};
    j["landmark_vertices"] = fit.vertices;
    // Where each point was placed from its vertex (mm, model coordinates): dlib's offsets by
    // default on the built-in face, so the fitted points are landmark_vertices + these.
    std::vector<std::vector<double>> offsets;
    for (const Eigen::Vector3d& d : fit.point_offsets) offsets.push_back({d.x(), d.y(), d.z()});
    j["point_offsets_mm"] = offsets;
    if (m.star().available && fit.shape.reading.line >= 0) add_reading_json(j, fit.shape.reading);
    if (!record.landmarks_from.empty()) j["landmarks_from"] = record.landmarks_from;
    if (record.detected) {
        const FaceBox& b = record.box;
        j["face"] = {{"index", record.face_index},
                     {"faces_found", record.faces_found},
                     {"box", {{"left", b.left}, {"top", b.top}, {"width", b.width}, {"height", b.height}, {"confidence", b.confidence}}},
                     {"confidence", b.confidence}};
    }
    if (!record.image.empty()) j["image"] = {{"path", record.image}, {"width", record.image_width}, {"height", record.image_height}};
    if (!record.textured_mesh.empty()) j["textured_mesh"] = {{"path", record.textured_mesh}, {"vertices_seen", record.vertices_seen}};
    for (const auto& [target, frames] : record.morph) j["morph"].push_back({{"to", target}, {"frames", frames}});
    return j;
}

}  // namespace

std::string landmark_fit_json(const Model& m, const LandmarkFit& fit, const LandmarkFitRecord& record) {
    return landmark_fit_document(m, fit, record).dump(2) + "\n";
}

std::string landmark_fits_json(const Model& m, const std::vector<std::pair<LandmarkFit, LandmarkFitRecord>>& fits) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& [fit, record] : fits) list.push_back(landmark_fit_document(m, fit, record));
    return list.dump(2) + "\n";
}

LandmarkFitFile parse_landmark_fit(const std::string& text, const std::string& source, int face) {
    LandmarkFitFile out;
    try {
        const nlohmann::json all = nlohmann::json::parse(text);
        // `fit-landmarks --face all` writes a list, most confident first.
        if (all.is_array() && (face < 0 || face >= static_cast<int>(all.size())))
            throw InputError(source, "holds " + std::to_string(all.size()) + " face(s); there is no face " + std::to_string(face));
        if (!all.is_array() && face != 0) throw InputError(source, "holds one face's fit; there is no face " + std::to_string(face));
        const nlohmann::json& j = all.is_array() ? all[static_cast<size_t>(face)] : all;
        auto vec = [](const nlohmann::json& a) {
            const std::vector<double> v = a.get<std::vector<double>>();
            return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
        };
        out.u2 = vec(j.at("person_coefficients"));
        out.u3 = vec(j.at("expression_coefficients"));
        const auto& c = j.at("camera");
        const auto rotation = c.at("rotation").get<std::vector<std::vector<double>>>();
        if (rotation.size() != 3) throw InputError(source, "camera.rotation is not 3 x 3");
        for (int a = 0; a < 3; ++a) {
            if (rotation[static_cast<size_t>(a)].size() != 3) throw InputError(source, "camera.rotation is not 3 x 3");
            for (int b = 0; b < 3; ++b) out.camera.rotation(a, b) = rotation[static_cast<size_t>(a)][static_cast<size_t>(b)];
        }
        out.camera.scale = c.at("scale").get<double>();
        const auto t = c.at("translation").get<std::vector<double>>();
        if (t.size() != 2) throw InputError(source, "camera.translation needs 2 numbers");
        out.camera.translation = {t[0], t[1]};
        out.camera.distance = c.value("distance", 0.0);
        if (!(out.camera.distance >= 0) || !std::isfinite(out.camera.distance))
            throw InputError(source, "camera.distance is not a non-negative number");
        out.reprojection_error_px = j.value("reprojection_error_px", 0.0);
        out.emotion = j.value("emotion", std::string());
        out.strength = j.value("strength", 0.0);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(source, std::string("not a fit-landmarks result: ") + e.what());
    }
    return out;
}

LandmarkFitFile read_landmark_fit(const std::string& path, int face) { return parse_landmark_fit(read_file(path), path, face); }

}  // namespace apathy
