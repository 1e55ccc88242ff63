#pragma once
#include "apathy/model.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace apathy::cli {

/// What `apathy info --json` prints: persons, expressions, ranks, spectra, the apathy point,
/// per-emotion lines with residuals, the neutral's distance to apathy, the axes, landmarks.
nlohmann::json model_summary(const Model& model);
/// The same as readable text.
std::string model_summary_text(const Model& model);
/// A vector as a JSON array.
nlohmann::json to_json(const Eigen::VectorXd& v);

}  // namespace apathy::cli
