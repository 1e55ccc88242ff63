#include "apathy/morph.hpp"

#include <cstdio>

#include "apathy/error.hpp"

#include <Eigen/Geometry>

namespace apathy {

Morpher::Morpher(const Model& model) : model_(model) {}

void Morpher::set_person(const Eigen::VectorXd& u2) {
    const Eigen::Index L2 = model_.person_rank(), L3 = model_.expression_rank();
    if (u2.size() != L2) throw InputError("person coefficients do not match the model's rank");
    const Eigen::MatrixXd& M = model_.hosvd().projected;
    person_basis_.setZero(M.rows(), L3);
    for (Eigen::Index l3 = 0; l3 < L3; ++l3) person_basis_.col(l3).noalias() = M.middleCols(l3 * L2, L2) * u2;
}

void Morpher::set_expression(const Eigen::VectorXd& u3) {
    if (person_basis_.size() == 0) throw Error("Morpher: set_person before set_expression");
    if (u3.size() != person_basis_.cols()) throw InputError("expression coefficients do not match the model's rank");
    shape_ = model_.hosvd().mean_shape;
    shape_.noalias() += person_basis_ * u3;
    positions_ = shape_.cast<float>();
    compute_vertex_normals(shape_, model_.faces, normals_);
}

void compute_vertex_normals(const Eigen::VectorXd& positions, const Eigen::Matrix3Xi& faces, Eigen::VectorXf& normals) {
    const Eigen::Index n = positions.size() / 3;
    Eigen::Matrix3Xd sum = Eigen::Matrix3Xd::Zero(3, n);
    for (Eigen::Index f = 0; f < faces.cols(); ++f) {
        const int a = faces(0, f), b = faces(1, f), c = faces(2, f);
        const Eigen::Vector3d pa = positions.segment<3>(3 * a);
        // The cross product's length is twice the area: larger triangles weigh more.
        const Eigen::Vector3d w = (positions.segment<3>(3 * b) - pa).cross(positions.segment<3>(3 * c) - pa);
        sum.col(a) += w;
        sum.col(b) += w;
        sum.col(c) += w;
    }
    normals.resize(3 * n);
    for (Eigen::Index v = 0; v < n; ++v) {
        const double length = sum.col(v).norm();
        const Eigen::Vector3d unit = length > 0 ? Eigen::Vector3d(sum.col(v) / length) : Eigen::Vector3d::Zero();
        normals.segment<3>(3 * v) = unit.cast<float>();
    }
}

std::vector<MorphFrame> morph_frames(const Eigen::VectorXd& start, const std::vector<std::pair<std::string, Eigen::VectorXd>>& targets,
                                     int frames, const std::string& folder, const std::string& prefix, const std::string& extension) {
    std::vector<MorphFrame> out;
    for (const auto& [name, target] : targets)
        for (int k = 0; k < frames; ++k) {
            char file[32];
            std::snprintf(file, sizeof file, "_%03d.", k);
            const double t = frames > 1 ? static_cast<double>(k) / (frames - 1) : 1.0;
            out.push_back({folder + "/" + prefix + name + file + extension, name, (1 - t) * start + t * target});
        }
    return out;
}

}  // namespace apathy
