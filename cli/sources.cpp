#include "sources.hpp"

#include "apathy/error.hpp"
#include "apathy/model_file.hpp"
#include "apathy/planted.hpp"

namespace apathy::cli {

Dataset load_data(const std::string& data) {
    if (data == "builtin") {
        // Until the procedural face cohort exists, the embedded default is a planted-structure
        // dataset: 20 persons x 25 expressions on a 900-vertex patch, answer known.
        PlantedSpec spec;
        spec.persons = 20;
        spec.grid = 30;
        spec.noise = 0.05;
        return make_planted_dataset(spec).data;
    }
    return read_dataset(data);
}

Model load_or_train(const std::string& model_path, const std::string& data, const TrainOptions& options) {
    if (!model_path.empty() && !data.empty()) throw InputError("give either --model or --data, not both");
    if (!model_path.empty()) return load_model(model_path);
    if (!data.empty()) return train_model(load_data(data), options);
    throw InputError("one of --model MODEL or --data DIR|builtin is required");
}

}  // namespace apathy::cli
