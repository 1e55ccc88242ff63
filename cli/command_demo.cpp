// `apathy demo-data`: write a built-in cohort (and its ground truth) as a dataset folder: the real
// face (default) or, with --procedural, the procedural face.
#include "commands.hpp"

#include "apathy/cohort.hpp"
#include "apathy/ict_import.hpp"

#include <iostream>

namespace apathy::cli {

void register_demo_data(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("demo-data", "Write the built-in demo cohort (manifest.csv + OBJ + truth/) to a folder");
    struct Options {
        std::string out;
        int persons = 100;
        uint64_t seed = 1;
        bool procedural = false, force = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--out", o->out, "Folder to write (created if missing)")->required();
    cmd->add_option("--persons", o->persons, "Number of persons (default 100)")->check(CLI::Range(1, 100000));
    cmd->add_option("--seed", o->seed, "Random seed (default 1); the same seed gives byte-identical files");
    cmd->add_flag("--procedural", o->procedural, "The procedural face (--data procedural) instead of the real one (--data builtin)");
    add_force_flag(cmd, o->force);
    cmd->callback([&run, o] {
        run = [o] {
            int persons = 0, expressions = 0, vertices = 0;
            if (o->procedural) {
                CohortSpec spec;
                spec.persons = o->persons;
                spec.seed = o->seed;
                const Cohort cohort = make_cohort(spec);
                write_cohort(cohort, o->out, existing_policy(o->force));
                persons = cohort.data.person_count(), expressions = cohort.data.expression_count(), vertices = cohort.data.vertex_count();
            } else {
                const IctImportOptions options = builtin_cohort_options(o->persons, o->seed);
                const IctCohort cohort = builtin_cohort(o->persons, o->seed);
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
