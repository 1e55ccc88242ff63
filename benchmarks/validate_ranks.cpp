// The validation of the rank choice (docs/MODEL.md, "Ranks"): cohorts whose truth is known and
// whose recipes the rule was not tuned on. For each, the energy rule and cross-validation: the
// ranks, each person's estimated apathy shape's error over its neutral's distance from the true
// apathy (mean over persons), and the held-out classification (leave one person out) by prop1's
// nearest centroid and by the star rule. Prints the table as markdown.
//
// Run: ICT_FACEKIT_DIR=../shared/ict-facekit build/benchmarks/apathy_validate_ranks
// (without the kit only the built-in and planted cohorts run).
#include "apathy/experiments.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/planted.hpp"
#include "apathy/rank_selection.hpp"
#include "sources.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {
using namespace apathy;

struct Cohort {
    std::string name;
    FactoredDataset factored;  // noise-free ICT cohorts
    Dataset dense;             // noisy and planted ones
    std::function<Eigen::VectorXd(int)> true_apathy;
    bool is_factored() const { return dense.shapes.size() == 0; }
    const Dataset& labels() const { return is_factored() ? factored.labels : dense; }
};

struct Outcome {
    int person_rank = 0, expression_rank = 0;
    double apathy_ratio = 0, prop1 = 0, star = 0, seconds = 0;
};

Outcome measure(const Cohort& c, bool cross_validate) {
    const auto start = std::chrono::steady_clock::now();
    TrainOptions options;
    if (cross_validate) {
        const RankSelection chosen = c.is_factored() ? cross_validate_ranks(c.factored, options) : cross_validate_ranks(c.dense, options);
        options.ranks.person_rank = chosen.person_rank;
        options.ranks.expression_rank = chosen.expression_rank;
    }
    const Model model = c.is_factored() ? train_model(c.factored, options) : train_model(c.dense, options);
    Outcome out;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.person_rank = model.person_rank();
    out.expression_rank = model.expression_rank();
    const int P = model.person_count();
    for (int p = 0; p < P; ++p) {
        const Eigen::VectorXd truth = c.true_apathy(p);
        const Eigen::VectorXd neutral = c.is_factored() ? c.factored.shape(p, 0) : Eigen::VectorXd(c.dense.shape(p, 0));
        out.apathy_ratio +=
            (model.synthesize(model.person_coefficients(p), model.star.apathy) - truth).norm() / (neutral - truth).norm() / P;
    }
    EvaluationOptions evaluation;
    evaluation.transfer = false;
    evaluation.train = options;
    const Evaluation ev = c.is_factored() ? evaluate(c.factored, evaluation) : evaluate(c.dense, evaluation);
    out.prop1 = ev.classification.at("prop1").accuracy;
    out.star = ev.classification.at("apathy_angular").accuracy;
    return out;
}

Dataset with_noise(const FactoredDataset& data, double sd_mm, uint64_t seed) {
    Dataset dense = data.dense();
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0, sd_mm);
    for (Eigen::Index i = 0; i < dense.shapes.size(); ++i) dense.shapes.data()[i] += normal(rng);
    return dense;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace

int main() {
    std::vector<Cohort> cohorts;
    {
        auto builtin = std::make_shared<IctCohort>(builtin_cohort());
        cohorts.push_back(
            {"built-in (head, 24,591 vertices), 100 persons", builtin->data, {}, [builtin](int p) { return builtin->apathy_shape(p); }});
    }
    {
        PlantedSpec spec;
        spec.persons = 30;
        spec.grid = 10;
        spec.person_dims = 4;
        spec.noise = 0.05;
        auto planted = std::make_shared<PlantedDataset>(make_planted_dataset(spec));
        cohorts.push_back(
            {"planted (ranks 5 x 7), 30 persons, noise 0.05", {}, planted->data, [planted](int p) { return planted->apathy_shape(p); }});
    }
    const char* kit = std::getenv("ICT_FACEKIT_DIR");
    if (kit) {
        struct Recipe {
            const char* file;  // under benchmarks/recipes, or "" for the default
            int persons;
            double noise;
            uint64_t seed;
        };
        const Recipe recipes[] = {{"", 100, 0, 7},
                                  {"validation-expressive.json", 60, 0.05, 11},
                                  {"validation-subtle.json", 40, 0.02, 12},
                                  {"validation-alternate.json", 80, 0, 13},
                                  {"", 20, 0.1, 14}};
        for (const Recipe& r : recipes) {
            IctImportOptions options;
            options.persons = r.persons;
            options.seed = r.seed;
            if (*r.file) {
                const std::string path = std::string(APATHY_SOURCE_DIR) + "/benchmarks/recipes/" + r.file;
                options.recipe = parse_recipe(read_text(path), path);
            }
            auto cohort = std::make_shared<IctCohort>(import_ict(kit, options));
            char name[200];
            std::snprintf(name, sizeof name, "ICT face (9,409 vertices), %s, %d persons, noise %g mm, seed %llu",
                          options.recipe.name.c_str(), r.persons, r.noise, static_cast<unsigned long long>(r.seed));
            Cohort c{name, {}, {}, [cohort](int p) { return cohort->apathy_shape(p); }};
            if (r.noise > 0)
                c.dense = with_noise(cohort->data, r.noise, r.seed);
            else
                c.factored = cohort->data;
            cohorts.push_back(std::move(c));
        }
    } else {
        std::fprintf(stderr, "ICT_FACEKIT_DIR is not set: only the built-in and planted cohorts\n");
    }
    std::printf("| cohort | rule | L2 x L3 | apathy error / neutral distance | prop1 | star rule | seconds |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- |\n");
    for (const Cohort& c : cohorts)
        for (const bool cv : {false, true}) {
            const Outcome o = measure(c, cv);
            std::printf("| %s | %s | %d x %d | %.3f | %.3f | %.3f | %.1f |\n", cv ? "" : c.name.c_str(), cv ? "cv" : "energy",
                        o.person_rank, o.expression_rank, o.apathy_ratio, o.prop1, o.star, o.seconds);
            std::fflush(stdout);
        }
    return 0;
}
