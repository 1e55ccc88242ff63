#include "apathy/experiments.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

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
    CHECK(noisy.error.back() >
          noisy.error[static_cast<size_t>(std::find(noisy.grid.begin(), noisy.grid.end(), noisy.best) - noisy.grid.begin())]);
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

namespace {
// The largest difference between two evaluations, figure by figure: each method's errors of each
// experiment ("prop1 expression_transfer") and the lambda curve.
std::map<std::string, double> differences(const Evaluation& a, const Evaluation& b) {
    std::map<std::string, double> out;
    REQUIRE(a.transfer.size() == b.transfer.size());
    for (const auto& [method, tb] : b.transfer) {
        const TransferErrors& ta = a.transfer.at(method);
        const std::pair<std::string, std::pair<const ErrorSummary*, const ErrorSummary*>> kinds[] = {
            {"fit", {&ta.fit, &tb.fit}},
            {"person_transfer", {&ta.person_transfer, &tb.person_transfer}},
            {"expression_transfer", {&ta.expression_transfer, &tb.expression_transfer}}};
        for (const auto& [kind, pair] : kinds) {
            REQUIRE(pair.first->values.size() == pair.second->values.size());
            REQUIRE(!pair.second->values.empty());
            double& worst = out[method + " " + kind];
            for (size_t i = 0; i < pair.second->values.size(); ++i)
                worst = std::max(worst, std::abs(pair.first->values[i] - pair.second->values[i]));
        }
    }
    REQUIRE(a.lambda.error.size() == b.lambda.error.size());
    for (size_t g = 0; g < b.lambda.error.size(); ++g)
        out["lambda"] = std::max(out["lambda"], std::abs(a.lambda.error[g] - b.lambda.error[g]));
    return out;
}

Dataset perturbed(Dataset data, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal(0, 1);
    const double size = data.shapes.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < data.shapes.size(); ++i) data.shapes.data()[i] += 1e-12 * size * normal(rng);
    return data;
}

// How far each of the direct path's figures moves when the data moves by 1e-12 of its size: the
// largest move over three such moves. One move alone is a noisy measure of a flat valley (the
// unregularised baseline's transfer errors, which follow a flat valley of Eq. 2): its draws spread
// over 17x, and an engine difference of 10.4x one draw was seen on a build without AVX-512.
std::map<std::string, double> conditioning(const Dataset& data, const EvaluationOptions& options, const Evaluation& direct) {
    EvaluationOptions direct_options = options;
    direct_options.engine = FoldEngine::direct;
    std::map<std::string, double> largest;
    for (const unsigned seed : {5u, 6u, 7u})
        for (const auto& [figure, move] : differences(evaluate(perturbed(data, seed), direct_options), direct))
            largest[figure] = std::max(largest[figure], move);
    return largest;
}

// The gram engine's evaluation equals the direct one's: every figure to 1e-8, or, where the figure
// itself is not defined that closely, to within 10x of how far the direct path's own figure moves
// when the data moves by 1e-12 of its size (the baseline's transfer errors move by some 1e-5).
// Classifications are identical.
void check_same_evaluation(const Evaluation& gram, const Evaluation& direct, const std::map<std::string, double>& conditioning) {
    const auto engines = differences(gram, direct);
    // (No structured bindings here: clang does not let doctest's message lambdas capture them.)
    for (const auto& entry : engines) {
        const std::string& figure = entry.first;
        const double difference = entry.second;
        const double tolerance = std::max(1e-8, 10 * conditioning.at(figure));
        MESSAGE(figure << ": engines differ by " << difference << ", the perturbed data by " << conditioning.at(figure));
        CHECK_MESSAGE(difference <= tolerance, figure << ": engines differ by " << difference);
        if (figure.rfind("prop", 0) == 0) CHECK_MESSAGE(tolerance < 1e-6, figure);  // the regularised fits are well defined
    }
    REQUIRE(gram.classification.size() == direct.classification.size());
    for (const auto& entry : direct.classification) {
        const std::string& rule = entry.first;
        CHECK_MESSAGE(gram.classification.at(rule).confusion == entry.second.confusion, rule);
        CHECK(gram.classification.at(rule).accuracy == entry.second.accuracy);
    }
    CHECK(gram.lambda.best == direct.lambda.best);
}
}  // namespace

TEST_CASE("folds in the span of the data (one Gram matrix, or streamed) give the evaluation of retraining on each fold's shapes") {
    // Noisy planted data, automatic and fixed ranks: every model (baseline, prop1, prop2) and every
    // experiment (fit, person and expression transfer, the four classification rules, lambdas).
    for (const bool fixed_ranks : {false, true}) {
        CAPTURE(fixed_ranks);
        EvaluationOptions options;
        options.lambda = true;
        options.lambda_folds = 4;
        if (fixed_ranks) options.train.ranks.person_rank = 4, options.train.ranks.expression_rank = 6;
        const Dataset data = planted(0.05);
        options.engine = FoldEngine::direct;
        const Evaluation direct = evaluate(data, options);
        const auto moves = conditioning(data, options, direct);
        for (const FoldEngine engine : {FoldEngine::gram, FoldEngine::streamed}) {
            CAPTURE(static_cast<int>(engine));
            options.engine = engine;
            check_same_evaluation(evaluate(data, options), direct, moves);
        }
        const LambdaCurve alone = cross_validate_lambdas(data, options.train, 4, {}, nullptr, FoldEngine::direct);
        for (size_t g = 0; g < alone.error.size(); ++g) CHECK(std::abs(alone.error[g] - direct.lambda.error[g]) < 1e-12);
        for (const FoldEngine engine : {FoldEngine::gram, FoldEngine::streamed}) {
            const LambdaCurve curve = cross_validate_lambdas(data, options.train, 4, {}, nullptr, engine);
            for (size_t g = 0; g < alone.error.size(); ++g)
                CHECK(std::abs(curve.error[g] - alone.error[g]) <= std::max(1e-8, 10 * moves.at("lambda")));
            CHECK(curve.best == alone.best);
        }
    }
}

TEST_CASE("folds of a factored real-face cohort from its coefficients give the evaluation of retraining on the formed shapes") {
    const IctCohort cohort = draw_face_cohort(builtin_face(), builtin_cohort_options(6, 3));
    EvaluationOptions options;
    options.lambda = true;
    options.lambda_folds = 3;
    options.train.ranks.expression_rank = 7;
    const Evaluation gram = evaluate(cohort.data, options);
    options.engine = FoldEngine::streamed;
    const Evaluation streamed = evaluate(cohort.data, options);
    options.engine = FoldEngine::direct;
    const Dataset dense = cohort.data.dense();
    const Evaluation direct = evaluate(dense, options);
    const auto moves = conditioning(dense, options, direct);
    check_same_evaluation(gram, direct, moves);
    check_same_evaluation(streamed, direct, moves);
}
