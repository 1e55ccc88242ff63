#pragma once
// Where the CLI gets data and models from: a dataset folder, the built-in default, a model file.
#include "apathy/dataset.hpp"
#include "apathy/model.hpp"

#include <string>

namespace apathy::cli {

/// `builtin` is the embedded default dataset (made in memory); anything else is a folder.
Dataset load_data(const std::string& data);
/// A model file, or (when `data` is set instead) a model trained in memory on that data.
Model load_or_train(const std::string& model_path, const std::string& data, const TrainOptions& options = {});

}  // namespace apathy::cli
