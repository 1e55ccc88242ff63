// Ranks by cross-validation (apathy/rank_selection.hpp) on data whose ranks are known.
#include "apathy/rank_selection.hpp"

#include "apathy/ict_import.hpp"
#include "apathy/model_file.hpp"
#include "apathy/planted.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>

#include <string>

using namespace apathy;

namespace {
PlantedDataset planted(int persons, int person_dims, double noise) {
    PlantedSpec spec;
    spec.persons = persons;
    spec.grid = 10;
    spec.person_dims = person_dims;
    spec.noise = noise;
    return make_planted_dataset(spec);
}
}  // namespace

TEST_CASE("cross-validated ranks on a planted tensor: its person rank, and a star that finds each person's apathy") {
    // x_p = (1, xi_p) with 4-dimensional xi and y_e = (1, eta_e) over six emotions: ranks 5 and 7.
    // L3 comes out above 7: the nearest-centroid rule needs the extra dimensions to tell a line's
    // first levels from its neighbours' (its misread rate is part of the score), which costs the
    // star a little: each person's apathy is still found to a small part of the neutral's distance.
    const PlantedDataset truth = planted(30, 4, 0.05);
    const RankSelection chosen = cross_validate_ranks(truth.data, {});
    CHECK(chosen.person_rank == 5);
    CHECK(chosen.expression_rank >= 7);
    CHECK(chosen.reason.rule == "cv");
    CHECK(chosen.reason.summary.find("L2 = 5, L3 = " + std::to_string(chosen.expression_rank)) != std::string::npos);
    // Every pair tried is recorded; below the planted ranks every pair scores worse than the tolerance.
    REQUIRE(chosen.reason.scores.size() > 10);
    for (const RankScore& s : chosen.reason.scores) {
        CHECK(s.score >= chosen.best.score);
        if (s.person_rank < 5 || s.expression_rank < 7)
            CHECK_MESSAGE(s.score > chosen.best.score * 1.02, s.person_rank << " x " << s.expression_rank);
    }
    TrainOptions options;
    options.ranks.person_rank = chosen.person_rank, options.ranks.expression_rank = chosen.expression_rank;
    const Model model = train_model(truth.data, options);
    REQUIRE(model.star.available);
    double ratio = 0;
    for (int p = 0; p < 30; ++p)
        ratio += (model.synthesize(model.person_coefficients(p), model.star.apathy) - truth.apathy_shape(p)).norm() /
                 (truth.data.shape(p, 0) - truth.apathy_shape(p)).norm();
    MESSAGE("planted: L3 = " << chosen.expression_rank << ", apathy error / neutral distance " << ratio / 30);
    CHECK(ratio / 30 <= 0.25);
    const RankScore* at = nullptr;
    for (const RankScore& s : chosen.reason.scores)
        if (s.person_rank == chosen.person_rank && s.expression_rank == chosen.expression_rank) at = &s;
    REQUIRE(at);
    CHECK(at->centroid_error <= 0.15);  // held-out expressions read right: prop1 >= 85%, the star >= 90%
    CHECK(at->star_error <= 0.10);
}

TEST_CASE(
    "train_cross_validated: the reason for the ranks travels with the model through its file, and small cohorts fall back to energy") {
    const Dataset data = planted(12, 3, 0.05).data;
    const CrossValidatedTraining trained = train_cross_validated(data, {}, true, true);
    REQUIRE(trained.ranks);
    REQUIRE(trained.lambdas);
    CHECK(trained.model.person_rank() == trained.ranks->person_rank);
    CHECK(trained.model.expression_rank() == trained.ranks->expression_rank);
    CHECK(trained.model.lambdas.person_tikhonov == trained.lambdas->best);
    const Model loaded = model_from_bytes(model_bytes(trained.model), "m.npz");
    CHECK(loaded.rank_reason.rule == "cv");
    CHECK(loaded.rank_reason.summary == trained.model.rank_reason.summary);
    REQUIRE(loaded.rank_reason.scores.size() == trained.ranks->reason.scores.size());
    CHECK(loaded.rank_reason.scores.back().star_transfer == trained.ranks->reason.scores.back().star_transfer);

    const Dataset three = planted(3, 2, 0.05).data;  // too few persons to hold some out
    const CrossValidatedTraining small = train_cross_validated(three, {}, true, false);
    CHECK(!small.ranks);
    CHECK(small.model.rank_reason.rule == "energy");
    CHECK(small.model.rank_reason.summary.find("from 4 persons") != std::string::npos);
    CHECK_THROWS_AS(cross_validate_ranks(three, {}), InputError);
    TrainOptions given;
    given.ranks.person_rank = 2, given.ranks.expression_rank = 3;
    CHECK(train_model(three, given).rank_reason.rule == "given");
}

TEST_CASE("the built-in cohort's recorded ranks are the ones cross-validation chooses on it") {
    const RankSelection chosen = cross_validate_ranks(builtin_cohort().data, {});
    MESSAGE(chosen.reason.summary);
    CHECK(chosen.person_rank == kBuiltinPersonRank);
    CHECK(chosen.expression_rank == kBuiltinExpressionRank);
    CHECK(train_on_data("builtin").rank_reason.rule == "cv");
}
