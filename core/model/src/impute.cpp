// Completing a dataset with missing (person, expression) shapes by iterative low-rank (HOSVD)
// reconstruction, the tensor analogue of iterative SVD imputation.
#include "apathy/dataset.hpp"
#include "apathy/error.hpp"
#include "apathy/hosvd.hpp"

#include <cmath>

namespace apathy {

namespace {

// From a first guess of the missing vertices (`missing_vertices[column]`), alternately the HOSVD
// and the reconstruction of those vertices, until they change by less than 1e-6 of the shapes'
// size (per vertex). Ranks from the first guess, at 99.9% of the energy in both modes, then held:
// letting them grow with the guesses would give the missing shapes freedom to fit nothing.
int refine_low_rank(Dataset& data, const std::vector<std::vector<int>>& missing_vertices, int max_iterations) {
    const int P = data.person_count(), E = data.expression_count();
    const double scale = std::sqrt(data.shapes.squaredNorm() / data.shapes.cols() / std::max(1, data.vertex_count()));
    RankChoice ranks;
    ranks.person_energy = ranks.expression_energy = 0.999;
    int iteration = 0;
    for (iteration = 1; iteration <= max_iterations; ++iteration) {
        const Hosvd h = compute_hosvd(data.shapes, P, E, ranks);
        ranks.person_rank = h.person_rank(), ranks.expression_rank = h.expression_rank();  // fixed from now on
        double change = 0;
        long count = 0;
        for (int e = 0; e < E; ++e)
            for (int p = 0; p < P; ++p) {
                const auto c = data.column(p, e);
                const std::vector<int>& vertices = missing_vertices[static_cast<size_t>(c)];
                if (vertices.empty()) continue;
                const Eigen::VectorXd guess =
                    h.mean_shape + contract(h.projected, h.person_basis.row(p).transpose(), h.expression_basis.row(e).transpose());
                for (int v : vertices) {
                    change += (guess.segment<3>(3 * v) - data.shapes.col(c).segment<3>(3 * v)).squaredNorm();
                    data.shapes.col(c).segment<3>(3 * v) = guess.segment<3>(3 * v);
                    ++count;
                }
            }
        if (count == 0 || std::sqrt(change / static_cast<double>(count)) < 1e-6 * scale) break;
    }
    return std::min(iteration, max_iterations);
}

// The first guess of every missing vertex (`missing_vertices[column]`, empty for a whole scan):
// the person's mean plus the expression's mean minus the overall mean, over the whole scans.
// Every person and every expression needs one whole scan.
void start_from_means(Dataset& data, const std::vector<std::vector<int>>& missing_vertices) {
    const int P = data.person_count(), E = data.expression_count();
    Eigen::MatrixXd person_mean = Eigen::MatrixXd::Zero(data.shapes.rows(), P),
                    expression_mean = Eigen::MatrixXd::Zero(data.shapes.rows(), E);
    Eigen::VectorXi person_count = Eigen::VectorXi::Zero(P), expression_count = Eigen::VectorXi::Zero(E);
    Eigen::VectorXd overall = Eigen::VectorXd::Zero(data.shapes.rows());
    int known = 0;
    for (int e = 0; e < E; ++e)
        for (int p = 0; p < P; ++p)
            if (missing_vertices[static_cast<size_t>(data.column(p, e))].empty()) {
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
        for (int p = 0; p < P; ++p) {
            const auto c = data.column(p, e);
            for (int v : missing_vertices[static_cast<size_t>(c)])
                data.shapes.col(c).segment<3>(3 * v) =
                    person_mean.col(p).segment<3>(3 * v) + expression_mean.col(e).segment<3>(3 * v) - overall.segment<3>(3 * v);
        }
}

}  // namespace

int impute_missing(Dataset& data, const std::vector<char>& missing, int max_iterations) {
    if (missing.size() != static_cast<size_t>(data.person_count()) * data.expression_count())
        throw Error("impute: mask size does not match the dataset");
    std::vector<std::vector<int>> rows(missing.size());
    for (size_t c = 0; c < missing.size(); ++c)
        if (missing[c])
            for (int v = 0; v < data.vertex_count(); ++v) rows[c].push_back(v);
    start_from_means(data, rows);
    return refine_low_rank(data, rows, max_iterations);
}

int impute_missing_vertices(Dataset& data, const std::vector<std::vector<int>>& missing_vertices, int max_iterations) {
    if (missing_vertices.size() != static_cast<size_t>(data.person_count()) * data.expression_count())
        throw Error("impute: mask size does not match the dataset");
    const int N = data.vertex_count();
    for (const auto& vertices : missing_vertices)
        for (int v : vertices)
            if (v < 0 || v >= N) throw Error("impute: a missing vertex is out of range");
    start_from_means(data, missing_vertices);
    return refine_low_rank(data, missing_vertices, max_iterations);
}

}  // namespace apathy
