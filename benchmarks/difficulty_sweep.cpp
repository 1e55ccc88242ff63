// The mechanism behind the reproduction table (docs/REPRODUCTION.md): the built-in cohort with
// its factored scan-difficulty knobs (style, asymmetry, levels, drift) turned from 0 to twice the
// "strong" preset, together and one at a time, evaluated at two fixed rank pairs (the built-in's
// recorded 38 x 9 and a larger 65 x 10, so that the knobs' effect is not mixed with the rank
// rule's choice), and the paper's two gaps read off: Sec. VII's classification (baseline
// against the proposed models) and Fig. 5(c)'s expression transfer.
//
// Run: build/benchmarks/apathy_difficulty_sweep [--save DIR]   (DIR/difficulty_sweep.svg and .png)
//      build/benchmarks/apathy_difficulty_sweep --noise yes      (scanner noise alone, 0.05-0.6 mm, at 38 x 9)
// Holes are left out: they need every shape formed and imputed (many minutes a cohort).
#include "apathy/experiments.hpp"
#include "apathy/figures.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/plot.hpp"
#include "sources.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace {
using namespace apathy;

struct Setting {
    std::string name;
    double scale;  // of the strong preset's factored knobs
    ScanDifficulty difficulty;
};

struct Outcome {
    double baseline = 0, prop1 = 0, prop2 = 0, star = 0;  // classification accuracy
    double baseline_transfer = 0, prop1_transfer = 0;     // expression transfer, median
};

Outcome evaluate_at(const ScanDifficulty& difficulty, int person_rank, int expression_rank) {
    IctImportOptions cohort_options = builtin_cohort_options();
    cohort_options.difficulty = difficulty;
    const FactoredDataset data = draw_face_cohort(builtin_face(), cohort_options).data;
    EvaluationOptions options;
    options.train.ranks.person_rank = person_rank;
    options.train.ranks.expression_rank = expression_rank;
    options.transfer = options.classify = true;
    // Noise (or holes) needs every scan formed: the dense evaluation.
    const Evaluation ev =
        difficulty.dense_knobs() ? evaluate(scanned_shapes(data, difficulty, cohort_options.seed), options) : evaluate(data, options);
    Outcome o;
    o.baseline = ev.classification.at("baseline").accuracy;
    o.prop1 = ev.classification.at("prop1").accuracy;
    o.prop2 = ev.classification.at("prop2").accuracy;
    o.star = ev.classification.at("apathy_angular").accuracy;
    o.baseline_transfer = ev.transfer.at("baseline").expression_transfer.median;
    o.prop1_transfer = ev.transfer.at("prop1").expression_transfer.median;
    return o;
}

ScanDifficulty scaled(double t) {
    const ScanDifficulty strong = parse_scan_difficulty("strong");
    ScanDifficulty d;
    d.style = t * strong.style, d.asymmetry = t * strong.asymmetry, d.levels = t * strong.levels, d.drift_mm = t * strong.drift_mm;
    return d;
}

// Scanner noise alone, at the recorded ranks (each cohort formed densely: minutes).
int noise_sweep() {
    std::printf(
        "| knobs | ranks | baseline | prop1 | prop2 | star rule | (c) baseline median | (c) prop1 median |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (double mm : {0.05, 0.1, 0.3, 0.6}) {
        ScanDifficulty d;
        d.noise_mm = mm;
        const Outcome o = evaluate_at(d, 38, 9);
        std::printf("| noise alone (%s) | 38 x 9 | %.3f | %.3f | %.3f | %.3f | %.4f | %.4f |\n", describe_scan_difficulty(d).c_str(),
                    o.baseline, o.prop1, o.prop2, o.star, o.baseline_transfer, o.prop1_transfer);
        std::fflush(stdout);
    }
    return 0;
}

// Accuracy against the knobs' scale, one panel per rank pair, to SAVE/difficulty_sweep.svg and .png.
void sweep_figure(const std::vector<Setting>& path, const std::vector<std::vector<Outcome>>& along,
                  const std::vector<std::pair<int, int>>& ranks, const std::string& save) {
    Figure f(1100, 430);
    for (size_t r = 0; r < ranks.size(); ++r) {
        Axes axes{70.0 + 540.0 * static_cast<double>(r), 50, 440, 300, -0.05, 2.05, 0, 1.02};
        axes.draw(
            f,
            "classification of held-out persons at L2 x L3 = " + std::to_string(ranks[r].first) + " x " + std::to_string(ranks[r].second),
            "style, asymmetry, levels and drift: times the strong preset", "accuracy");
        const struct {
            const char* name;
            double Outcome::*value;
            Colour colour;
        } curves[] = {{"baseline", &Outcome::baseline, {120, 120, 120, 255}},
                      {"prop1", &Outcome::prop1, {31, 119, 180, 255}},
                      {"prop2", &Outcome::prop2, {255, 127, 14, 255}},
                      {"star rule", &Outcome::star, apathy_colour()}};
        int row = 0;
        for (const auto& c : curves) {
            std::vector<double> xs, ys;
            for (size_t i = 0; i < path.size(); ++i) xs.push_back(axes.px(path[i].scale)), ys.push_back(axes.py(along[r][i].*c.value));
            f.polyline(xs, ys, c.colour, 2);
            for (size_t i = 0; i < xs.size(); ++i) f.circle(xs[i], ys[i], 3.5, c.colour);
            f.text(axes.left + 10 + 105.0 * row, axes.top + axes.height + 62, c.name, c.colour, 9);
            ++row;
        }
        f.line(axes.left, axes.py(1.0 / 7), axes.left + axes.width, axes.py(1.0 / 7), {160, 160, 160, 255}, 1, true);
        f.text(axes.left + axes.width - 4, axes.py(1.0 / 7) - 4, "chance 1/7", {120, 120, 120, 255}, 8, Anchor::end);
    }
    f.write(save + "/difficulty_sweep", Existing::replace);
}

}  // namespace

int main(int argc, char** argv) {
    std::string save;
    bool noise = false;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (std::string(argv[i]) == "--save") save = argv[i + 1];
        if (std::string(argv[i]) == "--noise") noise = std::string(argv[i + 1]) == "yes";
    }
    if (noise) return noise_sweep();
    const std::vector<std::pair<int, int>> ranks = {{38, 9}, {65, 10}};
    std::vector<Setting> path, alone;
    for (double t : {0.0, 0.25, 0.5, 1.0, 1.5, 2.0}) path.push_back({"all four x " + std::to_string(t).substr(0, 4), t, scaled(t)});
    const ScanDifficulty strong = parse_scan_difficulty("strong");
    for (const char* knob : {"style", "asymmetry", "levels", "drift"}) {
        ScanDifficulty d;
        if (std::string(knob) == "style") d.style = strong.style;
        if (std::string(knob) == "asymmetry") d.asymmetry = strong.asymmetry;
        if (std::string(knob) == "levels") d.levels = strong.levels;
        if (std::string(knob) == "drift") d.drift_mm = strong.drift_mm;
        alone.push_back({std::string(knob) + " alone (strong)", 1.0, d});
    }
    std::printf(
        "| knobs | ranks | baseline | prop1 | prop2 | star rule | (c) baseline median | (c) prop1 median |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    std::vector<std::vector<Outcome>> along(ranks.size());
    for (size_t r = 0; r < ranks.size(); ++r) {
        for (const std::vector<Setting>* settings : {&path, &alone})
            for (const Setting& s : *settings) {
                const Outcome o = evaluate_at(s.difficulty, ranks[r].first, ranks[r].second);
                if (settings == &path) along[r].push_back(o);
                std::printf("| %s (%s) | %d x %d | %.3f | %.3f | %.3f | %.3f | %.4f | %.4f |\n", s.name.c_str(),
                            describe_scan_difficulty(s.difficulty).c_str(), ranks[r].first, ranks[r].second, o.baseline, o.prop1, o.prop2,
                            o.star, o.baseline_transfer, o.prop1_transfer);
                std::fflush(stdout);
            }
    }
    if (save.empty()) return 0;
    sweep_figure(path, along, ranks, save);
    std::printf("wrote %s/difficulty_sweep.svg and .png\n", save.c_str());
    return 0;
}
