// How typical a person is: distances of apathy faces from the mean training person's, measured on
// the dense shapes (the truth) against the core-space shortcut the fits use.
#include "apathy/person_typicality.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace apathy;

TEST_CASE("person typicality: each training person's distance is their apathy face's dense distance from the mean person's") {
    PlantedSpec spec;
    spec.persons = 12;
    spec.grid = 9;
    const Model model = train_model(make_planted_dataset(spec).data);
    REQUIRE(model.star().available);
    const PersonSpread spread = person_spread(model);
    const Eigen::VectorXd apathy = model.apathy_coefficients();
    const Eigen::VectorXd mean_face = model.synthesize(spread.mean, apathy);
    // The RMS over the training persons, from the dense apathy faces.
    double sum = 0, largest = 0;
    for (int p = 0; p < model.person_count(); ++p) {
        const double d = (model.synthesize(model.person_coefficients(p), apathy) - mean_face).norm();
        sum += d * d;
        largest = std::max(largest, d);
    }
    const double rms = std::sqrt(sum / model.person_count());
    CHECK(spread.rms_mm == doctest::Approx(rms).epsilon(1e-9));
    CHECK(spread.farthest == doctest::Approx(largest / rms).epsilon(1e-9));
    for (int p = 0; p < model.person_count(); ++p) {
        const double dense = (model.synthesize(model.person_coefficients(p), apathy) - mean_face).norm() / rms;
        CHECK(person_distance(spread, model.person_coefficients(p)) == doctest::Approx(dense).epsilon(1e-9));
        CHECK(person_distance(spread, model.person_coefficients(p)) <= spread.farthest + 1e-12);
    }
    CHECK(person_distance(spread, spread.mean) < 1e-9);
    // A head three times as far from the mean as the farthest person lies beyond every one.
    int farthest = 0;
    for (int p = 1; p < model.person_count(); ++p)
        if (person_distance(spread, model.person_coefficients(p)) > person_distance(spread, model.person_coefficients(farthest)))
            farthest = p;
    const Eigen::VectorXd beyond = spread.mean + 3 * (model.person_coefficients(farthest) - spread.mean);
    CHECK(person_distance(spread, beyond) == doctest::Approx(3 * spread.farthest).epsilon(1e-9));
}
