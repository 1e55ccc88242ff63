// Ranks by cross-validation (apathy/rank_selection.hpp) on data whose ranks are known.
#include "apathy/rank_selection.hpp"

#include "apathy/ict_import.hpp"
#include "apathy/model_file.hpp"
#include "apathy/planted.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>

#include <limits>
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

TEST_CASE("the rank rule on a planted tensor: its person rank, and a star that finds each person's apathy") {
    // x_p = (1, xi_p) with 4-dimensional xi and y_e = (1, eta_e) over six emotions: ranks 5 and 7.
    const PlantedDataset truth = planted(30, 4, 0.05);
    const RankSelection chosen = cross_validate_ranks(truth.data, {});
    MESSAGE(chosen.reason.summary);
    CHECK(chosen.person_rank == 5);
    CHECK(chosen.expression_rank >= 6);
    CHECK(chosen.expression_rank <= 8);
    CHECK(chosen.reason.rule == "cv");
    CHECK(chosen.reason.summary.find("L2 = " + std::to_string(chosen.person_rank)) != std::string::npos);
    CHECK(chosen.reason.summary.find("L3 = " + std::to_string(chosen.expression_rank)) != std::string::npos);
    // Every L3 tried is recorded with its star score; the chosen one is within 2% of the least, and
    // every smaller L3 is not.
    int star_scores = 0;
    for (const RankScore& s : chosen.reason.scores) {
        if (s.score == 0) continue;  // an L2 entry: its person residual
        ++star_scores;
        CHECK(s.score >= chosen.best.score);
        CHECK(s.score == doctest::Approx(s.star_transfer + s.apathy_spread));
        if (s.expression_rank < chosen.expression_rank) CHECK_MESSAGE(s.score > chosen.best.score * 1.02, s.expression_rank);
    }
    CHECK(star_scores == 11);  // L3 = 2 .. 12
    TrainOptions options;
    options.ranks.person_rank = chosen.person_rank, options.ranks.expression_rank = chosen.expression_rank;
    const Model model = train_model(truth.data, options);
    REQUIRE(model.star().available);
    double ratio = 0;
    for (int p = 0; p < 30; ++p)
        ratio += (model.synthesize(model.person_coefficients(p), model.star().apathy) - truth.apathy_shape(p)).norm() /
                 (truth.data.shape(p, 0) - truth.apathy_shape(p)).norm();
    MESSAGE("planted: L3 = " << chosen.expression_rank << ", apathy error / neutral distance " << ratio / 30);
    CHECK(ratio / 30 <= 0.25);
}

TEST_CASE("the rank rule keeps every planted person: L2 is the person space's own rank, up to all a fold can keep") {
    for (int dims : {2, 6, 9}) {
        const PlantedDataset truth = planted(12, dims, 0.0);
        const RankSelection chosen = cross_validate_ranks(truth.data, {});
        INFO("person_dims ", dims, ": ", chosen.reason.summary);
        CHECK(chosen.person_rank == dims + 1);
    }
    // Twelve persons in twelve independent directions: every person is needed, and a
    // leave-one-person-out fold keeps at most eleven.
    const PlantedDataset all = planted(12, 11, 0.0);
    const RankSelection chosen = cross_validate_ranks(all.data, {});
    MESSAGE(chosen.reason.summary);
    CHECK(chosen.person_rank == 11);
    CHECK(chosen.reason.summary.find("every person mode a leave-one-person-out fold can keep") != std::string::npos);
    // The worst person's residual falls with L2 and is recorded for each.
    double previous = std::numeric_limits<double>::infinity();
    for (const RankScore& s : chosen.reason.scores)
        if (s.score == 0) {
            CHECK(s.person_residual <= previous + 1e-12);
            previous = s.person_residual;
        }
    // Noise spread over every person mode: the flat tail is left out.
    const PlantedDataset noisy = planted(30, 4, 0.2);
    CHECK(cross_validate_ranks(noisy.data, {}).person_rank == 5);
}

TEST_CASE(
    "train_cross_validated: the reason for the ranks travels with the model through its file, and small cohorts fall back to energy") {
    const Dataset data = planted(12, 3, 0.05).data;
    const CrossValidatedTraining trained = train_cross_validated(data, {}, CrossValidate::ranks_and_lambdas);
    REQUIRE(trained.ranks);
    REQUIRE(trained.lambdas);
    CHECK(trained.model.person_rank() == trained.ranks->person_rank);
    CHECK(trained.model.expression_rank() == trained.ranks->expression_rank);
    CHECK(trained.model.lambdas.person_tikhonov == trained.lambdas->best);
    const Model loaded = model_from_bytes(model_bytes(trained.model), "m.npz");
    CHECK(loaded.rank_reason.rule == "cv");
    CHECK(loaded.rank_reason.summary == trained.model.rank_reason.summary);
    REQUIRE(loaded.rank_reason.scores.size() == trained.ranks->reason.scores.size());
    CHECK(loaded.rank_reason.scores.back().person_residual == trained.ranks->reason.scores.back().person_residual);
    CHECK(loaded.rank_reason.scores.front().apathy_spread == trained.ranks->reason.scores.front().apathy_spread);
    CHECK(loaded.star().neutral_threshold == trained.lambdas->neutral_threshold);

    const Dataset three = planted(3, 2, 0.05).data;  // too few persons to hold some out
    const CrossValidatedTraining small = train_cross_validated(three, {}, CrossValidate::ranks);
    CHECK(!small.ranks);
    CHECK(small.model.rank_reason.rule == "energy");
    CHECK(small.model.rank_reason.summary.find("from 4 persons") != std::string::npos);
    CHECK_THROWS_AS(cross_validate_ranks(three, {}), InputError);
    TrainOptions given;
    given.ranks.person_rank = 2, given.ranks.expression_rank = 3;
    CHECK(train_model(three, given).rank_reason.rule == "given");
}

TEST_CASE("the built-in cohort's recorded ranks are the ones the rank rule chooses on it") {
    const RankSelection chosen = cross_validate_ranks(builtin_cohort().data, {});
    MESSAGE(chosen.reason.summary);
    CHECK(chosen.person_rank == kBuiltinPersonRank);
    CHECK(chosen.expression_rank == kBuiltinExpressionRank);
    CHECK(train_on_data("builtin").rank_reason.rule == "cv");
}
