// `apathy export-gltf`: a person's face as glTF 2.0 blendshapes, one morph target per emotion.
#include "commands.hpp"

#include "apathy/gltf_export.hpp"
#include "sources.hpp"

#include <iostream>

namespace apathy::cli {

void register_export_gltf(CLI::App& app, Action& run) {
    auto* cmd =
        app.add_subcommand("export-gltf", "Write a person's apathy face with one morph target per emotion (weight 1 = strength 4) as .glb");
    struct Options {
        std::string model, data, out;
        ShapeRequest request;
        bool axes = false, force = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--model", o->model, "Model file");
    cmd->add_option("--data", o->data, "Train in memory on a dataset folder or 'builtin' instead");
    auto* person = cmd->add_option("--person", o->request.person, "Training person ID, e.g. p007");
    auto* weights = cmd->add_option("--person-weights", o->request.person_weights, "Weighted mix, e.g. p000=0.5,p001=0.5");
    person->excludes(weights);
    cmd->add_flag("--axes", o->axes, "Also add the apathy-centred pursuit axes as targets axis_1, axis_2, ... (weight 1 = one unit)");
    cmd->add_option("--out", o->out, "The .glb file to write")->required();
    add_force_flag(cmd, o->force);
    cmd->callback([&run, o] {
        run = [o] {
            refuse_existing({o->out}, existing_policy(o->force));
            Model model = load_or_train(o->model, o->data);
            const Eigen::VectorXd u2 = requested_person(model, o->request);
            BlendshapeOptions options;
            options.axes = o->axes;
            options.name = o->request.person.empty() ? "person mix" : o->request.person;
            const Blendshapes shapes = make_blendshapes(model, u2, options);
            write_glb(o->out, model, shapes, existing_policy(o->force));
            std::cout << "wrote " << o->out << " (" << model.vertex_count() << " vertices, " << shapes.targets.size() << " morph targets:";
            for (const std::string& name : shapes.target_names) std::cout << " " << name;
            std::cout << ")\n";
            return 0;
        };
    });
}

}  // namespace apathy::cli
