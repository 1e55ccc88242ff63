// `apathy import ict`: a person x expression cohort from a user's ICT-FaceKit checkout.
#include "commands.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/face_kit.hpp"
#include "apathy/ict_import.hpp"

#include <cstdio>

namespace apathy::cli {

namespace {

// `apathy import face-asset`: rebuilds assets/ict/face.npz, the built-in face, from a kit checkout.
void register_face_asset(CLI::App* import, Action& run) {
    auto* cmd = import->add_subcommand("face-asset", "Build the built-in face asset (assets/ict/face.npz) from an ICT-FaceKit checkout");
    struct Options {
        std::string facekit, out;
        bool force = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--facekit", o->facekit, "The ICT-FaceKit checkout (the folder holding FaceXModel/)")->required();
    cmd->add_option("--out", o->out, "Asset file to write (e.g. assets/ict/face.npz)")->required();
    add_force_flag(cmd, o->force);
    cmd->callback([&run, o] {
        run = [o] {
            refuse_existing({o->out}, existing_policy(o->force));
            const std::string bytes = build_face_asset(o->facekit);
            write_file_atomically(o->out, bytes, existing_policy(o->force));
            const FaceKit kit = read_face_asset(bytes, o->out);
            std::printf("wrote %s: %zu bytes, %d vertices, %d triangles, %zu identity modes, %zu expression shapes\n", o->out.c_str(),
                        bytes.size(), kit.vertex_count(), static_cast<int>(kit.faces.cols()), kit.identity_names.size(),
                        kit.shape_names.size());
            return 0;
        };
    });
}

}  // namespace

void register_import(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("import", "Build a dataset from a public face model");
    cmd->require_subcommand(1);
    auto* ict = cmd->add_subcommand(
        "ict", "A cohort from an ICT-FaceKit checkout: random identities, the 25 BU-3DFE expressions by an emotion recipe");
    struct Options {
        std::string facekit, out, region = "face", recipe, difficulty;
        int persons = 20;
        uint64_t seed = 1;
        bool force = false;
    };
    auto o = std::make_shared<Options>();
    register_face_asset(cmd, run);
    ict->add_option("--facekit", o->facekit, "The ICT-FaceKit checkout (the folder holding FaceXModel/)")->required();
    ict->add_option("--out", o->out, "Dataset folder to write (manifest.csv, OBJ files, landmarks.json, truth/)")->required();
    ict->add_option("--persons", o->persons, "Persons to draw (default 20)")->check(CLI::Range(1, 100000));
    ict->add_option("--seed", o->seed, "Random seed (default 1); the same seed gives the same files");
    ict->add_option(
           "--region", o->region,
           "face (9,409 vertices, default), narrow (6,706), head (24,591: face, head, sockets, gums, teeth, eyeballs) or full (26,719)")
        ->check(CLI::IsMember({"face", "narrow", "head", "full"}));
    ict->add_option("--recipe", o->recipe, "Emotion recipe JSON (default: the built-in ict-bu3dfe, assets/recipes/ict-bu3dfe.json)");
    ict->add_option("--scan-difficulty", o->difficulty,
                    "The difficulty of real scans: none (default), mild, strong, or "
                    "style=S,asymmetry=A,levels=L,drift=MM,noise=MM,holes=SHARE (docs/COHORT.md)");
    add_force_flag(ict, o->force);
    ict->callback([&run, o] {
        run = [o] {
            IctImportOptions options;
            options.persons = o->persons;
            options.seed = o->seed;
            options.region = parse_ict_region(o->region);
            if (!o->recipe.empty()) options.recipe = parse_recipe(read_file(o->recipe), o->recipe);
            options.difficulty = parse_scan_difficulty(o->difficulty);
            const IctCohort cohort = import_ict(o->facekit, options);
            write_ict_cohort(cohort, options, o->out, existing_policy(o->force));
            std::printf("wrote %s: %d persons x %d expressions, %d vertices, %d identity modes, recipe %s\n", o->out.c_str(),
                        cohort.data.person_count(), cohort.data.expression_count(), cohort.data.vertex_count(), cohort.identity_modes,
                        options.recipe.name.c_str());
            if (options.difficulty.any()) std::printf("scan difficulty: %s\n", describe_scan_difficulty(options.difficulty).c_str());
            return 0;
        };
    });
}

}  // namespace apathy::cli
