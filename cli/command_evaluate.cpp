// `apathy evaluate`: the paper's transfer and classification experiments in one run, written
// as report.json (every figure) and report.md (tables). Progress goes to stderr; Ctrl-C stops
// between folds and writes nothing.
#include "commands.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/experiments.hpp"
#include "apathy/sources.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace apathy::cli {
namespace {

std::atomic<bool> g_interrupted{false};

// Ctrl-C: the shell's convention, 128 + SIGINT.
struct Interrupted : Error {
    Interrupted() : Error("interrupted: nothing written") {}
    int exit_code() const override { return 130; }
};
extern "C" void on_interrupt(int) { g_interrupted = true; }

nlohmann::json summary_json(const ErrorSummary& s) { return {{"mean", s.mean}, {"median", s.median}, {"p90", s.p90}, {"n", s.values.size()}}; }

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
                          t.person_transfer.mean, t.person_transfer.median, t.expression_transfer.mean,
                          t.expression_transfer.median, t.expression_transfer.p90);
            md << line;
        }
        md << "\n";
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
    }
    return md.str();
}

}  // namespace

void register_evaluate(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("evaluate", "The paper's experiments: transfer errors (Fig. 5) and classification (Sec. VII)");
    struct Options {
        std::string data, out, experiments = "transfer,classify";
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--data", o->data, "Dataset folder or 'builtin'")->required();
    cmd->add_option("--out", o->out, "Report folder (report.json, report.md)")->required();
    cmd->add_option("--experiments", o->experiments, "Comma-separated: transfer, classify, lambda (default transfer,classify)");
    cmd->callback([&run, o] {
        run = [o] {
            EvaluationOptions options;
            options.transfer = o->experiments.find("transfer") != std::string::npos;
            options.classify = o->experiments.find("classify") != std::string::npos;
            for (std::stringstream list(o->experiments); list.good();) {
                std::string name;
                std::getline(list, name, ',');
                if (name != "transfer" && name != "classify" && name != "lambda")
                    throw InputError("--experiments: unknown experiment '" + name + "' (transfer, classify, lambda)");
            }
            const Dataset data = load_data(o->data);
            std::signal(SIGINT, on_interrupt);
            options.cancel = &g_interrupted;
            const auto start = std::chrono::steady_clock::now();
            options.progress = [start](const std::string& step, int done, int total) {
                const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                if (step == "done") return;
                const double eta = done > 0 ? elapsed / done * (total - done) : 0;
                std::fprintf(stderr, "\r%s: fold %d of %d, %.0f s elapsed, ETA %.0f s   ", step.c_str(), done + 1, total, elapsed, eta);
                std::fflush(stderr);
            };
            Evaluation ev;
            LambdaCurve curve;
            const bool lambda = o->experiments.find("lambda") != std::string::npos;
            try {
                if (options.transfer || options.classify) ev = evaluate(data, options);
                if (lambda) curve = cross_validate_lambdas(data, options.train, 10, options.progress, options.cancel);
            } catch (const Error& e) {
                std::fprintf(stderr, "\n");
                if (g_interrupted) throw Interrupted();
                throw;
            }
            std::fprintf(stderr, "\n");
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            nlohmann::json report;
            report["data"] = o->data;
            report["persons"] = data.person_count();
            report["expressions"] = data.expression_count();
            report["seconds"] = seconds;
            for (const auto& [model, t] : ev.transfer)
                report["transfer"][model] = {{"fit", summary_json(t.fit)},
                                             {"person_transfer", summary_json(t.person_transfer)},
                                             {"expression_transfer", summary_json(t.expression_transfer)}};
            for (const auto& [rule, c] : ev.classification)
                report["classification"][rule] = {{"accuracy", c.accuracy}, {"labels", c.labels}, {"confusion", c.confusion}};
            if (lambda)
                report["lambda"] = {{"grid", curve.grid}, {"expression_transfer_error", curve.error},
                                    {"best", curve.best}, {"folds", curve.folds}};
            std::error_code ec;
            std::filesystem::create_directories(o->out, ec);
            if (ec) throw InputError(o->out, "cannot create folder: " + ec.message());
            const std::string folder = o->out;
            write_file_atomically(folder + "/report.json", report.dump(2) + "\n");
            write_file_atomically(folder + "/report.md", markdown(ev, o->data, seconds));
            std::cout << markdown(ev, o->data, seconds);
            return 0;
        };
    });
}

}  // namespace apathy::cli
