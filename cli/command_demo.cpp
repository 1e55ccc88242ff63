// `apathy demo-data`: write a built-in cohort (and its ground truth) as a dataset folder: the real
// face (default) or, with --procedural, the procedural face.
#include "commands.hpp"

#include "apathy/cohort.hpp"
#include "apathy/error.hpp"
#include "apathy/ict_import.hpp"

#include <iostream>

namespace apathy::cli {

void register_demo_data(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("demo-data", "Write the built-in demo cohort (manifest.csv + OBJ + truth/) to a folder");
    struct Options {
        std::string out, difficulty;
        int persons = 100;
        uint64_t seed = 1;
        bool procedural = false, force = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--out", o->out, "Folder to write (created if missing)")->required();
    cmd->add_option("--persons", o->persons, "Number of persons (default 100)")->check(CLI::Range(1, 100000));
    cmd->add_option("--seed", o->seed, "Random seed (default 1); the same seed gives byte-identical files");
    cmd->add_flag("--procedural", o->procedural, "The procedural face (--data procedural) instead of the real one (--data builtin)");
    cmd->add_option("--scan-difficulty", o->difficulty,
                    "The real face's cohort with the difficulty of real scans: none (default), mild, strong, or "
                    "style=S,asymmetry=A,levels=L,drift=MM,noise=MM,holes=SHARE (docs/COHORT.md)");
    add_force_flag(cmd, o->force);
    cmd->callback([&run, o] {
        run = [o] {
            int persons = 0, expressions = 0, vertices = 0;
            const ScanDifficulty difficulty = parse_scan_difficulty(o->difficulty);
            if (o->procedural && difficulty.any())
                throw InputError("--scan-difficulty is the real face's (the procedural face has its own noise)");
            if (o->procedural) {
                CohortSpec spec;
                spec.persons = o->persons;
                spec.seed = o->seed;
                const Cohort cohort = make_cohort(spec);
                write_cohort(cohort, o->out, existing_policy(o->force));
                persons = cohort.data.person_count(), expressions = cohort.data.expression_count(), vertices = cohort.data.vertex_count();
            } else {
                IctImportOptions options = builtin_cohort_options(o->persons, o->seed);
                options.difficulty = difficulty;
                const IctCohort cohort = draw_face_cohort(builtin_face(), options);
                write_ict_cohort(cohort, options, o->out, existing_policy(o->force));
                persons = cohort.data.person_count(), expressions = cohort.data.expression_count(), vertices = cohort.data.vertex_count();
            }
            std::cout << "wrote " << persons << " persons x " << expressions << " expressions (" << vertices << " vertices) and truth/ to "
                      << o->out << "\n";
            return 0;
        };
    });
}

}  // namespace apathy::cli
