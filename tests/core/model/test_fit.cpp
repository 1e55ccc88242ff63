#include "apathy/error.hpp"
#include "apathy/fit.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

using namespace apathy;

namespace {
struct Fixture {
    PlantedDataset planted;
    Model model;
};
// Trains on all persons but the last, which is held out with its planted factors known.
Fixture held_out_fixture(double noise, Lambdas lambdas = {}) {
    PlantedSpec spec;
    spec.persons = 16;
    spec.grid = 10;
    spec.noise = noise;
    Fixture f{make_planted_dataset(spec), {}};
    Dataset training = f.planted.data;
    const int P = spec.persons - 1, E = training.expression_count();
    training.persons.pop_back();
    Eigen::MatrixXd shapes(training.shapes.rows(), static_cast<Eigen::Index>(P) * E);
    for (int e = 0; e < E; ++e)
        for (int p = 0; p < P; ++p) shapes.col(p + P * e) = f.planted.data.shape(p, e);
    training.shapes = shapes;
    TrainOptions options;
    options.ranks.person_rank = 5;
    options.ranks.expression_rank = 7;
    options.lambdas = lambdas;
    f.model = train_model(training, options);
    return f;
}
}  // namespace

TEST_CASE("every method's energy never increases, and converges") {
    const Fixture f = held_out_fixture(0.05);
    const int held = 15;
    for (FitMethod method : {FitMethod::baseline, FitMethod::prop1, FitMethod::prop2})
        for (int e : {0, 7, 24}) {
            const std::string name = fit_method_name(method);
            CAPTURE(name);
            CAPTURE(e);
            const FitResult fit = fit_shape(f.model, f.planted.data.shape(held, e), method);
            REQUIRE(fit.energy.size() >= 2);
            for (size_t i = 1; i < fit.energy.size(); ++i) CHECK(fit.energy[i] <= fit.energy[i - 1] * (1 + 1e-12) + 1e-9);
            CHECK(fit.iterations < 500);
            CHECK(fit.relative_error < 0.05);
        }
}

TEST_CASE("prop1 recovers planted coefficients of training shapes") {
    const Fixture f = held_out_fixture(0.0, Lambdas{1e-6, 1.0, 1e-6, 1.0});  // weak Tikhonov: little bias
    for (int p : {0, 6, 14})
        for (int e : {0, 5, 13, 24}) {
            CAPTURE(p);
            CAPTURE(e);
            const FitResult fit = fit_shape(f.model, f.planted.data.shape(p, e), FitMethod::prop1);
            CHECK(fit.relative_error < 1e-4);
            // Only the product u2 (x) u3 reaches the shape; the Tikhonov terms balance the scale
            // between the two, so each is recovered up to a factor and its direction exactly.
            const Eigen::VectorXd u2 = f.model.person_coefficients(p), u3 = f.model.expression_coefficients(e);
            CHECK(fit.u2.normalized().dot(u2.normalized()) > 0.999);
            CHECK(fit.u3.normalized().dot(u3.normalized()) > 0.999);
            const Eigen::MatrixXd K = fit.u2 * fit.u3.transpose(), truth = u2 * u3.transpose();
            CHECK((K - truth).norm() < 1e-4 * truth.norm());
            CHECK(fit.p3.sum() == doctest::Approx(1).epsilon(1e-2));
        }
}

TEST_CASE("prop1 and prop2 on a new person: the fitted person's apathy shape is the planted one") {
    const Fixture f = held_out_fixture(0.02);
    const int held = 15;
    const Eigen::VectorXd truth = f.planted.apathy_shape(held);
    for (FitMethod method : {FitMethod::prop1, FitMethod::prop2}) {
        const std::string name = fit_method_name(method);
        CAPTURE(name);
        for (int e : {4, 12, 20}) {
            const FitResult fit = fit_shape(f.model, f.planted.data.shape(held, e), method);
            const Eigen::VectorXd apathy = f.model.synthesize(fit.u2, f.model.apathy_coefficients());
            const Eigen::VectorXd neutral = f.planted.data.shape(held, 0);
            CHECK((apathy - truth).norm() < 0.25 * (neutral - truth).norm());
            // The nearest emotion and strength match the planted label.
            const auto& label = f.model.expressions[static_cast<size_t>(e)];
            REQUIRE(fit.reading.line >= 0);
            CHECK(f.model.star().lines[static_cast<size_t>(fit.reading.line)].emotion == label.emotion);
            CHECK(fit.reading.strength == doctest::Approx(label.level).epsilon(0.15));
        }
    }
}

TEST_CASE("fit rejects shapes of the wrong size or with non-finite values") {
    const Fixture f = held_out_fixture(0.0);
    CHECK_THROWS_AS(fit_shape(f.model, Eigen::VectorXd::Zero(9), FitMethod::prop1), InputError);
    Eigen::VectorXd bad = f.planted.data.shape(0, 0);
    bad[4] = std::nan("");
    CHECK_THROWS_AS(fit_shape(f.model, bad, FitMethod::prop1), InputError);
    CHECK_THROWS_AS(parse_fit_method("prop3"), InputError);
}
