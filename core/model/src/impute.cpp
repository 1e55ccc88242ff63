// Completing a dataset with missing (person, expression) shapes by iterative low-rank (HOSVD)
// reconstruction, the tensor analogue of iterative SVD imputation.
#include "apathy/dataset.hpp"
#include "apathy/error.hpp"
#include "apathy/hosvd.hpp"

#include <cmath>

namespace apathy {

int impute_missing(Dataset& data, const std::vector<char>& missing, int max_iterations) {
    const int P = data.person_count(), E = data.expression_count();
    if (missing.size() != static_cast<size_t>(P) * E) throw Error("impute: mask size does not match the dataset");
    // Every person and every expression needs one real shape for the starting guess.
    Eigen::MatrixXd person_mean = Eigen::MatrixXd::Zero(data.shapes.rows(), P),
                    expression_mean = Eigen::MatrixXd::Zero(data.shapes.rows(), E);
    Eigen::VectorXi person_count = Eigen::VectorXi::Zero(P), expression_count = Eigen::VectorXi::Zero(E);
    Eigen::VectorXd overall = Eigen::VectorXd::Zero(data.shapes.rows());
    int known = 0;
    for (int e = 0; e < E; ++e)
        for (int p = 0; p < P; ++p)
            if (!missing[static_cast<size_t>(data.column(p, e))]) {
                person_mean.col(p) += data.shape(p, e), ++person_count[p];
                expression_mean.col(e) += data.shape(p, e), ++expression_count[e];
                overall += data.shape(p, e), ++known;
            }
    for (int p = 0; p < P; ++p)
        if (person_count[p] == 0)
            throw InputError("cannot impute: person " + data.persons[static_cast<size_t>(p)] + " has no shapes at all");
    for (int e = 0; e < E; ++e)
        if (expression_count[e] == 0)
            throw InputError("cannot impute: expression " + data.expressions[static_cast<size_t>(e)].name() + " has no shapes at all");
    overall /= known;
    for (int p = 0; p < P; ++p) person_mean.col(p) /= person_count[p];
    for (int e = 0; e < E; ++e) expression_mean.col(e) /= expression_count[e];
    for (int e = 0; e < E; ++e)
        for (int p = 0; p < P; ++p)
            if (missing[static_cast<size_t>(data.column(p, e))])
                data.shapes.col(data.column(p, e)) = person_mean.col(p) + expression_mean.col(e) - overall;

    const double scale = std::sqrt(data.shapes.squaredNorm() / data.shapes.cols());
    // Ranks from the first guess, at 99.9% of the energy in both modes, then held: letting them
    // grow with the guesses would give the missing shapes freedom to fit nothing.
    RankChoice ranks;
    ranks.person_energy = ranks.expression_energy = 0.999;
    int iteration = 0;
    for (iteration = 1; iteration <= max_iterations; ++iteration) {
        const Hosvd h = compute_hosvd(data.shapes, P, E, ranks);
        ranks.person_rank = h.person_rank(), ranks.expression_rank = h.expression_rank();  // fixed from now on
        double change = 0;
        int count = 0;
        for (int e = 0; e < E; ++e)
            for (int p = 0; p < P; ++p) {
                if (!missing[static_cast<size_t>(data.column(p, e))]) continue;
                const Eigen::VectorXd guess =
                    h.mean_shape + contract(h.projected, h.person_basis.row(p).transpose(), h.expression_basis.row(e).transpose());
                change += (guess - data.shapes.col(data.column(p, e))).squaredNorm();
                data.shapes.col(data.column(p, e)) = guess;
                ++count;
            }
        if (count == 0 || std::sqrt(change / count) < 1e-6 * scale) break;
    }
    return std::min(iteration, max_iterations);
}

}  // namespace apathy
