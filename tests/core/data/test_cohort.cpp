// The built-in cohort: determinism, counts, mesh sanity, and that the core finds the planted
// ground truth (apathy shapes, emotion labels) on it.
#include "../../../core/data/src/cohort_face.hpp"
#include "apathy/cohort.hpp"
#include "apathy/fit.hpp"
#include "apathy/model.hpp"

#include <doctest/doctest.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

using namespace apathy;
namespace fs = std::filesystem;

namespace {
const Cohort& default_cohort() {
    static const Cohort cohort = make_cohort();
    return cohort;
}
const Model& default_model() {
    static const Model model = train_model(default_cohort().data);
    return model;
}
Eigen::Vector3d vertex(const Eigen::VectorXd& shape, int v) { return shape.segment<3>(3 * v); }
Eigen::Vector3d normal_of(const Eigen::VectorXd& shape, const Eigen::Vector3i& f) {
    return (vertex(shape, f[1]) - vertex(shape, f[0])).cross(vertex(shape, f[2]) - vertex(shape, f[0]));
}
std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

TEST_CASE("cohort: the same seed gives the same numbers and byte-identical files") {
    CohortSpec spec;
    spec.persons = 3;
    spec.seed = 7;
    const Cohort a = make_cohort(spec), b = make_cohort(spec);
    CHECK(a.data.shapes == b.data.shapes);
    spec.seed = 8;
    CHECK(make_cohort(spec).data.shapes != a.data.shapes);

    const fs::path root = fs::temp_directory_path() / ("apathy_cohort_" + std::to_string(::getpid()));
    fs::remove_all(root);
    write_cohort(a, (root / "one").string());
    write_cohort(b, (root / "two").string());
    int files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(root / "one")) {
        if (!entry.is_regular_file()) continue;
        ++files;
        const fs::path twin = root / "two" / fs::relative(entry.path(), root / "one");
        CHECK_MESSAGE(slurp(entry.path()) == slurp(twin), entry.path().string());
    }
    CHECK(files == 3 * 25 + 2 + 3 + 1);  // OBJs, manifest, landmarks, truth OBJs, truth.json
    const auto truth = nlohmann::json::parse(slurp(root / "one" / "truth" / "truth.json"));
    CHECK(truth["seed"] == 7);
    CHECK(truth["persons"].size() == 3);
    CHECK(truth["samples"].size() == 75);
    CHECK(truth["persons"]["p001"]["anatomy"].size() >= 10);
    CHECK(truth["samples"][1]["expression"] == "anger_1");
    fs::remove_all(root);
}

TEST_CASE("cohort: counts, IDs, labels and landmarks") {
    const Cohort& c = default_cohort();
    CHECK(c.data.person_count() == 100);
    CHECK(c.data.persons.front() == "p000");
    CHECK(c.data.persons.back() == "p099");
    REQUIRE(c.data.expression_count() == 25);
    CHECK(c.data.expressions[0].name() == "neutral_0");
    CHECK(c.data.expressions[24].name() == "surprise_4");
    CHECK(c.data.vertex_count() > 7000);
    CHECK(c.data.vertex_count() < 7600);
    REQUIRE(c.data.landmarks.count("ibug68"));
    REQUIRE(c.data.landmarks.count("bu3dfe83"));
    CHECK(c.data.landmarks.at("ibug68").size() == 68);
    CHECK(c.data.landmarks.at("bu3dfe83").size() == 83);
    // iBUG points are 68 different vertices, and the nose tip (30) is the most forward of them.
    const auto& ibug = c.data.landmarks.at("ibug68");
    CHECK(std::set<int>(ibug.begin(), ibug.end()).size() == 68);
    const Eigen::VectorXd apathy = c.apathy_shapes.col(0);
    for (int k = 0; k < 68; ++k) CHECK(vertex(apathy, ibug[30]).z() >= vertex(apathy, ibug[static_cast<size_t>(k)]).z());
    // Eyes are left of the nose for 36-41 and right for 42-47 (image left = the subject's right).
    CHECK(vertex(apathy, ibug[36]).x() < vertex(apathy, ibug[30]).x());
    CHECK(vertex(apathy, ibug[45]).x() > vertex(apathy, ibug[30]).x());
    CHECK(vertex(apathy, ibug[8]).y() < vertex(apathy, ibug[57]).y());  // chin below the lower lip
}

TEST_CASE("cohort: no degenerate or flipped triangles in any sample") {
    const Cohort& c = default_cohort();
    const auto& faces = c.data.faces;
    for (int p = 0; p < 10; ++p) {
        const Eigen::VectorXd apathy = c.apathy_shapes.col(p);
        for (int e = 0; e < c.data.expression_count(); ++e) {
            const Eigen::VectorXd shape = c.data.shape(p, e);
            int degenerate = 0, flipped = 0;
            for (Eigen::Index f = 0; f < faces.cols(); ++f) {
                const Eigen::Vector3d n = normal_of(shape, faces.col(f)), n0 = normal_of(apathy, faces.col(f));
                degenerate += 0.5 * n.norm() < 1e-2;  // mm^2
                flipped += n.dot(n0) <= 0;
            }
            CAPTURE(p);
            CAPTURE(e);
            CHECK(degenerate == 0);
            CHECK(flipped == 0);
        }
    }
    // At apathy every triangle faces the way the template's does (outwards).
    const auto& face = cohort::face_template();
    const Eigen::VectorXd base = Eigen::Map<const Eigen::VectorXd>(face.base.data(), face.base.size());
    for (int p = 0; p < 100; ++p) {
        const Eigen::VectorXd apathy = c.apathy_shapes.col(p);  // once: a column passed as VectorXd is a copy per call
        int inward = 0;
        for (Eigen::Index f = 0; f < faces.cols(); ++f) inward += normal_of(apathy, faces.col(f)).dot(normal_of(base, faces.col(f))) <= 0;
        CHECK(inward == 0);
    }
}

TEST_CASE("cohort: the mouth is closed at apathy and open at surprise level 4, the jaw drop is a rotation") {
    const Cohort& c = default_cohort();
    const auto& face = cohort::face_template();
    const int surprise4 = 24;
    REQUIRE(c.data.expressions[static_cast<size_t>(surprise4)].name() == "surprise_4");
    const size_t middle = face.slit_upper.size() / 2;
    for (int p = 0; p < 100; ++p) {
        const Eigen::VectorXd apathy = c.apathy_shapes.col(p);
        for (size_t k = 0; k < face.slit_upper.size(); ++k)
            CHECK((vertex(apathy, face.slit_upper[k]) - vertex(apathy, face.slit_lower[k])).norm() == 0);
        const Eigen::VectorXd open = c.data.shape(p, surprise4);
        CHECK((vertex(open, face.slit_upper[middle]) - vertex(open, face.slit_lower[middle])).norm() > 8);
    }
    // AU26 alone: lower-jaw points keep their distance from the hinge axis (a rotation, not a bulge).
    Activations drop{};
    drop[static_cast<size_t>(action_unit_index(26))] = 1;
    const Anatomy& anatomy = c.anatomy[3];
    const Eigen::Matrix3Xd rest = cohort::apathy_face(face, anatomy);
    const Eigen::Matrix3Xd moved = cohort::expressive_face(face, anatomy, rest, drop);
    const int chin = c.data.landmarks.at("ibug68")[8];
    const Eigen::Vector2d hinge(cohort::kHingeY * anatomy.face_height, cohort::kHingeZ * anatomy.face_depth);
    const double before = (rest.col(chin).tail<2>() - hinge).norm(), after = (moved.col(chin).tail<2>() - hinge).norm();
    CHECK(after == doctest::Approx(before).epsilon(1e-12));
    CHECK(moved(1, chin) < rest(1, chin) - 10);               // the chin goes down
    CHECK(moved(0, chin) == doctest::Approx(rest(0, chin)));  // about a left-right axis
}

TEST_CASE("cohort: neutral is not apathy") {
    const Cohort& c = default_cohort();
    for (int p = 0; p < 100; ++p) {
        const Activations& neutral = c.activations[static_cast<size_t>(c.data.column(p, 0))];
        double sum = 0;
        for (double a : neutral) sum += a;
        CHECK(sum > 0.2);
    }
    const Model& m = default_model();
    REQUIRE(m.star().available);
    const double neutral_distance = (m.expression_coefficients(0) - m.star().apathy).norm();
    CHECK(neutral_distance > 5 * m.star().residual);
}

TEST_CASE("cohort: the synthesised apathy shape of each person is far closer to the truth than its neutral") {
    const Cohort& c = default_cohort();
    const Model& m = default_model();
    double error_sum = 0, neutral_sum = 0;
    int persons_closer = 0;
    for (int p = 0; p < 100; ++p) {
        const Eigen::VectorXd truth = c.apathy_shapes.col(p);
        const double error = (m.synthesize(m.person_coefficients(p), m.apathy_coefficients()) - truth).norm();
        const double neutral = (c.data.shape(p, 0) - truth).norm();
        error_sum += error;
        neutral_sum += neutral;
        persons_closer += error < neutral;
    }
    const double ratio = error_sum / neutral_sum;
    MESSAGE("apathy error / neutral distance = " << ratio << ", persons closer than their neutral: " << persons_closer);
    CHECK(ratio < 0.4);  // reached: 0.295 (seed 1)
    CHECK(persons_closer >= 95);
}

TEST_CASE("cohort: nearest-centroid emotion classification of held-out persons is far above chance") {
    const Cohort& c = default_cohort();
    const int P = 80, E = c.data.expression_count();
    Dataset training = c.data;
    training.persons.resize(P);
    Eigen::MatrixXd shapes(c.data.shapes.rows(), static_cast<Eigen::Index>(P) * E);
    for (int e = 0; e < E; ++e)
        for (int p = 0; p < P; ++p) shapes.col(p + P * e) = c.data.shape(p, e);
    training.shapes = shapes;
    const Model m = train_model(training);
    std::map<std::string, Eigen::VectorXd> centroid;
    std::map<std::string, int> count;
    for (int e = 0; e < E; ++e) {
        const std::string& k = m.expressions[static_cast<size_t>(e)].emotion;
        if (!centroid.count(k)) centroid[k] = Eigen::VectorXd::Zero(m.expression_rank());
        centroid[k] += m.expression_coefficients(e);
        ++count[k];
    }
    for (auto& [k, v] : centroid) v /= count[k];
    int correct = 0, total = 0;
    for (int p = P; p < c.data.person_count(); ++p)
        for (int e = 0; e < E; ++e) {
            const FitResult fit = fit_shape(m, c.data.shape(p, e), FitMethod::prop1);
            std::string best;
            double best_distance = 1e300;
            for (const auto& [k, v] : centroid)
                if ((fit.u3 - v).norm() < best_distance) best_distance = (fit.u3 - v).norm(), best = k;
            correct += best == m.expressions[static_cast<size_t>(e)].emotion;
            ++total;
        }
    const double accuracy = static_cast<double>(correct) / total;
    MESSAGE("prop1 nearest-centroid accuracy on 20 held-out persons: " << accuracy << " (chance 1/7)");
    CHECK(accuracy > 0.5);  // reached: 0.77 (seed 1)
}
