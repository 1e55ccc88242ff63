#include "apathy/experiments.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace apathy;

namespace {
Dataset planted(double noise) {
    PlantedSpec spec;
    spec.persons = 10;
    spec.grid = 8;
    spec.noise = noise;
    return make_planted_dataset(spec).data;
}
}  // namespace

TEST_CASE("noise-free planted lines classify perfectly by the star rule") {
    EvaluationOptions options;
    options.transfer = false;
    options.train.ranks.person_rank = 5;
    options.train.ranks.expression_rank = 7;
    const Evaluation ev = evaluate(planted(0.0), options);
    REQUIRE(ev.classification.count("apathy_angular"));
    CHECK(ev.classification.at("apathy_angular").accuracy == 1.0);
    // Nearest centroid is no such guarantee: a line's centroid can sit nearer another line's
    // first levels (reached here: 0.76).
    CHECK(ev.classification.at("prop1").accuracy > 0.5);
    const auto& confusion = ev.classification.at("apathy_angular").confusion;
    REQUIRE(confusion.size() == 7);
    CHECK(confusion[0][0] == 10);  // every neutral (one per held-out person) found
    CHECK(confusion[4][4] == 40);  // happiness: 4 levels x 10 persons
}

TEST_CASE("transfer: prop1's expression-transfer error is below baseline's, and all fit alike") {
    EvaluationOptions options;
    options.classify = false;
    int progress_calls = 0;
    options.progress = [&](const std::string&, int, int) { ++progress_calls; };
    const Evaluation ev = evaluate(planted(0.05), options);
    REQUIRE(ev.transfer.count("baseline"));
    REQUIRE(ev.transfer.count("prop1"));
    REQUIRE(ev.transfer.count("prop2"));
    const TransferErrors& base = ev.transfer.at("baseline");
    const TransferErrors& prop1 = ev.transfer.at("prop1");
    MESSAGE("expression transfer: baseline " << base.expression_transfer.mean << ", prop1 " << prop1.expression_transfer.mean);
    CHECK(prop1.expression_transfer.mean < base.expression_transfer.mean);
    // (a) alike: a held-out expression level is not in the model, so fits are a few per cent off.
    CHECK(base.fit.mean < 0.1);
    CHECK(prop1.fit.mean < 0.1);
    CHECK(std::abs(prop1.fit.mean - base.fit.mean) < 0.02);
    CHECK(prop1.expression_transfer.values.size() == 10 * 25);  // P folds x E shapes
    CHECK(prop1.person_transfer.values.size() == 25 * 10);      // E folds x P shapes
    CHECK(progress_calls == 10 + 25 + 1);
}

TEST_CASE("evaluation stops between folds when cancelled") {
    std::atomic<bool> cancel{true};
    EvaluationOptions options;
    options.cancel = &cancel;
    CHECK_THROWS_WITH(evaluate(planted(0.0), options), "cancelled");
}

TEST_CASE("error summaries: mean, median and 90th percentile") {
    const ErrorSummary s = summarise({4, 1, 3, 2, 5, 6, 7, 8, 9, 10});
    CHECK(s.mean == doctest::Approx(5.5));
    CHECK(s.median == doctest::Approx(5.5));
    CHECK(s.p90 == doctest::Approx(9.1));
}

TEST_CASE("lambda cross-validation: on exact planted data the weakest prior wins, on noisy data the curve is finite") {
    TrainOptions train;
    train.ranks.person_rank = 5;
    train.ranks.expression_rank = 7;
    const LambdaCurve exact = cross_validate_lambdas(planted(0.0), train, 5);
    CHECK(exact.folds == 5);
    REQUIRE(exact.grid.size() == exact.error.size());
    CHECK(exact.best == exact.grid.front());  // no noise: any prior only adds bias
    for (size_t g = 1; g < exact.error.size(); ++g) CHECK(exact.error[g] >= exact.error[0] - 1e-9);
    const LambdaCurve noisy = cross_validate_lambdas(planted(0.5), train, 4);
    for (double e : noisy.error) CHECK(std::isfinite(e));
    CHECK(noisy.error.back() > noisy.error[static_cast<size_t>(std::find(noisy.grid.begin(), noisy.grid.end(), noisy.best) - noisy.grid.begin())]);
}

TEST_CASE("lambdas from the evaluation's own folds equal a separate cross-validation") {
    EvaluationOptions options;
    options.transfer = false;
    options.lambda = true;
    options.lambda_folds = 5;
    options.train.ranks.person_rank = 5;
    options.train.ranks.expression_rank = 7;
    const Dataset data = planted(0.3);
    const Evaluation ev = evaluate(data, options);
    const LambdaCurve separate = cross_validate_lambdas(data, options.train, 5);
    REQUIRE(ev.lambda.grid == separate.grid);
    CHECK(ev.lambda.folds == 5);
    for (size_t g = 0; g < separate.error.size(); ++g) CHECK(ev.lambda.error[g] == doctest::Approx(separate.error[g]).epsilon(1e-9));
    CHECK(ev.lambda.best == separate.best);
    CHECK(ev.classification.count("prop1") == 1);
}
