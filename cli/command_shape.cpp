// `apathy synth` and `apathy fit`: from coefficients to a shape, and back.
#include "commands.hpp"
#include "sources.hpp"
#include "summary.hpp"

#include "apathy/error.hpp"
#include "apathy/fit.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/model_file.hpp"
#include "apathy/reading_json.hpp"

#include <cstdio>
#include <iostream>

namespace apathy::cli {

void register_synth(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("synth", "Synthesise the shape of a person (or mix) with an expression, as OBJ");
    struct Options {
        std::string model, data, out;
        ShapeRequest request;
        bool force = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--model", o->model, "Model file");
    cmd->add_option("--data", o->data, "Train in memory on a dataset folder or 'builtin' instead");
    auto* person = cmd->add_option("--person", o->request.person, "Training person ID, e.g. p007");
    auto* weights = cmd->add_option("--person-weights", o->request.person_weights, "Weighted mix, e.g. p000=0.5,p001=0.5");
    person->excludes(weights);
    auto* expression = cmd->add_option("--expression", o->request.expression, "Training expression, e.g. happiness_3, neutral_0");
    auto* emotion = cmd->add_option("--emotion", o->request.emotion, "Emotion along its fitted line (with --strength)");
    auto* strength = cmd->add_option("--strength", o->request.strength,
                                     "Strength on the level scale: 0 apathy, 1..4 training levels, >4 extrapolates, <0 conjugate");
    auto* apathy = cmd->add_flag("--apathy", o->request.apathy, "The point of apathy");
    auto* axes = cmd->add_option("--axes", o->request.axes, "Apathy-centred axis coordinates c1,c2,... (projection pursuit basis)");
    emotion->needs(strength);
    strength->needs(emotion);
    expression->excludes(emotion)->excludes(apathy)->excludes(axes);
    emotion->excludes(apathy)->excludes(axes);
    apathy->excludes(axes);
    cmd->add_option("--out", o->out, "OBJ file to write")->required();
    add_force_flag(cmd, o->force);
    cmd->callback([&run, o] {
        run = [o] {
            refuse_existing({o->out}, existing_policy(o->force));
            Model model = load_or_train(o->model, o->data);
            const Eigen::VectorXd u2 = requested_person(model, o->request);
            const Eigen::VectorXd u3 = requested_expression(model, o->request);
            write_obj(o->out, model.synthesize(u2, u3), model.faces, existing_policy(o->force));
            std::cout << "wrote " << o->out << " (" << model.vertex_count() << " vertices)\n";
            return 0;
        };
    });
}

void register_fit(CLI::App& app, Action& run) {
    auto* cmd = app.add_subcommand("fit", "Fit person and expression coefficients to a shape (OBJ in the model's vertex order)");
    struct Options {
        std::string model, data, shape, method = "prop1";
        bool json = false;
    };
    auto o = std::make_shared<Options>();
    cmd->add_option("--model", o->model, "Model file");
    cmd->add_option("--data", o->data, "Train in memory on a dataset folder or 'builtin' instead");
    cmd->add_option("--shape", o->shape, "OBJ file to fit")->required();
    cmd->add_option("--method", o->method, "baseline (Eq. 2), prop1 (Eq. 5) or prop2 (prop1 on apathy-centred axes)")
        ->check(CLI::IsMember({"baseline", "prop1", "prop2"}));
    cmd->add_flag("--json", o->json, "Print JSON");
    cmd->callback([&run, o] {
        run = [o] {
            const FitMethod method = parse_fit_method(o->method);
            Model model = load_or_train(o->model, o->data);
            Mesh mesh = read_obj(o->shape);
            if (mesh.vertex_count() != model.vertex_count())
                throw InputError(o->shape,
                                 std::to_string(mesh.vertex_count()) + " vertices, the model has " + std::to_string(model.vertex_count()));
            FitResult fit = fit_shape(model, mesh.positions, method);
            // The training person whose coefficients are nearest to the fitted u2.
            Eigen::Index nearest_person = 0;
            (model.hosvd().person_basis.rowwise() - fit.u2.transpose()).rowwise().squaredNorm().minCoeff(&nearest_person);
            const std::string& emotion = fit.reading.emotion;
            if (o->json) {
                nlohmann::json j;
                j["method"] = fit_method_name(method);
                j["relative_error"] = fit.relative_error;
                j["iterations"] = fit.iterations;
                j["energy"] = {{"first", fit.energy.front()}, {"last", fit.energy.back()}};
                j["u2"] = to_json(fit.u2);
                j["u3"] = to_json(fit.u3);
                if (fit.p2.size()) j["p2"] = to_json(fit.p2);
                if (fit.p3.size()) j["p3"] = to_json(fit.p3);
                if (fit.axes.size()) j["axes"] = to_json(fit.axes);
                j["nearest_person"] = model.persons[static_cast<size_t>(nearest_person)];
                add_reading_json(j, fit.reading);
                if (fit.reading.line >= 0) j["distance_to_line"] = fit.reading.distance;
                std::cout << j.dump(2) << "\n";
            } else {
                std::printf("method %s: relative error %.6g after %d iterations\n", fit_method_name(method), fit.relative_error,
                            fit.iterations);
                std::printf("nearest person %s\n", model.persons[static_cast<size_t>(nearest_person)].c_str());
                if (fit.reading.line >= 0)
                    std::printf("reads as %s (nearest emotion %s at strength %.3f, off the star by %.0f%% of its distance from apathy)\n",
                                describe_reading(fit.reading).c_str(), emotion.c_str(), fit.reading.strength, 100 * fit.reading.off_star);
            }
            return 0;
        };
    });
}

}  // namespace apathy::cli
