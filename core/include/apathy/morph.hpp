#pragma once
// Interactive synthesis: what a slider drag recomputes. A person change contracts the core
// once (3N x L3, "person basis"); an expression change is then one 3N x L3 matrix-vector
// product, and the normals follow in one pass over the triangles.
#include "apathy/model.hpp"

#include <Eigen/Core>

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

/// Area-weighted vertex normals (unit length; zero for vertices of no triangle), 3N floats.
void compute_vertex_normals(const Eigen::VectorXd& positions, const Eigen::Matrix3Xi& faces, Eigen::VectorXf& normals);

}  // namespace apathy
