#include "apathy/person_typicality.hpp"

#include <algorithm>
#include <cmath>

namespace apathy {
namespace {

// The apathy face W0 + M (a (x) u2) moves by M (a (x) z) for a person displacement z, whose
// energy is k^T G k for k = a (x) z (core_kron's layout: block j of k is a_j z) and G = M^T M the
// core Gram: z^T (sum_jj' a_j a_j' G_jj') z. Summing the L2 x L2 blocks once costs what one
// k^T G k would; each person then costs L2^2 instead of (L2 L3)^2.
Eigen::MatrixXd apathy_face_gram(const Model& model) {
    const Eigen::VectorXd a = model.apathy_coefficients();
    const Eigen::MatrixXd& G = model.core_gram();
    const Eigen::Index L2 = model.person_rank();
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(L2, L2);
    for (Eigen::Index j = 0; j < a.size(); ++j)
        for (Eigen::Index jj = 0; jj < a.size(); ++jj) out.noalias() += (a[j] * a[jj]) * G.block(j * L2, jj * L2, L2, L2);
    return out;
}

double apathy_face_energy(const PersonSpread& spread, const Eigen::VectorXd& z) { return std::max(0.0, z.dot(spread.apathy_gram * z)); }

}  // namespace

PersonSpread person_spread(const Model& model) {
    PersonSpread spread;
    const Eigen::MatrixXd& persons = model.hosvd().person_basis;  // P x L2, a row per person
    spread.mean = persons.colwise().mean().transpose();
    spread.apathy_gram = apathy_face_gram(model);
    double sum = 0, largest = 0;
    for (Eigen::Index p = 0; p < persons.rows(); ++p) {
        const double e = apathy_face_energy(spread, persons.row(p).transpose() - spread.mean);
        sum += e;
        largest = std::max(largest, e);
    }
    spread.rms_mm = std::sqrt(sum / static_cast<double>(std::max<Eigen::Index>(1, persons.rows())));
    spread.farthest = spread.rms_mm > 0 ? std::sqrt(largest) / spread.rms_mm : 0;
    return spread;
}

double person_distance(const PersonSpread& spread, const Eigen::VectorXd& u2) {
    if (spread.rms_mm <= 0) return 0;
    return std::sqrt(apathy_face_energy(spread, u2 - spread.mean)) / spread.rms_mm;
}

}  // namespace apathy
