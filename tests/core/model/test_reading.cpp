// Readings off the star: a face the model made reads back the emotion and strength it was made
// with, for every fit method, for training persons and mixes of them, noise-free and under noise;
// a face moved off the star says so. The truth is the synthesis request itself.
#include "apathy/fit.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/reading.hpp"
#include "fixtures.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <random>

using namespace apathy;
using apathy::testing::builtin_model;

namespace {

struct Person {
    std::string name;
    Eigen::VectorXd u2;
};

std::vector<Person> persons_to_read(const Model& m) {
    return {{"p003", m.person_coefficients(m.person_index("p003"))},
            {"p050", m.person_coefficients(m.person_index("p050"))},
            {"mix of p012, p071, p090", m.person_mix({{"p012", 0.5}, {"p071", 0.3}, {"p090", 0.2}})}};
}

// The worst |strength error| over every emotion, strength and person; fails on a wrong emotion.
double worst_round_trip(const Model& m, FitMethod method, double noise_mm, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0, noise_mm);
    double worst = 0;
    for (const Person& person : persons_to_read(m))
        for (const EmotionLine& line : m.star().lines)
            for (double strength : {-1.0, 0.5, 2.5, 4.0, 5.5}) {
                Eigen::VectorXd shape = m.synthesize(person.u2, m.emotion_coefficients(line.emotion, strength));
                if (noise_mm > 0)
                    for (Eigen::Index i = 0; i < shape.size(); ++i) shape[i] += noise(rng);
                const FitResult fit = fit_shape(m, shape, method);
                INFO(std::string(fit_method_name(method)), " ", person.name, " ", line.emotion, " ", strength, " read as ",
                     fit.reading.emotion, " ", fit.reading.strength);
                CHECK(fit.reading.emotion == line.emotion);
                worst = std::max(worst, std::abs(fit.reading.strength - strength));
            }
    return worst;
}

}  // namespace

TEST_CASE("reading: every method reads back the emotion and strength the model made, noise-free (<= 0.05 levels)") {
    const Model& m = builtin_model();
    for (FitMethod method : {FitMethod::baseline, FitMethod::prop1, FitMethod::prop2}) {
        const double worst = worst_round_trip(m, method, 0, 1);
        MESSAGE(std::string(fit_method_name(method)), ": worst strength error ", worst);
        CHECK(worst <= 0.05);
    }
}

TEST_CASE("reading: with 0.5 mm Gaussian noise on the built-in face, within 0.3 levels") {
    const Model& m = builtin_model();
    for (FitMethod method : {FitMethod::baseline, FitMethod::prop1, FitMethod::prop2}) {
        const double worst = worst_round_trip(m, method, 0.5, 7);
        MESSAGE(std::string(fit_method_name(method)), " under 0.5 mm noise: worst strength error ", worst);
        CHECK(worst <= 0.3);
    }
}

TEST_CASE("reading: the residual grows as a face leaves the star, and a face between two lines names both") {
    const Model& m = builtin_model();
    const Eigen::VectorXd u2 = m.person_coefficients(m.person_index("p020"));
    const int happy = m.star().line_of("happiness"), surprise = m.star().line_of("surprise");
    REQUIRE(happy >= 0);
    REQUIRE(surprise >= 0);
    const Eigen::VectorXd on_line = m.star().point(happy, 3);
    const Eigen::VectorXd other = m.star().point(surprise, 3);

    // Moving from happiness 3 towards surprise 3: off_star rises from zero.
    double previous = -1;
    for (double mix : {0.0, 0.1, 0.2, 0.3}) {
        const StarReading r = read_face(m, u2, (1 - mix) * on_line + mix * other);
        INFO("mix ", mix, ": ", describe_reading(r), ", off_star ", r.off_star);
        CHECK(r.emotion == "happiness");
        CHECK(r.off_star > previous);
        previous = r.off_star;
    }
    CHECK(read_face(m, u2, on_line).off_star < 1e-6);
    CHECK(read_face(m, u2, on_line).clarity == Clarity::clear);
    CHECK(describe_reading(read_face(m, u2, on_line)) == "happiness 3.00");

    // Halfway: both lines are named, the face lies in their plane.
    const StarReading half = read_face(m, u2, 0.5 * on_line + 0.5 * other);
    INFO(describe_reading(half), " off_star ", half.off_star, " pair ", half.pair_off_star);
    CHECK(half.clarity == Clarity::between);
    CHECK(((half.emotion == "happiness" && half.second_emotion == "surprise") ||
           (half.emotion == "surprise" && half.second_emotion == "happiness")));
    CHECK(half.pair_off_star < 1e-6);
    CHECK(describe_reading(half).rfind("between ", 0) == 0);

    // Far from every line: no emotion is named as the reading. A direction at right angles to
    // apathy and every line in the face's own metric (the person's shapes), where off_star is 1.
    const Eigen::Index L3 = m.expression_rank();
    Eigen::MatrixXd metric(L3, L3);  // u3^T metric u3 = |M (u3 (x) u2)|^2
    for (Eigen::Index c = 0; c < L3; ++c)
        for (Eigen::Index d = 0; d < L3; ++d)
            metric(c, d) = core_kron(u2, Eigen::VectorXd::Unit(L3, c)).dot(m.core_gram() * core_kron(u2, Eigen::VectorXd::Unit(L3, d)));
    Eigen::MatrixXd span(L3, static_cast<Eigen::Index>(m.star().lines.size()) + 1);
    span.col(0) = m.star().apathy;
    for (size_t k = 0; k < m.star().lines.size(); ++k) span.col(static_cast<Eigen::Index>(k) + 1) = m.star().lines[k].direction;
    Eigen::VectorXd orthogonal = Eigen::VectorXd::Unit(L3, L3 - 1);
    for (int pass = 0; pass < 2; ++pass)  // (L3 = 9 > 7 leaves some)
        orthogonal -= span * (span.transpose() * metric * span).ldlt().solve(span.transpose() * metric * orthogonal);
    REQUIRE(std::sqrt(orthogonal.dot(metric * orthogonal)) > 1e-6);
    const Eigen::VectorXd step = on_line - m.star().apathy;
    const Eigen::VectorXd away = m.star().apathy + orthogonal * std::sqrt(step.dot(metric * step) / orthogonal.dot(metric * orthogonal));
    const StarReading lost = read_face(m, u2, away);
    INFO(describe_reading(lost), " off_star ", lost.off_star);
    CHECK(lost.off_star == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(lost.clarity == Clarity::unclear);
    CHECK(describe_reading(lost).rfind("no clear emotion (nearest ", 0) == 0);
}

TEST_CASE("reading: apathy and faces near it read as neutral, the training levels do not") {
    const Model& m = builtin_model();
    const Eigen::VectorXd u2 = m.person_coefficients(m.person_index("p007"));
    CHECK(read_face(m, u2, m.star().apathy).clarity == Clarity::neutral);
    for (const EmotionLine& line : m.star().lines) {
        const int k = m.star().line_of(line.emotion);
        CHECK(read_face(m, u2, m.star().point(k, 0.5 * m.star().neutral_threshold)).clarity == Clarity::neutral);
        const StarReading one = read_face(m, u2, m.star().point(k, 1.0));
        CHECK(one.clarity == Clarity::clear);
        CHECK(one.emotion == line.emotion);
        CHECK(one.strength == doctest::Approx(1.0).epsilon(1e-6));
    }
}

TEST_CASE("reading: a fit of a shape with another vertex count or a NaN is one clear error") {
    const Model& m = builtin_model();
    Eigen::VectorXd shape = m.synthesize(m.person_coefficients(0), m.star().apathy);
    CHECK_THROWS_WITH_AS(fit_shape(m, shape.head(shape.size() - 3), FitMethod::prop1), doctest::Contains("vertices"), InputError);
    shape[5] = std::nan("");
    CHECK_THROWS_WITH_AS(fit_shape(m, shape, FitMethod::prop1), doctest::Contains("non-finite"), InputError);
}

TEST_CASE("reading a landmark fit: the built-in face's own expressions seen from three sides read back their emotion") {
    // The truth is the synthesis request: training persons and a mix at every emotion, levels 2
    // and 4, seen at yaw -30, 0 and 30 degrees with 1 px Gaussian noise on the 68 points.
    const Model& m = builtin_model();
    const std::vector<int>& landmarks = m.landmarks.at("ibug68");
    const std::vector<std::vector<int>> candidates = contour_candidates(m, landmarks);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0, 1.0);
    int right = 0, total = 0;
    double strength_error = 0;
    for (const Person& person : persons_to_read(m))
        for (const EmotionLine& line : m.star().lines)
            for (const double strength : {2.0, 4.0})
                for (const double yaw : {-30.0, 0.0, 30.0}) {
                    const Eigen::VectorXd shape = m.synthesize(person.u2, m.emotion_coefficients(line.emotion, strength));
                    const PhotoCamera camera = PhotoCamera::from_angles(yaw, 8, -4, 2.0, {320, 260});
                    const std::vector<int> seen = visible_landmark_vertices(shape, landmarks, candidates, camera);
                    Eigen::Matrix2Xd points(2, 68);
                    for (int i = 0; i < 68; ++i)
                        points.col(i) = camera.project(shape.segment<3>(3 * static_cast<Eigen::Index>(seen[static_cast<size_t>(i)]))) +
                                        Eigen::Vector2d(noise(rng), noise(rng));
                    LandmarkFitOptions options = exact_point_options();  // the model's own vertices, 1 px noise
                    options.slide_contour = true;                        // the jaw's as a silhouette
                    const StarReading reading = fit_landmarks(m, points, options).shape.reading;
                    ++total;
                    if (reading.emotion == line.emotion) ++right, strength_error += std::abs(reading.strength - strength);
                }
    const double mean_error = strength_error / std::max(right, 1);
    MESSAGE(right << " of " << total << " read right, mean strength error " << mean_error << " levels");
    CHECK(right >= 0.9 * total);
    CHECK(mean_error < 0.8);
}

TEST_CASE("reading on a line another reader chose: that line's position and residual, the nearest other line second") {
    // Happiness 3 of a training person, read on the sadness line: the reading names sadness,
    // measures how far off it the face lies (far: the face lies on another line) and names
    // happiness, where it lies, second at its own strength.
    const Model& m = builtin_model();
    const Eigen::VectorXd u2 = m.person_coefficients(m.person_index("p020"));
    const int happy = m.star().line_of("happiness"), sad = m.star().line_of("sadness");
    REQUIRE(happy >= 0);
    REQUIRE(sad >= 0);
    const Eigen::VectorXd k = core_kron(u2, m.star().point(happy, 3));
    const Eigen::VectorXd projection = m.core_gram() * k;
    const ReducedTarget face{m.core_gram(), projection, k.dot(projection), m.shape_scale()};
    const StarReading own = read_expression(m, face, u2, nullptr, PersonAnchor::given);
    const StarReading on_sadness = read_expression(m, face, u2, nullptr, PersonAnchor::given, sad);
    INFO(describe_reading(own), " / ", describe_reading(on_sadness), ", off_star ", on_sadness.off_star);
    CHECK(own.line == happy);
    CHECK(own.strength == doctest::Approx(3).epsilon(1e-6));
    CHECK(on_sadness.line == sad);
    CHECK(on_sadness.emotion == "sadness");
    CHECK(on_sadness.off_star > 0.5);
    CHECK(on_sadness.second_line == happy);
    CHECK(on_sadness.second_strength == doctest::Approx(3).epsilon(1e-6));
    CHECK(on_sadness.clarity != Clarity::clear);
}
