#include "mode_statistics.hpp"

#include "apathy/error.hpp"
#include "apathy/hosvd.hpp"
#include "apathy/model_kernels.hpp"

namespace apathy::folds {
namespace {

// From centred columns (dim x P*E, column p + P*e) given as `columns` minus `mean`.
ModeStatistics statistics_of(const Eigen::MatrixXd& columns, const Eigen::VectorXd& mean, int P, int E) {
    ModeStatistics s;
    s.persons = P;
    s.expressions = E;
    const Eigen::Index dim = columns.rows();
    Eigen::MatrixXd sums(dim, E);  // S: each expression's centred shapes summed over the persons
    s.person_gram = Eigen::MatrixXd::Zero(P, P);
    for (int e = 0; e < E; ++e) {
        Eigen::MatrixXd block = columns.middleCols(static_cast<Eigen::Index>(P) * e, P);
        block.colwise() -= mean;
        sums.col(e) = block.rowwise().sum();
        s.person_gram.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());  // + block^T block
    }
    s.person_gram = s.person_gram.selfadjointView<Eigen::Lower>();
    s.person_expression_grams.resize(static_cast<size_t>(P));
    s.person_sum_products.resize(static_cast<size_t>(P));
#pragma omp parallel for schedule(static)
    for (int p = 0; p < P; ++p) {
        Eigen::MatrixXd person(dim, E);
        for (int e = 0; e < E; ++e) person.col(e) = columns.col(p + static_cast<Eigen::Index>(P) * e) - mean;
        s.person_expression_grams[static_cast<size_t>(p)] = person.transpose() * person;
        s.person_sum_products[static_cast<size_t>(p)] = person.transpose() * sums;
    }
    s.expression_gram = Eigen::MatrixXd::Zero(E, E);
    s.sum_gram = Eigen::MatrixXd::Zero(E, E);
    for (int p = 0; p < P; ++p) {
        s.expression_gram += s.person_expression_grams[static_cast<size_t>(p)];
        s.sum_gram += s.person_sum_products[static_cast<size_t>(p)];
    }
    return s;
}

}  // namespace

ModeStatistics mode_statistics(const Dataset& data) {
    return statistics_of(data.shapes, data.shapes.rowwise().mean(), data.person_count(), data.expression_count());
}

ModeStatistics mode_statistics(const FactoredDataset& data) {
    const Eigen::MatrixXd centred = data.coefficients.colwise() - data.coefficients.rowwise().mean();
    const Eigen::MatrixXd coordinates = isometric_coordinates(data.basis, centred);
    return statistics_of(coordinates, Eigen::VectorXd::Zero(coordinates.rows()), data.person_count(), data.expression_count());
}

ModeStatistics mode_statistics(const ShapeGram& shapes) {
    const int P = shapes.labels.person_count(), E = shapes.labels.expression_count();
    const Eigen::MatrixXd& G = shapes.gram;
    auto at = [P](int p, int e) { return p + static_cast<Eigen::Index>(P) * e; };
    ModeStatistics s;
    s.persons = P;
    s.expressions = E;
    s.person_gram = Eigen::MatrixXd::Zero(P, P);
    for (int e = 0; e < E; ++e) s.person_gram += G.block(at(0, e), at(0, e), P, P);
    // <x_pe, S_f> = sum over persons k of G(p + P e, k + P f).
    Eigen::MatrixXd to_sums(static_cast<Eigen::Index>(P) * E, E);
    for (int f = 0; f < E; ++f) to_sums.col(f) = G.middleCols(at(0, f), P).rowwise().sum();
    s.person_expression_grams.assign(static_cast<size_t>(P), Eigen::MatrixXd(E, E));
    s.person_sum_products.assign(static_cast<size_t>(P), Eigen::MatrixXd(E, E));
    s.expression_gram = Eigen::MatrixXd::Zero(E, E);
    s.sum_gram = Eigen::MatrixXd::Zero(E, E);
    for (int p = 0; p < P; ++p) {
        Eigen::MatrixXd& A = s.person_expression_grams[static_cast<size_t>(p)];
        Eigen::MatrixXd& B = s.person_sum_products[static_cast<size_t>(p)];
        for (int e = 0; e < E; ++e) {
            for (int f = 0; f < E; ++f) A(e, f) = G(at(p, e), at(p, f));
            B.row(e) = to_sums.row(at(p, e));
        }
        s.expression_gram += A;
        s.sum_gram += B;
    }
    return s;
}

Eigen::MatrixXd expression_gram_without_person(const ModeStatistics& s, int person) {
    const int P = s.persons, E = s.expressions;
    if (P < 2) throw Error("a person fold needs two persons");
    const Eigen::MatrixXd& A = s.person_expression_grams.at(static_cast<size_t>(person));
    const Eigen::MatrixXd& B = s.person_sum_products.at(static_cast<size_t>(person));
    // The fold's mean shape moves by delta = -(X_i 1) / ((P - 1) E); w_k = <delta, S_k - x_ik>.
    const double c = 1.0 / (static_cast<double>(P - 1) * E);
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(E);
    const Eigen::VectorXd w = -c * (B.transpose() * ones - A * ones);
    const double delta_squared = c * c * ones.dot(A * ones);
    Eigen::MatrixXd out = s.expression_gram - A;
    out.colwise() -= w;
    out.rowwise() -= w.transpose();
    out.array() += (P - 1) * delta_squared;
    return out;
}

Eigen::MatrixXd expression_gram_without_expression(const ModeStatistics& s, int expression) {
    const int P = s.persons, E = s.expressions;
    if (E < 2) throw Error("an expression fold needs two expressions");
    // delta = -S_j / (P (E - 1)); <delta, S_k> = -c T_jk.
    const double c = 1.0 / (static_cast<double>(P) * (E - 1));
    const Eigen::MatrixXd& T = s.sum_gram;
    Eigen::MatrixXd out(E - 1, E - 1);
    for (int k = 0, a = 0; k < E; ++k) {
        if (k == expression) continue;
        for (int l = 0, b = 0; l < E; ++l) {
            if (l == expression) continue;
            out(a, b) = s.expression_gram(k, l) + c * (T(expression, k) + T(expression, l)) + P * c * c * T(expression, expression);
            ++b;
        }
        ++a;
    }
    return out;
}

double held_expression_error(const ModeStatistics& s, int expression, const Eigen::VectorXd& weights) {
    const int P = s.persons, E = s.expressions;
    if (weights.size() != E - 1) throw Error("held_expression_error: one weight per other expression");
    Eigen::VectorXd combination(E);  // the prediction's weights over all E expressions, minus the truth
    for (int k = 0, a = 0; k < E; ++k) combination[k] = k == expression ? -1.0 : weights[a++];
    const double gamma = 1 - weights.sum();  // the share of the fold's mean shape in the prediction
    const double c = 1.0 / (static_cast<double>(P) * (E - 1));
    const Eigen::MatrixXd& T = s.sum_gram;
    const double delta_dot_sum = -c * T.row(expression).dot(combination);
    const double delta_squared = c * c * T(expression, expression);
    return std::max(0.0, combination.dot(s.expression_gram * combination) + 2 * gamma * delta_dot_sum + P * gamma * gamma * delta_squared);
}

}  // namespace apathy::folds
