#include "sources.hpp"

#include "apathy/error.hpp"
#include "apathy/model_file.hpp"
#include "apathy/cohort.hpp"

namespace apathy::cli {

Dataset load_data(const std::string& data) {
    // The built-in demo cohort, made in memory: 100 persons x 25 expressions, 7,342 vertices.
    if (data == "builtin") return make_cohort().data;
    return read_dataset(data);
}

Model load_or_train(const std::string& model_path, const std::string& data, const TrainOptions& options) {
    if (!model_path.empty() && !data.empty()) throw InputError("give either --model or --data, not both");
    if (!model_path.empty()) return load_model(model_path);
    if (!data.empty()) return train_model(load_data(data), options);
    throw InputError("one of --model MODEL or --data DIR|builtin is required");
}

}  // namespace apathy::cli
