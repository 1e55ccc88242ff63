// The validation of the rank rule (docs/MODEL.md, "Validating the rank choice"): cohorts whose
// truth is known and whose recipes the rule was not tuned on. For each, at the rule's ranks and
// at every pair of a grid of forced ranks: (A) each person's estimated apathy shape's error over
// its neutral's distance from the true apathy, and (N) each training person's synthesised neutral's
// error (against the noise-free neutral) over the same distance, both means over the persons.
// Prints one markdown table; the "best" columns are the grid's least of each measure.
//
// Run: ICT_FACEKIT_DIR=../shared/ict-facekit build/benchmarks/apathy_validate_ranks
// (without the kit only the built-in and planted cohorts run).
#include "apathy/ict_import.hpp"
#include "apathy/planted.hpp"
#include "apathy/rank_selection.hpp"
#include "sources.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {
using namespace apathy;

struct Cohort {
    std::string name;
    FactoredDataset factored;  // noise-free ICT cohorts (and the truth of noisy ones)
    Dataset dense;             // noisy and planted ones
    std::function<Eigen::VectorXd(int)> true_apathy, true_neutral;
    bool is_factored() const { return dense.shapes.size() == 0; }
    const Dataset& labels() const { return is_factored() ? factored.labels : dense; }
};

struct Truth {
    double apathy = 0, neutral = 0;  // (A) and (N)
};

Model train(const Cohort& c, int L2, int L3) {
    TrainOptions options;
    options.ranks.person_rank = L2;
    options.ranks.expression_rank = L3;
    return c.is_factored() ? train_model(c.factored, options) : train_model(c.dense, options);
}

// Over 25 persons evenly spread (all of a smaller cohort): the grid trains a hundred models.
Truth measure(const Cohort& c, const Model& model) {
    Truth out;
    const int count = std::min(25, model.person_count()), neutral = model.neutral_index();
    if (!model.star().available || neutral < 0) return {std::nan(""), std::nan("")};
    const double P = count;
    for (int i = 0; i < count; ++i) {
        const int p = i * model.person_count() / count;
        const Eigen::VectorXd truth = c.true_apathy(p), neutral_shape = c.true_neutral(p);
        const double distance = (neutral_shape - truth).norm();
        const Eigen::VectorXd u2 = model.person_coefficients(p);
        out.apathy += (model.synthesize(u2, model.star().apathy) - truth).norm() / distance / P;
        out.neutral += (model.synthesize(u2, model.expression_coefficients(neutral)) - neutral_shape).norm() / distance / P;
    }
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

Cohort ict_cohort(std::shared_ptr<IctCohort> cohort, const std::string& name, double noise, uint64_t seed) {
    Cohort c{name, {}, {}, [cohort](int p) { return cohort->apathy_shape(p); }, [cohort](int p) { return cohort->data.shape(p, 0); }};
    if (noise > 0)
        c.dense = with_noise(cohort->data, noise, seed);
    else
        c.factored = cohort->data;
    return c;
}

std::vector<Cohort> cohorts() {
    std::vector<Cohort> out;
    for (const auto& [persons, seed] : {std::pair<int, uint64_t>{100, 1}, {40, 5}}) {
        auto builtin = std::make_shared<IctCohort>(builtin_cohort(persons, seed));
        char name[160];
        std::snprintf(name, sizeof name, "built-in (head, 24,591 vertices), %d persons, seed %llu", persons,
                      static_cast<unsigned long long>(seed));
        out.push_back(ict_cohort(builtin, name, 0, seed));
    }
    {
        PlantedSpec spec;
        spec.persons = 30;
        spec.grid = 10;
        spec.person_dims = 4;
        spec.noise = 0.05;
        auto planted = std::make_shared<PlantedDataset>(make_planted_dataset(spec));
        out.push_back({"planted (ranks 5 x 7), 30 persons, noise 0.05",
                       {},
                       planted->data,
                       [planted](int p) { return planted->apathy_shape(p); },
                       [planted](int p) {
                           return planted->shape(planted->person_factors.row(p).transpose(),
                                                 planted->expression_factors.row(0).transpose());
                       }});
    }
    const char* kit = std::getenv("ICT_FACEKIT_DIR");
    if (!kit) {
        std::fprintf(stderr, "ICT_FACEKIT_DIR is not set: only the built-in and planted cohorts\n");
        return out;
    }
    struct Recipe {
        const char* file;  // under benchmarks/recipes, or "" for the default
        int persons;
        double noise;
        uint64_t seed;
    };
    const Recipe recipes[] = {{"", 100, 0, 7},
                              {"validation-expressive.json", 60, 0.05, 11},
                              {"validation-subtle.json", 40, 0.02, 12},
                              {"validation-alternate.json", 100, 0, 13},
                              {"", 20, 0.1, 14},
                              {"", 40, 0.05, 15}};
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
        std::snprintf(name, sizeof name, "ICT face (9,409 vertices), %s, %d persons, noise %g mm, seed %llu", options.recipe.name.c_str(),
                      r.persons, r.noise, static_cast<unsigned long long>(r.seed));
        out.push_back(ict_cohort(cohort, name, r.noise, r.seed));
    }
    return out;
}

}  // namespace

int main() {
    std::printf(
        "| cohort | rule's L2 x L3 | (A) apathy | (N) neutral | grid's best (A) | (N) there | rule's (A) over the best | rule's s |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (const Cohort& c : cohorts()) {
        const auto start = std::chrono::steady_clock::now();
        const RankSelection chosen = c.is_factored() ? cross_validate_ranks(c.factored, {}) : cross_validate_ranks(c.dense, {});
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const Truth at_rule = measure(c, train(c, chosen.person_rank, chosen.expression_rank));
        const int P = c.labels().person_count(), E = c.labels().expression_count();
        double best_apathy = std::numeric_limits<double>::infinity(), neutral_there = 0;
        int a2 = 0, a3 = 0;
        for (int L2 : {10, 15, 19, 20, 25, 30, 40, 50, 60, 99})
            for (int L3 = 5; L3 <= std::min(12, E - 2); ++L3) {
                if (L2 > P - 1) continue;
                const Truth t = measure(c, train(c, L2, L3));
                if (t.apathy < best_apathy) best_apathy = t.apathy, neutral_there = t.neutral, a2 = L2, a3 = L3;
            }
        std::printf("| %s | %d x %d | %.3f | %.3f | %.3f (%d x %d) | %.3f | %.3f | %.2f |\n", c.name.c_str(), chosen.person_rank,
                    chosen.expression_rank, at_rule.apathy, at_rule.neutral, best_apathy, a2, a3, neutral_there,
                    at_rule.apathy / best_apathy, seconds);
        std::fflush(stdout);
    }
    return 0;
}
