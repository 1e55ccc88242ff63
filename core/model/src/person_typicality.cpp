#include "apathy/person_typicality.hpp"

#include "apathy/hosvd.hpp"

#include <algorithm>
#include <cmath>

namespace apathy {
namespace {

// |M (a (x) z)|^2 = k^T H k for k = core_kron(z, a): the apathy face's displacement for a
// person displacement z, from the core Gram.
double apathy_face_energy(const Model& model, const Eigen::VectorXd& z) {
    const Eigen::VectorXd k = core_kron(z, model.apathy_coefficients());
    return std::max(0.0, k.dot(model.core_gram() * k));
}

}  // namespace

PersonSpread person_spread(const Model& model) {
    PersonSpread spread;
    const Eigen::MatrixXd& persons = model.hosvd().person_basis;  // P x L2, a row per person
    spread.mean = persons.colwise().mean().transpose();
    double sum = 0, largest = 0;
    for (Eigen::Index p = 0; p < persons.rows(); ++p) {
        const double e = apathy_face_energy(model, persons.row(p).transpose() - spread.mean);
        sum += e;
        largest = std::max(largest, e);
    }
    spread.rms_mm = std::sqrt(sum / static_cast<double>(std::max<Eigen::Index>(1, persons.rows())));
    spread.farthest = spread.rms_mm > 0 ? std::sqrt(largest) / spread.rms_mm : 0;
    return spread;
}

double person_distance(const Model& model, const PersonSpread& spread, const Eigen::VectorXd& u2) {
    if (spread.rms_mm <= 0) return 0;
    return std::sqrt(apathy_face_energy(model, u2 - spread.mean)) / spread.rms_mm;
}

}  // namespace apathy
