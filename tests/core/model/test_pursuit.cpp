#include "apathy/model.hpp"
#include "apathy/planted.hpp"
#include "apathy/pursuit.hpp"
#include "apathy/random.hpp"

#include <doctest/doctest.h>

using namespace apathy;

namespace {
// |cosine| of the best-matching recovered axis for each planted direction, each axis used once.
std::vector<double> match_up_to_sign_and_order(const Eigen::MatrixXd& recovered, const Eigen::MatrixXd& planted) {
    std::vector<bool> used(static_cast<size_t>(recovered.cols()), false);
    std::vector<double> cosines;
    for (Eigen::Index k = 0; k < planted.cols(); ++k) {
        double best = -1;
        Eigen::Index best_axis = -1;
        for (Eigen::Index a = 0; a < recovered.cols(); ++a) {
            if (used[static_cast<size_t>(a)]) continue;
            const double c = std::abs(recovered.col(a).normalized().dot(planted.col(k).normalized()));
            if (c > best) best = c, best_axis = a;
        }
        used[static_cast<size_t>(best_axis)] = true;
        cosines.push_back(best);
    }
    return cosines;
}
}  // namespace

TEST_CASE("projection pursuit recovers planted independent directions (symmetric sources about the centre)") {
    const int n = 4, samples = 4000;
    Random random(11);
    Eigen::MatrixXd mixing(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) mixing(i, j) = random.normal();
    const Eigen::VectorXd centre = Eigen::VectorXd::LinSpaced(n, -1, 1);
    Eigen::MatrixXd x(samples, n);
    for (int s = 0; s < samples; ++s) {
        Eigen::VectorXd source(n);
        source[0] = random.uniform(-1, 1);                                                    // sub-Gaussian
        source[1] = std::log(random.uniform() + 1e-300) * (random.uniform() < 0.5 ? 1 : -1);  // Laplace
        source[2] = random.uniform() < 0.1 ? random.normal() * 3 : 0.0;                       // sparse
        source[3] = random.uniform() < 0.5 ? 1.0 : -1.0;                                      // binary
        x.row(s) = (centre + mixing * source).transpose();
    }
    const PursuitBasis basis = projection_pursuit(x, centre);
    for (double c : match_up_to_sign_and_order(basis.axes, mixing)) CHECK(c > 0.99);
    // to_axes inverts axes.
    CHECK((basis.to_axes * basis.axes - Eigen::MatrixXd::Identity(n, n)).norm() < 1e-9);
}

TEST_CASE("projection pursuit about apathy recovers the emotion lines of a planted star") {
    PlantedSpec spec;
    spec.persons = 12;
    spec.grid = 8;
    spec.emotions = 6;
    const PlantedDataset planted = make_planted_dataset(spec);
    TrainOptions options;
    options.ranks.person_rank = 5;
    options.ranks.expression_rank = 6;  // one axis per emotion
    const Model model = train_model(planted.data, options);
    REQUIRE(model.pursuit().axes.cols() == 6);
    Eigen::MatrixXd lines(6, 6);
    for (int k = 0; k < 6; ++k) lines.col(k) = model.star().lines[static_cast<size_t>(k)].direction;
    for (double c : match_up_to_sign_and_order(model.pursuit().axes, lines)) CHECK(c > 0.99);
    // Axes are signed towards the emotions: each line direction has positive coordinates on its axis.
    for (int k = 0; k < 6; ++k) CHECK((model.pursuit().to_axes * lines.col(k)).maxCoeff() > 0);
    // Sorted by |fourth-order moment|.
    for (Eigen::Index i = 1; i < model.pursuit().kurtosis.size(); ++i)
        CHECK(std::abs(model.pursuit().kurtosis[i]) <= std::abs(model.pursuit().kurtosis[i - 1]) + 1e-12);
}
