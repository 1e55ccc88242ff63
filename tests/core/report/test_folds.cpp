// The three fold engines of the experiments (core/report/src/folds.hpp): a fold computed from the
// cohort's Gram matrix, or streamed with others from two passes over the shapes, equals the fold
// retrained on its own shapes, model and held-out projections alike.
#include "folds.hpp"

#include "apathy/ict_import.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

using namespace apathy;

namespace {

double relative_frobenius_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    REQUIRE(a.rows() == b.rows());
    REQUIRE(a.cols() == b.cols());
    return (a - b).norm() / std::max(b.norm(), 1e-300);
}

// Everything computed in closed form to `tolerance`; the star and the pursuit axes come from
// iterations that stop at their own tolerances, to 1e-8. On the real face two of the moment
// tensor's eigenvalues nearly coincide, so its axes rotate within their plane under rounding
// (4e-4 between the engines): there only the eigenvalues are compared.
void check_same_fold(const folds::Fold& gram, const folds::Fold& direct, double tolerance, bool axes_well_defined) {
    const Model &g = gram.model, &d = direct.model;
    REQUIRE(g.person_rank() == d.person_rank());
    REQUIRE(g.expression_rank() == d.expression_rank());
    CHECK(g.persons == d.persons);
    CHECK(relative_frobenius_difference(g.hosvd().person_spectrum, d.hosvd().person_spectrum) < tolerance);
    CHECK(relative_frobenius_difference(g.hosvd().expression_spectrum, d.hosvd().expression_spectrum) < tolerance);
    CHECK(std::abs(g.hosvd().total_energy - d.hosvd().total_energy) < tolerance * d.hosvd().total_energy);
    CHECK(relative_frobenius_difference(g.hosvd().person_basis, d.hosvd().person_basis) < tolerance);
    CHECK(relative_frobenius_difference(g.hosvd().expression_basis, d.hosvd().expression_basis) < tolerance);
    CHECK(relative_frobenius_difference(g.core_gram(), d.core_gram()) < tolerance);
    CHECK(relative_frobenius_difference(gram.projections, direct.projections) < tolerance);
    CHECK(relative_frobenius_difference(gram.energies, direct.energies) < tolerance);
    REQUIRE(g.star().available == d.star().available);
    if (d.star().available) {
        CHECK(relative_frobenius_difference(g.star().apathy, d.star().apathy) < 1e-8);
        CHECK(relative_frobenius_difference(g.pursuit().moment_eigenvalues, d.pursuit().moment_eigenvalues) < 1e-8);
        if (axes_well_defined) CHECK(relative_frobenius_difference(g.pursuit().axes, d.pursuit().axes) < 1e-8);
    }
}

std::vector<Eigen::Index> columns(const Dataset& d, const folds::FoldSpec& spec) {
    std::vector<Eigen::Index> held;  // every cohort column outside the fold
    for (int e = 0; e < d.expression_count(); ++e)
        for (int p = 0; p < d.person_count(); ++p) {
            const bool kept =
                std::count(spec.persons.begin(), spec.persons.end(), p) && std::count(spec.expressions.begin(), spec.expressions.end(), e);
            if (!kept) held.push_back(d.column(p, e));
        }
    return held;
}

// 10 persons x 25 expressions on an 8 x 8 grid with noise: every mode has a spectrum with gaps.
Dataset noisy_planted() {
    PlantedSpec spec;
    spec.persons = 10;
    spec.grid = 8;
    spec.noise = 0.05;
    return make_planted_dataset(spec).data;
}

}  // namespace

TEST_CASE("a fold from the Gram matrix equals retraining on the fold's shapes (planted cohort, 1e-10)") {
    const Dataset data = noisy_planted();
    const folds::ShapeGram gram = folds::shape_gram(data);
    Dataset buffer;
    TrainOptions automatic, fixed;
    fixed.ranks.person_rank = 4;
    fixed.ranks.expression_rank = 6;
    for (const TrainOptions& options : {automatic, fixed})
        for (const folds::FoldSpec& fold : {folds::without_person(10, 25, 0), folds::without_person(10, 25, 7),
                                            folds::without_expression(10, 25, 0), folds::without_expression(10, 25, 13)}) {
            const auto held = columns(data, fold);
            check_same_fold(folds::gram_fold(gram, fold, held, options), folds::direct_fold(data, fold, held, options, buffer), 1e-10,
                            true);
        }
}

TEST_CASE("a fold from a factored cohort's coefficients equals retraining on its formed shapes (real face, 1e-10)") {
    const IctCohort cohort = draw_face_cohort(builtin_face(), builtin_cohort_options(6, 3));
    const Dataset dense = cohort.data.dense();
    const folds::ShapeGram gram = folds::shape_gram(cohort.data);
    Dataset buffer;
    TrainOptions options;
    options.ranks.expression_rank = 7;
    for (const folds::FoldSpec& fold : {folds::without_person(6, 25, 2), folds::without_expression(6, 25, 24)}) {
        const auto held = columns(dense, fold);
        check_same_fold(folds::gram_fold(gram, fold, held, options), folds::direct_fold(dense, fold, held, options, buffer), 1e-10, false);
    }
    // Streamed over the isometric coordinates: the same folds from the coefficients.
    const std::vector<folds::FoldRequest> requests{{folds::without_person(6, 25, 2), columns(dense, folds::without_person(6, 25, 2))}};
    std::shared_ptr<Dataset> unused;
    const folds::FoldMaker streamed = folds::fold_maker(cohort.data, options, FoldEngine::streamed, requests, unused);
    check_same_fold(streamed.make(requests[0].spec, requests[0].held),
                    folds::direct_fold(dense, requests[0].spec, requests[0].held, options, buffer), 1e-10, false);
    CHECK_FALSE(unused);  // and without forming the shapes
}

TEST_CASE("folds streamed together equal retraining on each fold's shapes (planted cohort, 1e-10)") {
    const Dataset data = noisy_planted();
    Dataset buffer;
    TrainOptions automatic, fixed;
    fixed.ranks.person_rank = 4;
    fixed.ranks.expression_rank = 6;
    // Beside the experiments' folds, one holding out two persons and an expression at once: pass 1's
    // sums of the kept shapes and the mode Grams' blocks must follow any kept grid.
    folds::FoldSpec grid_hole{{0, 1, 3, 4, 5, 6, 8, 9}, {}};
    for (int e = 0; e < 25; ++e)
        if (e != 11) grid_hole.expressions.push_back(e);
    std::vector<folds::FoldRequest> requests;
    for (const folds::FoldSpec& fold : {folds::without_person(10, 25, 0), folds::without_person(10, 25, 7),
                                        folds::without_expression(10, 25, 0), folds::without_expression(10, 25, 13), grid_hole})
        requests.push_back({fold, columns(data, fold)});
    requests.back().held.resize(7);  // a few of the held-out columns asked for, not all
    for (const TrainOptions& options : {automatic, fixed}) {
        const std::vector<folds::Fold> streamed = folds::streamed_folds(data, requests, options);
        REQUIRE(streamed.size() == requests.size());
        for (size_t f = 0; f < requests.size(); ++f) {
            CAPTURE(f);
            check_same_fold(streamed[f], folds::direct_fold(data, requests[f].spec, requests[f].held, options, buffer), 1e-10, true);
        }
    }
}

TEST_CASE("a streamed maker hands out the folds it made, and only those") {
    const Dataset data = noisy_planted();
    const folds::FoldSpec fold = folds::without_person(10, 25, 3);
    const folds::FoldMaker maker = folds::fold_maker(data, {}, FoldEngine::streamed, {{fold, columns(data, fold)}});
    CHECK(maker.make(fold, columns(data, fold)).energies.size() == 25);
    CHECK_THROWS_AS(maker.make(folds::without_person(10, 25, 4), columns(data, folds::without_person(10, 25, 4))), Error);
    CHECK_THROWS_AS(maker.make(fold, {data.column(3, 0)}), Error);  // the same spec with other columns asked for
}

TEST_CASE("a fold truncated to lower ranks equals the fold computed at those ranks") {
    const Dataset data = noisy_planted();
    const folds::ShapeGram gram = folds::shape_gram(data);
    const folds::FoldSpec fold = folds::without_person(10, 25, 4);
    const auto held = columns(data, fold);
    TrainOptions high, low;
    high.ranks.person_rank = 8, high.ranks.expression_rank = 9;
    low.ranks.person_rank = 3, low.ranks.expression_rank = 6;
    const folds::Fold truncated = folds::truncate_fold(folds::gram_fold(gram, fold, held, high), 3, 6);
    check_same_fold(truncated, folds::gram_fold(gram, fold, held, low), 1e-12, true);
    CHECK_THROWS(folds::truncate_fold(truncated, 4, 6));  // not above the fold's own ranks
}
