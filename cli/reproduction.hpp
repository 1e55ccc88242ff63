#pragma once
// The paper's claims side by side with one evaluation's figures (report.md's "Reproduction"
// section, docs/REPRODUCTION.md): for each claim the paper's figure, ours, whether it holds by a
// rule stated beside it, and a sentence on why the two differ.
#include "apathy/experiments.hpp"
#include "apathy/model.hpp"

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace apathy::cli {

struct Claim {
    std::string name;   ///< the paper's figure or section
    std::string paper;  ///< what the paper says, with its figure where it gives one
    std::string ours;   ///< our figure, as computed
    std::string holds;  ///< "yes", "no", or "not measured" (and why)
    std::string why;    ///< one sentence on why ours differs (or what it rests on)
};

/// A shape of the evaluated data: (person, expression) in the model's order.
using ShapeOf = std::function<Eigen::VectorXd(int person, int expression)>;

/// The claims for an evaluation `ev` and the model trained on all the data (`full`). Claims
/// whose experiment was not run say so. The landmark row fits the 68 landmark vertices of every
/// fifth person's shapes (seen from the front with 1 px noise), so it needs `shape_of` and the
/// model's "ibug68" landmarks.
std::vector<Claim> reproduction_claims(const Evaluation& ev, const Model& full, const ShapeOf& shape_of);

std::string reproduction_markdown(const std::vector<Claim>& claims);
nlohmann::json reproduction_json(const std::vector<Claim>& claims);

}  // namespace apathy::cli
