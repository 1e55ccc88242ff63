// Scene JSON (apathy-viewer --scene), parsed and then applied to a small planted model, which
// checks the coefficient counts against the model.
#include "../fuzz_target.hpp"

#include "scene.hpp"

#include "apathy/model.hpp"
#include "apathy/planted.hpp"

void fuzz_targets::scene(const std::string& bytes) {
    static const auto model = [] {
        apathy::PlantedSpec spec;
        spec.persons = 4;
        spec.emotions = 2;
        spec.levels = 2;
        spec.grid = 4;
        spec.person_dims = 2;
        return std::make_shared<const apathy::Model>(apathy::train_model(apathy::make_planted_dataset(spec).data));
    }();
    const apathy::viewer::Scene scene = apathy::viewer::parse_scene(bytes, "fuzz.json");
    apathy::viewer::AppState state = apathy::viewer::make_state(model, "planted");
    apathy::viewer::apply_scene(state, scene);
    apathy::viewer::current_shape(state);
}
