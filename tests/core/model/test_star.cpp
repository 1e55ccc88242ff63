#include "apathy/model.hpp"
#include "apathy/planted.hpp"
#include "apathy/random.hpp"
#include "apathy/star.hpp"

#include <doctest/doctest.h>

using namespace apathy;

namespace {
std::vector<ExpressionLabel> bu3dfe_labels(int emotions, int levels) {
    std::vector<ExpressionLabel> labels{{"neutral", 0}};
    for (int k = 0; k < emotions; ++k)
        for (int l = 1; l <= levels; ++l) labels.push_back({emotion_name(k), l});
    return labels;
}
double relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }
}  // namespace

TEST_CASE("pencil fit on points: recovers a known vertex and directions within the noise") {
    const int n = 5, K = 6, levels = 4;
    Random random(7);
    Eigen::VectorXd apathy(n);
    for (int i = 0; i < n; ++i) apathy[i] = random.normal();
    Eigen::MatrixXd directions(n, K);
    for (int k = 0; k < K; ++k) {
        for (int i = 0; i < n; ++i) directions(i, k) = random.normal();
        directions.col(k).normalize();
    }
    const auto labels = bu3dfe_labels(K, levels);
    for (double noise : {0.0, 1e-3, 1e-2}) {
        CAPTURE(noise);
        Eigen::MatrixXd x(labels.size(), n);
        x.row(0) = (apathy + 0.2 * directions.col(3)).transpose();  // neutral: off the vertex, left out
        for (size_t j = 1; j < labels.size(); ++j) {
            const int k = static_cast<int>((j - 1) / levels);
            const double t = 0.5 * labels[j].level + 0.05 * labels[j].level * labels[j].level;  // mildly non-linear
            Eigen::VectorXd point = apathy + t * directions.col(k);
            for (int i = 0; i < n; ++i) point[i] += noise * random.normal();
            x.row(static_cast<Eigen::Index>(j)) = point.transpose();
        }
        const StarStructure star = fit_pencil_of_lines(x, labels);
        REQUIRE(star.available);
        REQUIRE(star.lines.size() == 6);
        CHECK((star.apathy - apathy).norm() <= 5 * noise + 1e-9);
        for (int k = 0; k < K; ++k) {
            CHECK(star.lines[static_cast<size_t>(k)].emotion == emotion_name(k));
            // Oriented so strength grows: same sign as the planted direction.
            CHECK(star.lines[static_cast<size_t>(k)].direction.dot(directions.col(k)) >= 1 - 50 * noise - 1e-9);
            CHECK(star.lines[static_cast<size_t>(k)].residual <= 3 * noise + 1e-9);
            // Level l sits at strength l on the level scale.
            CHECK(star.strength_at(k, star.lines[static_cast<size_t>(k)].positions[2]) == doctest::Approx(3));
        }
        CHECK(star.residual <= 3 * noise + 1e-9);
    }
}

TEST_CASE("level scale: piecewise linear through the levels, linear beyond, inverse consistent") {
    StarStructure star;
    star.available = true;
    star.apathy = Eigen::VectorXd::Zero(2);
    EmotionLine line;
    line.emotion = "happiness";
    line.direction = Eigen::Vector2d(1, 0);
    line.levels = {1, 2, 3, 4};
    line.expressions = {1, 2, 3, 4};
    line.positions = {1.0, 1.5, 2.5, 4.0};
    star.lines = {line};
    CHECK(star.strength_at(0, 0.0) == doctest::Approx(0));
    CHECK(star.strength_at(0, 1.25) == doctest::Approx(1.5));
    CHECK(star.strength_at(0, 4.0) == doctest::Approx(4));
    CHECK(star.strength_at(0, 6.0) == doctest::Approx(6));  // mean slope 4 / 4.0
    CHECK(star.strength_at(0, -2.0) == doctest::Approx(-2));
    for (double s : {-3.0, 0.3, 1.7, 3.2, 5.5}) CHECK(star.strength_at(0, star.position_at(0, s)) == doctest::Approx(s));
    const StarReading reading = read_star(star, Eigen::Vector2d(2.5, 0.1));
    CHECK(reading.line == 0);
    CHECK(reading.strength == doctest::Approx(3));
    CHECK(reading.distance == doctest::Approx(0.1));
}

TEST_CASE("trained on planted shapes: the point of apathy gives each person's planted apathy shape") {
    for (double noise : {0.0, 0.05}) {
        CAPTURE(noise);
        PlantedSpec spec;
        spec.persons = 15;
        spec.grid = 10;
        spec.noise = noise;
        const PlantedDataset planted = make_planted_dataset(spec);
        TrainOptions options;
        options.ranks.person_rank = 5;
        options.ranks.expression_rank = 7;  // the planted ranks
        const Model model = train_model(planted.data, options);
        REQUIRE(model.star().available);
        for (int p = 0; p < spec.persons; ++p) {
            const Eigen::VectorXd truth = planted.apathy_shape(p);
            const Eigen::VectorXd apathy = model.synthesize(model.person_coefficients(p), model.apathy_coefficients());
            const Eigen::VectorXd neutral = planted.data.shape(p, model.neutral_index());
            const double error = (apathy - truth).norm();
            CHECK(error <= (noise == 0 ? 1e-6 : 0.2) * (neutral - truth).norm());
            // Emotions at any strength, extrapolated, and conjugate: along the planted lines.
            for (int k : {0, 3, 5})
                for (double s : {2.5, 6.0, -1.5}) {
                    const Eigen::VectorXd eta = planted.apathy + s * planted.directions.col(k);
                    const Eigen::VectorXd shape =
                        model.synthesize(model.person_coefficients(p), model.emotion_coefficients(emotion_name(k), s));
                    CHECK(relative(shape - planted.shape_at(p, planted.apathy),
                                   planted.shape_at(p, eta) - planted.shape_at(p, planted.apathy)) <= (noise == 0 ? 1e-6 : 0.05));
                }
        }
        // Neutral is not apathy.
        const double neutral_distance = (model.expression_coefficients(model.neutral_index()) - model.star().apathy).norm();
        CHECK(neutral_distance > 10 * model.star().residual);
    }
}
