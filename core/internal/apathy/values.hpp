#pragma once
// Eigen vectors as plain std::vector<double>: what every JSON writer of the project (reports,
// fits, scenes, the CLI's summaries) turns into a JSON array, in one place. Shared by the layers
// and the programs, not installed: the JSON libraries are not part of the API.
#include <Eigen/Core>

#include <vector>

namespace apathy {

inline std::vector<double> values_of(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace apathy
