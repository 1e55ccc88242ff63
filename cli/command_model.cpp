// `apathy train` and `apathy info`: build a model from data, and describe one.
#include "apathy/dataset_io.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "sources.hpp"
#include "summary.hpp"

#include "apathy/error.hpp"
#include "apathy/experiments.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/model_file.hpp"
#include "apathy/rank_selection.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace apathy::cli {

void add_rank_option(CLI::App* cmd, RankOption& option) {
    cmd->add_option("--ranks", option.text,
                    "How L2 and L3 are chosen: cv (default: cross-validated for transfer and the star, docs/MODEL.md), "
                    "energy (99.9% / 99% of the modes' energy), or L2,L3");
}

bool apply_rank_option(const RankOption& option, RankChoice& ranks) {
    if (option.text.empty() || option.text == "cv") return true;
    if (option.text == "energy") return false;
    const size_t comma = option.text.find(',');
    auto positive = [&](const std::string& part) {
        char* end = nullptr;
        const long value = std::strtol(part.c_str(), &end, 10);
        if (part.empty() || *end != '\0' || value < 1 || value > 100000)
            throw InputError("--ranks: '" + option.text + "' is not cv, energy or L2,L3 (two positive integers)");
        return static_cast<int>(value);
    };
    if (comma == std::string::npos) positive("");
    ranks.person_rank = positive(option.text.substr(0, comma));
    ranks.expression_rank = positive(option.text.substr(comma + 1));
    return false;
}

void register_train(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("train", "Train a model on a dataset folder (or the built-in default) and save it");
    struct Options {
        std::string data, out;
        int person_rank = 0, expression_rank = 0;
        RankOption ranks;
        std::string lambdas = "default";
        bool impute = false, no_cache = false, force = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--data", o->data, "Dataset folder (manifest.csv + OBJ files) or 'builtin'")->required();
    cmd->add_flag("--impute", o->impute, "Complete missing (person, expression) shapes by low-rank imputation instead of refusing");
    cmd->add_flag("--no-cache", o->no_cache, "Neither read nor write the dataset's binary cache (.apathy-cache.npz)");
    cmd->add_option("--out", o->out, "Model file to write (.npz; written atomically)")->required();
    add_force_flag(cmd, o->force);
    add_rank_option(cmd, o->ranks);
    cmd->add_option("--person-rank", o->person_rank, "Person rank L2 (the other by --ranks energy)")->check(CLI::PositiveNumber);
    cmd->add_option("--expression-rank", o->expression_rank, "Expression rank L3 (the other by --ranks energy)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--lambdas", o->lambdas, "default (relative Tikhonov 1e-3) or cv: leave-one-person-out cross-validation on a log grid")
        ->check(CLI::IsMember({"default", "cv"}));
    cmd->callback([&run, o] {
        run = [o] {
            refuse_existing({o->out}, existing_policy(o->force));  // before the training, not after
            TrainOptions options;
            bool ranks_cv = apply_rank_option(o->ranks, options.ranks);
            if (o->person_rank > 0 || o->expression_rank > 0) {
                ranks_cv = false;  // given ranks win; a missing one by energy
                options.ranks.person_rank = o->person_rank;
                options.ranks.expression_rank = o->expression_rank;
            }
            const bool lambdas_cv = o->lambdas == "cv";
            DatasetReadOptions read;
            read.impute = o->impute;
            read.use_cache = !o->no_cache;
            DatasetReadInfo info;
            const Progress progress = progress_reporter(false);
            CrossValidatedTraining trained;
            if (o->data == "builtin") {
                // The built-in cohort's ranks were cross-validated once and are recorded (sources.hpp);
                // an explicit --ranks cv runs that cross-validation again, in factored form.
                const bool recorded = o->ranks.text.empty();  // the default: the recorded choice, not again
                if (recorded) ranks_cv = false, options = builtin_train_options(options);
                trained = train_cross_validated(builtin_cohort().data, options, cross_validate(ranks_cv, lambdas_cv), progress);
                if (recorded && options.ranks.person_rank == kBuiltinPersonRank && options.ranks.expression_rank == kBuiltinExpressionRank)
                    trained.model.rank_reason = builtin_rank_reason();
            } else {
                trained = train_cross_validated(load_data(o->data, read, &info), options, cross_validate(ranks_cv, lambdas_cv), progress);
            }
            finish_progress();
            if (trained.lambdas)
                std::printf(
                    "lambdas by cross-validation over %d held-out persons: Tikhonov %g (relative); neutral within %.2f levels of "
                    "apathy (%.3f of their readings labelled right)\n",
                    trained.lambdas->folds, trained.lambdas->best, trained.lambdas->neutral_threshold, trained.lambdas->neutral_accuracy);
            if (info.from_cache)
                std::printf("read %s from its cache\n", o->data.c_str());
            else if (!info.cache_note.empty())
                std::printf("rebuilt the cache of %s: %s\n", o->data.c_str(), info.cache_note.c_str());
            if (!info.imputed.empty()) std::printf("imputed %zu missing shapes\n", info.imputed.size());
            save_model(trained.model, o->out, existing_policy(o->force));
            std::cout << model_summary_text(trained.model) << "wrote " << o->out << "\n";
            return 0;
        };
    });
}

void register_info(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("info", "Describe a model: ranks, point of apathy, emotion lines, axes, landmarks");
    struct Options {
        std::string model, data;
        bool json = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--model", o->model, "Model file");
    cmd->add_option("--data", o->data, "Train in memory on a dataset folder or 'builtin' instead of loading a model");
    cmd->add_flag("--json", o->json, "Print JSON instead of text");
    cmd->callback([&run, o] {
        run = [o] {
            Model model = load_or_train(o->model, o->data);
            if (o->json)
                std::cout << model_summary(model).dump(2) << "\n";
            else
                std::cout << model_summary_text(model);
            return 0;
        };
    });
}

}  // namespace apathy::cli
