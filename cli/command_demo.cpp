// `apathy demo-data`: write the built-in cohort (and its ground truth) as a dataset folder.
#include "commands.hpp"

#include "apathy/cohort.hpp"

#include <iostream>

namespace apathy::cli {

void register_demo_data(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("demo-data", "Write the built-in demo cohort (manifest.csv + OBJ + truth/) to a folder");
    auto spec = std::make_shared<CohortSpec>();
    auto out = std::make_shared<std::string>();
    auto force = std::make_shared<bool>(false);
    cmd->add_option("--out", *out, "Folder to write (created if missing)")->required();
    cmd->add_option("--persons", spec->persons, "Number of persons (default 100)")->check(CLI::Range(1, 100000));
    cmd->add_option("--seed", spec->seed, "Random seed (default 1); the same seed gives byte-identical files");
    add_force_flag(cmd, *force);
    cmd->callback([&run, spec, out, force] {
        run = [spec, out, force] {
            const Cohort cohort = make_cohort(*spec);
            write_cohort(cohort, *out, existing_policy(*force));
            std::cout << "wrote " << cohort.data.person_count() << " persons x " << cohort.data.expression_count()
                      << " expressions (" << cohort.data.vertex_count() << " vertices) and truth/ to " << *out << "\n";
            return 0;
        };
    });
}

}  // namespace apathy::cli
