// soak_viewer_state SECONDS: random panel actions on the viewer's GL-free state (every action a
// panel performs, undo and redo, scenes and exports written and read back), for SECONDS, under
// whatever sanitizers the build has. Fails on any exception other than the InputErrors bad
// arguments are meant to give, and when resident memory keeps growing. scripts/soak.sh runs it.
#include "app_state.hpp"
#include "history.hpp"
#include "scene.hpp"

#include "apathy/error.hpp"
#include "apathy/gltf_export.hpp"
#include "apathy/planted.hpp"
#include "apathy/random.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace apathy;
using namespace apathy::viewer;

namespace {

long resident_kib() {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
    return 0;
}

double median(std::vector<long> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : static_cast<double>(v[v.size() / 2]);
}

std::shared_ptr<const Model> planted_model(int persons, uint64_t seed) {
    PlantedSpec spec;
    spec.persons = persons;
    spec.grid = 16;
    spec.noise = 0.01;
    spec.seed = seed;
    return std::make_shared<const Model>(train_model(make_planted_dataset(spec).data));
}

// One of the panels' actions, chosen at random, with arguments that are sometimes out of range.
void random_action(AppState& s, History& history, Random& random, long actions, const std::filesystem::path& dir,
                   const std::vector<std::shared_ptr<const Model>>& models) {
    auto uniform_int = [&](int n) { return static_cast<int>(random.uniform(0, n - 1e-9)); };
    const Model& m = *s.model;
    switch (uniform_int(18)) {
        case 0:
            select_person(s, uniform_int(m.person_count() + 2) - 1);
            break;  // sometimes out of range
        case 1:
            set_person_weight(s, uniform_int(m.person_count()), random.uniform(-0.2, 1.2));
            break;
        case 2:
            morph_persons(s, uniform_int(m.person_count()), uniform_int(m.person_count()), static_cast<float>(random.uniform(-0.5, 1.5)));
            break;
        case 3:
            random_person(s, static_cast<uint64_t>(actions));
            break;
        case 4:
            set_axis(s, uniform_int(axis_count(s) + 1), random.uniform(-5, 5));
            break;
        case 5:
            set_emotion_strength(s, uniform_int(static_cast<int>(m.star().lines.size()) + 1), static_cast<float>(random.uniform(-6, 10)));
            break;
        case 6:
            set_apathy(s);
            break;
        case 7:
            set_training_expression(s, uniform_int(m.expression_count() + 1));
            break;
        case 8:
            set_neutral(s);
            break;
        case 9:
            set_plot_point(s, uniform_int(m.expression_rank()), uniform_int(m.expression_rank()), random.uniform(-1, 1),
                           random.uniform(-1, 1));
            break;
        case 10:
            reset_view(s);
            break;
        case 11:
            s.camera.orbit(static_cast<float>(random.uniform(-500, 500)), static_cast<float>(random.uniform(-500, 500)));
            s.camera.pan(static_cast<float>(random.uniform(-300, 300)), static_cast<float>(random.uniform(-300, 300)), 720);
            s.camera.zoom(static_cast<float>(random.uniform(-5, 5)));
            break;
        case 12:
            history.undo(s);
            break;
        case 13:
            history.redo(s);
            break;
        case 14: {  // a scene saved and applied again gives the same face
            const std::string path = (dir / "scene.json").string();
            save_scene(s, path, Existing::replace);
            AppState copy = s;
            apply_scene(copy, load_scene(path));
            if ((copy.expression - s.expression).norm() > 1e-9 * (1 + s.expression.norm()))
                throw Error("scene round trip changed the expression");
            break;
        }
        case 15:
            if (actions % 50 == 0) export_gltf(s, (dir / "face.glb").string(), uniform_int(2) == 1, Existing::replace);
            break;
        case 16: {  // another model, as the Export panel's "open" does
            const int which = uniform_int(2);
            s = make_state(models[static_cast<size_t>(which)], which ? "planted-b" : "planted-a");
            break;
        }
        case 17: {
            const Eigen::VectorXd shape = current_shape(s);
            if (!shape.allFinite()) throw Error("a non-finite shape");
            (void)current_reading(s);
            (void)shows_morph(s);
            break;
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    const double seconds = argc > 1 ? std::atof(argv[1]) : 600;
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("apathy_soak_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::vector<std::shared_ptr<const Model>> models = {planted_model(10, 1), planted_model(7, 2)};
    AppState s = make_state(models[0], "planted-a");
    History history;
    Random random(12345);
    long actions = 0, input_errors = 0;
    std::vector<long> rss;
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    double next_sample = 0;
    try {
        while (elapsed() < seconds) {
            try {
                random_action(s, history, random, actions, dir, models);
            } catch (const InputError&) {
                ++input_errors;  // what a bad argument is meant to give; the state stays usable
            }
            if (!s.error.empty()) throw Error("an action reported: " + s.error);
            history.commit(s);
            ++actions;
            if (elapsed() >= next_sample) {
                rss.push_back(resident_kib());
                next_sample += std::max(0.05, seconds / 200);
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "soak: failed after %ld actions: %s\n", actions, e.what());
        return 1;
    }
    std::filesystem::remove_all(dir);
    // Memory is flat when the last third of the run sits no higher than the second (the first
    // fills the history and the allocators' pools).
    const size_t third = rss.size() / 3;
    const double middle = median(std::vector<long>(rss.begin() + static_cast<long>(third), rss.begin() + static_cast<long>(2 * third)));
    const double last = median(std::vector<long>(rss.begin() + static_cast<long>(2 * third), rss.end()));
    std::printf("soak: %ld actions in %.0f s (%ld refused as bad input), resident memory %.1f MiB then %.1f MiB\n", actions, elapsed(),
                input_errors, middle / 1024, last / 1024);
    if (last > middle * 1.10 + 16 * 1024) {
        std::fprintf(stderr, "soak: resident memory grew from %.1f MiB to %.1f MiB\n", middle / 1024, last / 1024);
        return 1;
    }
    return 0;
}
