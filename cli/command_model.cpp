// `apathy train` and `apathy info`: build a model from data, and describe one.
#include "commands.hpp"
#include "apathy/sources.hpp"
#include "summary.hpp"

#include "apathy/experiments.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/model_file.hpp"

#include <cstdio>
#include <iostream>

namespace apathy::cli {

namespace {

// The lambdas a cross-validation chose, said on stdout.
Lambdas cross_validated(Lambdas lambdas, const LambdaCurve& curve) {
    lambdas.person_tikhonov = lambdas.expression_tikhonov = curve.best;
    std::printf("lambdas by cross-validation over %d held-out persons: Tikhonov %g (relative)\n", curve.folds, curve.best);
    return lambdas;
}

}  // namespace

void register_train(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("train", "Train a model on a dataset folder (or the built-in default) and save it");
    struct Options {
        std::string data, out;
        int person_rank = 0, expression_rank = 0;
        std::string lambdas = "default";
        bool impute = false, no_cache = false, force = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--data", o->data, "Dataset folder (manifest.csv + OBJ files) or 'builtin'")->required();
    cmd->add_flag("--impute", o->impute, "Complete missing (person, expression) shapes by low-rank imputation instead of refusing");
    cmd->add_flag("--no-cache", o->no_cache, "Neither read nor write the dataset's binary cache (.apathy-cache.npz)");
    cmd->add_option("--out", o->out, "Model file to write (.npz; written atomically)")->required();
    add_force_flag(cmd, o->force);
    cmd->add_option("--person-rank", o->person_rank, "Person rank L2 (default: smallest rank holding 99.9% of the mode-2 energy)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--expression-rank", o->expression_rank,
                    "Expression rank L3 (default: 99% of the mode-3 energy, at most emotions + 1 and E - 1)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--lambdas", o->lambdas,
                    "default (relative Tikhonov 1e-3) or cv: leave-one-person-out cross-validation on a log grid")
        ->check(CLI::IsMember({"default", "cv"}));
    cmd->callback([&run, o] {
        run = [o] {
            refuse_existing({o->out}, existing_policy(o->force));  // before the training, not after
            TrainOptions options;
            options.ranks.person_rank = o->person_rank;
            options.ranks.expression_rank = o->expression_rank;
            DatasetReadOptions read;
            read.impute = o->impute;
            read.use_cache = !o->no_cache;
            DatasetReadInfo info;
            // Cross-validation retrains on the formed shapes; plain training needs none of them
            // for the built-in real face (it trains in factored form).
            Model model;
            if (o->lambdas == "cv" && o->data == "builtin") {  // factored: the shapes are never formed
                options = builtin_train_options(options);
                const FactoredDataset data = builtin_cohort().data;
                options.lambdas = cross_validated(options.lambdas, cross_validate_lambdas(data, options));
                model = train_model(data, options);
            } else if (o->lambdas == "cv") {
                const Dataset data = load_data(o->data, read, &info);
                options.lambdas = cross_validated(options.lambdas, cross_validate_lambdas(data, options));
                model = train_model(data, options);
            } else {
                model = train_on_data(o->data, options, read, &info);
            }
            if (info.from_cache) std::printf("read %s from its cache\n", o->data.c_str());
            else if (!info.cache_note.empty()) std::printf("rebuilt the cache of %s: %s\n", o->data.c_str(), info.cache_note.c_str());
            if (!info.imputed.empty()) std::printf("imputed %zu missing shapes\n", info.imputed.size());
            save_model(model, o->out, existing_policy(o->force));
            std::cout << model_summary_text(model) << "wrote " << o->out << "\n";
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
