#include "apathy/figures.hpp"
#include "apathy/planted.hpp"
#include "fixtures.hpp"

#include <doctest/doctest.h>

using namespace apathy;
using apathy::testing::colour_at;

namespace {
bool has_colour(const Image& image, Colour c) {
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Colour p = colour_at(image, x, y);
            if (p.r == c.r && p.g == c.g && p.b == c.b) return true;
        }
    return false;
}
}  // namespace

TEST_CASE("a planted two-emotion star lies in the plane Fig. 1 draws, and every emotion is drawn in its colour") {
    PlantedSpec spec;
    spec.persons = 8;
    spec.grid = 8;
    spec.emotions = 2;  // the expression factor is (1, eta) with eta in 2D: a plane through apathy
    TrainOptions options;
    options.ranks.person_rank = 5;
    options.ranks.expression_rank = 3;
    const Model model = train_model(make_planted_dataset(spec).data, options);
    REQUIRE(model.star().available);
    const StarPlane plane = star_plane(model);
    CHECK((plane.axes.transpose() * plane.axes - Eigen::Matrix2d::Identity()).norm() < 1e-12);
    for (int j = 0; j < model.expression_count(); ++j) {
        const Eigen::VectorXd offset = model.expression_coefficients(j) - plane.origin;
        CHECK((offset - plane.axes * (plane.axes.transpose() * offset)).norm() < 1e-8 * (1 + offset.norm()));
    }
    const Image image = expression_space_figure(model).raster();
    CHECK(has_colour(image, apathy_colour()));
    for (const char* emotion : {"neutral", "anger", "disgust"}) CHECK(has_colour(image, emotion_colour(emotion)));
    CHECK_FALSE(has_colour(image, emotion_colour("surprise")));  // not in this data
}
