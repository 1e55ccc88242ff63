#pragma once
// Interactive synthesis: what a slider drag recomputes. A person change contracts the core
// once (3N x L3, "person basis"); an expression change is then one 3N x L3 matrix-vector
// product, and the normals follow in one pass over the triangles.
#include "apathy/model.hpp"

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace apathy {

class Morpher {
public:
    explicit Morpher(const Model& model);
    /// Person coefficients u2 (L2): recomputes the person-contracted basis W0 + M x2 u2.
    void set_person(const Eigen::VectorXd& u2);
    /// Expression coefficients u3 (L3): positions = W0 + B u3 (3N), then vertex normals.
    void set_expression(const Eigen::VectorXd& u3);
    const Eigen::VectorXf& positions() const { return positions_; }
    const Eigen::VectorXf& normals() const { return normals_; }
    /// The current shape in double precision (for export).
    const Eigen::VectorXd& shape() const { return shape_; }

private:
    const Model& model_;
    Eigen::MatrixXd person_basis_;  // 3N x L3
    Eigen::VectorXd shape_;
    Eigen::VectorXf positions_, normals_;
};

/// One frame of a morph from a start expression to a target (Fig. 7).
struct MorphFrame {
    std::string file;            ///< folder/<prefix><target>_<k, 3 digits>.<extension>
    std::string target;          ///< the target's name, e.g. happiness_4
    Eigen::VectorXd expression;  ///< u3: (1 - t) start + t target, t = k / (frames - 1)
};
/// The frames of the morphs from `start` to each target, `frames` each (the first is the start,
/// the last the target): the one plan the CLI's OBJ frames and apathy-render's PNG frames follow.
std::vector<MorphFrame> morph_frames(const Eigen::VectorXd& start, const std::vector<std::pair<std::string, Eigen::VectorXd>>& targets,
                                     int frames, const std::string& folder, const std::string& prefix, const std::string& extension);

/// Area-weighted vertex normals (unit length; zero for vertices of no triangle), 3N floats.
void compute_vertex_normals(const Eigen::VectorXd& positions, const Eigen::Matrix3Xi& faces, Eigen::VectorXf& normals);

}  // namespace apathy
