#include "apathy/hosvd.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

using namespace apathy;

namespace {
// Squared reconstruction error of the training tensor for a HOSVD.
double reconstruction_error(const Eigen::MatrixXd& shapes, const Hosvd& h, int P, int E) {
    double sum = 0;
    for (int e = 0; e < E; ++e)
        for (int p = 0; p < P; ++p) {
            Eigen::VectorXd w =
                h.mean_shape + contract(h.projected, h.person_basis.row(p).transpose(), h.expression_basis.row(e).transpose());
            sum += (w - shapes.col(p + P * e)).squaredNorm();
        }
    return sum;
}
}  // namespace

TEST_CASE("HOSVD at full rank reconstructs the tensor to round-off") {
    PlantedSpec spec;
    spec.persons = 7;
    spec.grid = 6;
    spec.noise = 0.5;  // noise makes the tensor full rank in both modes
    const auto planted = make_planted_dataset(spec);
    const auto& d = planted.data;
    RankChoice full;
    full.person_rank = d.person_count();
    full.expression_rank = d.expression_count();
    const Hosvd h = compute_hosvd(d.shapes, d.person_count(), d.expression_count(), full);
    const double error = reconstruction_error(d.shapes, h, d.person_count(), d.expression_count());
    CHECK(std::sqrt(error) <= 1e-9 * std::sqrt(h.total_energy));
    // The mean is the mean over all shapes.
    CHECK((h.mean_shape - d.shapes.rowwise().mean()).norm() < 1e-12 * d.shapes.norm());
}

TEST_CASE("truncated HOSVD: the error equals the discarded energy") {
    PlantedSpec spec;
    spec.persons = 9;
    spec.grid = 6;
    spec.noise = 0.5;
    const auto planted = make_planted_dataset(spec);
    const auto& d = planted.data;
    const int P = d.person_count(), E = d.expression_count();

    SUBCASE("expression mode truncated: error = sum of the discarded mode-3 eigenvalues") {
        RankChoice r;
        r.person_rank = P;
        r.expression_rank = 4;
        const Hosvd h = compute_hosvd(d.shapes, P, E, r);
        const double discarded = h.expression_spectrum.tail(E - 4).sum();
        CHECK(reconstruction_error(d.shapes, h, P, E) == doctest::Approx(discarded).epsilon(1e-9));
    }
    SUBCASE("person mode truncated: error = sum of the discarded mode-2 eigenvalues") {
        RankChoice r;
        r.person_rank = 3;
        r.expression_rank = E;
        const Hosvd h = compute_hosvd(d.shapes, P, E, r);
        const double discarded = h.person_spectrum.tail(P - 3).sum();
        CHECK(reconstruction_error(d.shapes, h, P, E) == doctest::Approx(discarded).epsilon(1e-9));
    }
    SUBCASE("both truncated: error = total - kept core energy, bounded by both modes' discards") {
        RankChoice r;
        r.person_rank = 3;
        r.expression_rank = 5;
        const Hosvd h = compute_hosvd(d.shapes, P, E, r);
        const double error = reconstruction_error(d.shapes, h, P, E);
        CHECK(error == doctest::Approx(h.total_energy - h.kept_energy()).epsilon(1e-9));
        CHECK(error <= h.person_spectrum.tail(P - 3).sum() + h.expression_spectrum.tail(E - 5).sum() + 1e-9 * h.total_energy);
        CHECK(error >= h.expression_spectrum.tail(E - 5).sum() * (1 - 1e-9));
    }
}

TEST_CASE("rank criterion: the planted ranks are found, and overrides win") {
    PlantedSpec spec;  // exact multilinear data: person rank 1 + 4, expression rank 1 + 6
    spec.persons = 15;
    spec.grid = 8;
    const auto planted = make_planted_dataset(spec);
    const auto& d = planted.data;
    const Hosvd h = compute_hosvd(d.shapes, d.person_count(), d.expression_count(), RankChoice{0, 0, 1 - 1e-12, 1 - 1e-12, 0});
    CHECK(h.person_rank() == 5);
    CHECK(h.expression_rank() == 7);
    CHECK(h.expression_spectrum[7] < 1e-10 * h.expression_spectrum[0]);
    const Hosvd forced = compute_hosvd(d.shapes, d.person_count(), d.expression_count(), RankChoice{2, 3});
    CHECK(forced.person_rank() == 2);
    CHECK(forced.expression_rank() == 3);
    CHECK(rank_for_energy(Eigen::Vector3d(6, 3, 1), 0.85) == 2);
    CHECK(rank_for_energy(Eigen::Vector3d(6, 3, 1), 0.95) == 3);
}

TEST_CASE("factored HOSVD: the core Gram from the basis Gram equals M^T M formed from M's rows") {
    // Shapes offset + B X with a random 60 x 9 basis (its columns neither orthogonal nor of one
    // length) and 9 x (5 * 4) coefficients.
    std::srand(3);
    const int P = 5, E = 4, K = 9, rows = 60;
    const Eigen::MatrixXd basis = Eigen::MatrixXd::Random(rows, K) * Eigen::VectorXd::LinSpaced(K, 0.5, 3.0).asDiagonal();
    const Eigen::MatrixXd coefficients = Eigen::MatrixXd::Random(K, P * E);
    const Eigen::VectorXd offset = Eigen::VectorXd::Random(rows);
    RankChoice ranks;
    ranks.person_rank = 3;
    ranks.expression_rank = 2;
    Eigen::MatrixXd core_gram;
    const Hosvd h = compute_hosvd_factored(offset, basis, coefficients, P, E, ranks, &core_gram);
    const Eigen::MatrixXd direct = h.projected.transpose() * h.projected;
    REQUIRE(core_gram.rows() == 6);
    REQUIRE(core_gram.cols() == 6);
    CHECK((core_gram - direct).norm() <= 1e-12 * direct.norm());
}
