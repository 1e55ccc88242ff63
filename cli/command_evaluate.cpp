// `apathy evaluate`: the paper's experiments in one run (transfer errors, classification,
// lambda cross-validation, the expression space), written as report.json (every number),
// report.md (tables) and figures (SVG and PNG). Progress goes to stderr; Ctrl-C stops between
// folds and writes nothing.
#include "commands.hpp"
#include "exit_codes.hpp"
#include "progress.hpp"
#include "reproduction.hpp"

#include "apathy/values.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/experiments.hpp"
#include "apathy/figures.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/rank_selection.hpp"
#include "apathy/scan_difficulty.hpp"
#include "sources.hpp"

#include <nlohmann/json.hpp>

#include <omp.h>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>

namespace apathy::cli {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int) { g_interrupted = true; }

nlohmann::json summary_json(const ErrorSummary& s) {
    return {{"mean", s.mean}, {"median", s.median}, {"p90", s.p90}, {"n", s.values.size()}};
}

const std::set<std::string> kExperiments = {"transfer", "classify", "lambda", "space"};

std::set<std::string> parse_experiments(const std::string& list_text) {
    std::set<std::string> chosen;
    for (std::stringstream list(list_text); list.good();) {
        std::string name;
        std::getline(list, name, ',');
        if (!kExperiments.count(name))
            throw InputError("--experiments: unknown experiment '" + name + "' (transfer, classify, lambda, space)");
        chosen.insert(name);
    }
    return chosen;
}

// The trained full model's expression space: ranks, spectra, the star and the coordinates.
nlohmann::json space_json(const Model& m) {
    nlohmann::json space;
    space["person_rank"] = m.person_rank();
    space["expression_rank"] = m.expression_rank();
    space["person_spectrum"] = values_of(m.hosvd().person_spectrum);
    space["expression_spectrum"] = values_of(m.hosvd().expression_spectrum);
    space["kept_energy_fraction"] = m.hosvd().total_energy > 0 ? m.hosvd().kept_energy() / m.hosvd().total_energy : 1.0;
    for (int j = 0; j < m.expression_count(); ++j)
        space["expressions"].push_back({{"name", m.expressions[static_cast<size_t>(j)].name()},
                                        {"emotion", m.expressions[static_cast<size_t>(j)].emotion},
                                        {"level", m.expressions[static_cast<size_t>(j)].level},
                                        {"coordinates", values_of(m.expression_coefficients(j))}});
    space["star_available"] = m.star().available;
    if (m.star().available) {
        space["apathy"] = values_of(m.star().apathy);
        space["star_residual"] = m.star().residual;
        for (const EmotionLine& line : m.star().lines)
            space["lines"].push_back({{"emotion", line.emotion},
                                      {"direction", values_of(line.direction)},
                                      {"levels", line.levels},
                                      {"positions", line.positions},
                                      {"residual", line.residual}});
        if (m.neutral_index() >= 0)
            space["neutral_distance_to_apathy"] = (m.expression_coefficients(m.neutral_index()) - m.star().apathy).norm();
    }
    return space;
}

std::string space_markdown(const Model& m) {
    std::ostringstream md;
    char line[256];
    md << "## Expression space (the model trained on all the data)\n\n";
    std::snprintf(line, sizeof line, "Ranks: L2 = %d persons, L3 = %d expressions; the truncated model keeps %.2f%% of the energy.\n\n",
                  m.person_rank(), m.expression_rank(),
                  100 * (m.hosvd().total_energy > 0 ? m.hosvd().kept_energy() / m.hosvd().total_energy : 1.0));
    md << line;
    if (!m.star().available) {
        md << "No emotion has two or more levels, so the star-shape features (lines, apathy) are unavailable.\n\n";
        return md.str();
    }
    md << "| emotion line | RMS residual | last level position |\n| --- | --- | --- |\n";
    for (const EmotionLine& l : m.star().lines) {
        std::snprintf(line, sizeof line, "| %s | %.4g | %.4g |\n", l.emotion.c_str(), l.residual,
                      l.positions.empty() ? 0.0 : l.positions.back());
        md << line;
    }
    std::snprintf(line, sizeof line, "\nStar residual (all points) %.4g.", m.star().residual);
    md << line;
    if (m.neutral_index() >= 0) {
        std::snprintf(line, sizeof line, " Neutral lies %.4g from the point of apathy.",
                      (m.expression_coefficients(m.neutral_index()) - m.star().apathy).norm());
        md << line;
    }
    md << "\n\n";
    return md.str();
}

// How the evaluated models' ranks were chosen: the rule, the pair, why, and (cv) every score.
nlohmann::json ranks_json(const RankReason& reason, int person_rank, int expression_rank) {
    nlohmann::json scores = nlohmann::json::array();
    for (const RankScore& s : reason.scores) {
        nlohmann::json score = {{"person_rank", s.person_rank}, {"expression_rank", s.expression_rank}};
        for (const auto& [name, value] : named_figures(s)) score[name] = value;
        scores.push_back(score);
    }
    return {{"rule", reason.rule},
            {"person_rank", person_rank},
            {"expression_rank", expression_rank},
            {"why", reason.summary},
            {"scores", scores}};
}

std::string ranks_markdown(const RankReason& reason, int person_rank, int expression_rank) {
    std::ostringstream md;
    char line[512];
    std::snprintf(line, sizeof line, "## Ranks\n\nL2 = %d, L3 = %d, chosen by %s: %s.\n\n", person_rank, expression_rank,
                  reason.rule.c_str(), reason.summary.c_str());
    md << line;
    if (reason.scores.empty()) return md.str();
    md << "The star's score for each L3 at the chosen L2 ((s) every held-out level predicted by the star of the fold without "
          "it, and the point of apathy's spread over leave-one-person-out folds, both over the levels' distance from neutral):\n\n"
          "| L3 | (s) star | apathy spread | score |\n| --- | --- | --- | --- |\n";
    for (const RankScore& s : reason.scores) {
        if (s.score == 0) continue;
        std::snprintf(line, sizeof line, "| %d | %.4f | %.4f | %.4f%s |\n", s.expression_rank, s.star_transfer, s.apathy_spread, s.score,
                      s.expression_rank == expression_rank ? " (chosen)" : "");
        md << line;
    }
    md << "\nThe worst training person's reconstruction error at each L2 (RMS over its shapes, over its own expression "
          "variation):\n\n| L2 | worst person |\n| --- | --- |\n";
    for (const RankScore& s : reason.scores) {
        if (s.score != 0 || (s.person_rank > 40 && s.person_rank % 10 != 0 && s.person_rank != person_rank)) continue;
        std::snprintf(line, sizeof line, "| %d | %.4f%s |\n", s.person_rank, s.person_residual,
                      s.person_rank == person_rank ? " (chosen)" : "");
        md << line;
    }
    md << "\n![rank curves](fig_ranks.svg)\n\n";
    return md.str();
}

std::string markdown(const Evaluation& ev, const std::string& source, double seconds) {
    std::ostringstream md;
    char line[256];
    md << "# apathy evaluation\n\nData: `" << source << "`. ";
    std::snprintf(line, sizeof line, "Run time: %.1f s.\n\n", seconds);
    md << line;
    if (!ev.transfer.empty()) {
        md << "## Transfer errors (Eq. 7, relative to the mean-corrected shape)\n\n"
              "(a) fit, (b) person transfer: true person with the estimated expression (leave one expression out), "
              "(c) expression transfer: estimated person with the true expression (leave one person out).\n\n"
              "| model | (a) fit mean | (b) person mean | (b) median | (c) expression mean | (c) median | (c) p90 |\n"
              "| --- | --- | --- | --- | --- | --- | --- |\n";
        for (const auto& [model, t] : ev.transfer) {
            std::snprintf(line, sizeof line, "| %s | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f |\n", model.c_str(), t.fit.mean,
                          t.person_transfer.mean, t.person_transfer.median, t.expression_transfer.mean, t.expression_transfer.median,
                          t.expression_transfer.p90);
            md << line;
        }
        md << "\n![Fig. 5](fig5_errors.svg)\n\n";
    }
    if (!ev.lambda.grid.empty()) {
        md << "## Lambdas by leave-one-person-out cross-validation\n\n| lambda | expression-transfer error |\n| --- | --- |\n";
        for (size_t g = 0; g < ev.lambda.grid.size(); ++g) {
            std::snprintf(line, sizeof line, "| %g | %.4f |\n", ev.lambda.grid[g], ev.lambda.error[g]);
            md << line;
        }
        std::snprintf(line, sizeof line, "\nChosen: %g (%d folds). `apathy train --lambdas cv` uses the same procedure.\n\n",
                      ev.lambda.best, ev.lambda.folds);
        md << line << "![lambda curve](fig_lambda.svg)\n\n";
    }
    if (!ev.classification.empty()) {
        md << "## Expression classification of held-out persons (leave one person out)\n\n| rule | accuracy |\n| --- | --- |\n";
        for (const auto& [rule, c] : ev.classification) {
            std::snprintf(line, sizeof line, "| %s | %.3f |\n", rule.c_str(), c.accuracy);
            md << line;
        }
        for (const auto& [rule, c] : ev.classification) {
            md << "\n### Confusion: " << rule << " (rows true, columns predicted)\n\n|  |";
            for (const auto& l : c.labels) md << " " << l << " |";
            md << "\n|---|";
            for (size_t i = 0; i < c.labels.size(); ++i) md << "---|";
            md << "\n";
            for (size_t i = 0; i < c.labels.size(); ++i) {
                md << "| " << c.labels[i] << " |";
                for (int n : c.confusion[i]) md << " " << n << " |";
                md << "\n";
            }
        }
        md << "\n![confusion matrices](fig_confusion.svg)\n";
    }
    return md.str();
}

// Every file a report of these experiments consists of.
std::vector<std::string> report_files(const std::string& folder, const std::set<std::string>& chosen, bool cross_validated_ranks) {
    std::vector<std::string> stems;
    if (chosen.count("space")) stems = {"fig1_expression_space", "fig_mode_spectra"};
    if (chosen.count("transfer")) stems.push_back("fig5_errors");
    if (chosen.count("classify")) stems.push_back("fig_confusion");
    if (chosen.count("lambda")) stems.push_back("fig_lambda");
    if (cross_validated_ranks) stems.push_back("fig_ranks");
    std::vector<std::string> files = {folder + "/report.json", folder + "/report.md"};
    for (const std::string& stem : stems) {
        files.push_back(folder + "/" + stem + ".svg");
        files.push_back(folder + "/" + stem + ".png");
    }
    return files;
}

struct EvaluateOptions {
    std::string data, out, experiments = "transfer,classify,lambda,space";
    int jobs = 0;
    RankOption ranks;
    std::string difficulty;
    bool force = false;
};

// What is evaluated: the built-in real face stays factored (its 1.5 GB of shapes are never formed)
// unless noise or holes need every scan formed; a dataset folder is read whole.
struct EvaluatedData {
    FactoredDataset builtin;
    Dataset dense;
    bool factored = false;
    const Dataset& labels() const { return factored ? builtin.labels : dense; }
    int vertex_count() const { return factored ? builtin.vertex_count() : dense.vertex_count(); }
    Eigen::VectorXd shape(int person, int expression) const {
        return factored ? builtin.shape(person, expression) : Eigen::VectorXd(dense.shape(person, expression));
    }
};

EvaluatedData evaluated_data(const EvaluateOptions& o, const ScanDifficulty& difficulty) {
    EvaluatedData d;
    d.factored = o.data == "builtin" && !difficulty.dense_knobs();
    if (o.data != "builtin") {
        d.dense = load_data(o.data);
        return d;
    }
    IctImportOptions cohort_options = builtin_cohort_options();
    cohort_options.difficulty = difficulty;
    d.builtin = draw_face_cohort(builtin_face(), cohort_options).data;
    if (!d.factored) {  // noise and holes: every scan formed, the holes imputed
        d.dense = scanned_shapes(d.builtin, difficulty, cohort_options.seed);
        d.builtin = FactoredDataset{};
    }
    return d;
}

// The experiments, then the model on all the data at the ranks they chose (or were given); an
// interrupt (Ctrl+C) ends the folds and is reported as such.
std::pair<Evaluation, Model> evaluate_and_train(const EvaluatedData& d, const EvaluationOptions& options, bool recorded_ranks) {
    Evaluation ev;
    std::optional<Model> full;
    try {
        if (options.transfer || options.classify || options.lambda || options.ranks)
            ev = d.factored ? evaluate(d.builtin, options) : evaluate(d.dense, options);
        TrainOptions final_options = options.train;
        if (ev.ranks)
            final_options.ranks.person_rank = ev.ranks->person_rank, final_options.ranks.expression_rank = ev.ranks->expression_rank;
        full = d.factored ? train_model(d.builtin, final_options) : train_model(d.dense, final_options);
        if (ev.ranks)
            full->rank_reason = ev.ranks->reason;
        else if (recorded_ranks)
            full->rank_reason = builtin_rank_reason();
    } catch (const Error& e) {
        finish_progress();
        if (g_interrupted) throw Interrupted();
        throw;
    }
    finish_progress();
    if (g_interrupted) throw Interrupted();
    return {std::move(ev), std::move(*full)};
}

nlohmann::json report_json(const EvaluateOptions& o, const ScanDifficulty& difficulty, const EvaluatedData& d, const Evaluation& ev,
                           const EvaluationOptions& options, const Model& full, bool space, double seconds) {
    nlohmann::json report;
    report["data"] = o.data;
    report["scan_difficulty"] = describe_scan_difficulty(difficulty);
    report["persons"] = d.labels().person_count();
    report["expressions"] = d.labels().expression_count();
    report["vertices"] = d.vertex_count();
    report["seconds"] = seconds;
    report["threads"] = omp_get_max_threads();
    for (const auto& [model, t] : ev.transfer)
        report["transfer"][model] = {{"fit", summary_json(t.fit)},
                                     {"person_transfer", summary_json(t.person_transfer)},
                                     {"expression_transfer", summary_json(t.expression_transfer)}};
    for (const auto& [rule, c] : ev.classification)
        report["classification"][rule] = {{"accuracy", c.accuracy}, {"labels", c.labels}, {"confusion", c.confusion}};
    if (options.lambda)
        report["lambda"] = {
            {"grid", ev.lambda.grid}, {"expression_transfer_error", ev.lambda.error}, {"best", ev.lambda.best}, {"folds", ev.lambda.folds}};
    if (space) report["space"] = space_json(full);
    report["ranks"] = ranks_json(full.rank_reason, full.person_rank(), full.expression_rank());
    return report;
}

// The report's figures as SVG and PNG in `folder`: their stems.
std::vector<std::string> write_figures(const std::string& folder, const Evaluation& ev, const Model& full, bool space, bool lambda,
                                       Existing existing) {
    std::vector<std::string> figures;
    auto figure = [&](const Figure& f, const std::string& stem) {
        f.write(folder + stem, existing);
        figures.push_back(stem);
    };
    if (space) {
        figure(expression_space_figure(full), "fig1_expression_space");
        figure(mode_spectra_figure(full), "fig_mode_spectra");
    }
    if (!ev.transfer.empty()) figure(error_distributions_figure(ev.transfer), "fig5_errors");
    if (!ev.classification.empty()) figure(confusion_figure(ev.classification), "fig_confusion");
    if (lambda) figure(lambda_curve_figure(ev.lambda), "fig_lambda");
    if (ev.ranks) figure(rank_curves_figure(*ev.ranks), "fig_ranks");
    return figures;
}

int run_evaluate(const EvaluateOptions& o) {
    const std::set<std::string> chosen = parse_experiments(o.experiments);
    const bool space = chosen.count("space") > 0;
    EvaluationOptions options;
    // The models evaluated are those `apathy train` makes: ranks by cross-validation unless
    // given (the built-in cohort: its recorded cross-validated ranks, unless --ranks says).
    const ScanDifficulty difficulty = parse_scan_difficulty(o.difficulty);
    if (difficulty.any() && o.data != "builtin")
        throw InputError("--scan-difficulty applies to --data builtin (apathy import ict --scan-difficulty writes a dataset folder)");
    // A cohort with scan difficulty is not the one the recorded ranks were chosen on: the
    // rule chooses its ranks, as `apathy train` would.
    const bool recorded_ranks = o.data == "builtin" && !difficulty.any() && o.ranks.text.empty();
    options.ranks = apply_rank_option(o.ranks, options.train.ranks) && !recorded_ranks;
    const Existing existing = existing_policy(o.force);
    refuse_existing(report_files(o.out, chosen, options.ranks), existing);  // before the folds
    if (o.jobs < 0) throw InputError("--jobs must be 1 or more");
    if (o.jobs > 0) omp_set_num_threads(o.jobs);
    options.transfer = chosen.count("transfer") > 0;
    options.classify = chosen.count("classify") > 0;
    options.lambda = chosen.count("lambda") > 0;
    const EvaluatedData data = evaluated_data(o, difficulty);
    if (recorded_ranks) options.train = builtin_train_options(options.train);  // as it trains everywhere else
    std::signal(SIGINT, on_interrupt);
    options.cancel = &g_interrupted;
    const auto start = std::chrono::steady_clock::now();
    options.progress = progress_reporter(true);
    const auto [ev, full] = evaluate_and_train(data, options, recorded_ranks);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json report = report_json(o, difficulty, data, ev, options, full, space, seconds);
    // The model keeps the data's order of persons and expressions (both sorted on reading).
    const Dataset& labels = data.labels();
    const Model& model = full;
    const ShapeOf shape_of = [&](int person, int expression) -> Eigen::VectorXd {
        if (model.persons[static_cast<size_t>(person)] != labels.persons[static_cast<size_t>(person)] ||
            model.expressions[static_cast<size_t>(expression)].name() != labels.expressions[static_cast<size_t>(expression)].name())
            throw Error("evaluate: the model's persons or expressions are not in the data's order");
        return data.shape(person, expression);
    };
    const std::vector<Claim> claims = reproduction_claims(ev, full, shape_of);
    report["reproduction"] = reproduction_json(claims);

    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) throw InputError(o.out, "cannot create folder: " + ec.message());
    const std::string folder = o.out + "/";
    report["figures"] = write_figures(folder, ev, full, space, options.lambda, existing);
    std::string md =
        markdown(ev, o.data + (difficulty.any() ? " with scan difficulty " + describe_scan_difficulty(difficulty) : ""), seconds) + "\n" +
        ranks_markdown(full.rank_reason, full.person_rank(), full.expression_rank());
    md += "\n" + reproduction_markdown(claims);
    if (space) md += "\n" + space_markdown(full) + "![Fig. 1](fig1_expression_space.svg)\n\n![mode spectra](fig_mode_spectra.svg)\n";
    write_file_atomically(folder + "report.json", report.dump(2) + "\n", existing);
    write_file_atomically(folder + "report.md", md, existing);
    std::cout << md;
    return 0;
}

}  // namespace

void register_evaluate(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand(
        "evaluate", "The paper's experiments: transfer errors (Fig. 5), classification (Sec. VII), lambdas, the expression space (Fig. 1)");
    auto o = std::make_shared<EvaluateOptions>();
    cmd->add_option("--data", o->data, "Dataset folder or 'builtin'")->required();
    cmd->add_option("--scan-difficulty", o->difficulty,
                    "With --data builtin: the built-in cohort with the difficulty of real scans: none, mild, strong, or "
                    "style=S,asymmetry=A,levels=L,drift=MM,noise=MM,holes=SHARE (docs/COHORT.md)");
    cmd->add_option("--out", o->out, "Report folder (report.json, report.md, figures as SVG and PNG)")->required();
    cmd->add_option("--experiments", o->experiments, "Comma-separated: transfer, classify, lambda, space (default all)");
    cmd->add_option("--jobs", o->jobs, "Threads to use (default: every core)");
    add_rank_option(cmd, o->ranks);
    add_force_flag(cmd, o->force);
    cmd->callback([&run, o] { run = [o] { return run_evaluate(*o); }; });
}

}  // namespace apathy::cli
