#pragma once
// What the rank rule reads of a cohort (rank_selection.cpp): the person-mode Gram and, person by
// person, the expression-mode Grams, from one pass over the centred shapes (or from their Gram
// matrix when an evaluation has it anyway). Everything the rule needs about leave-one-person-out
// and leave-one-expression-out folds of the expression mode follows from these E x E matrices
// exactly, the folds' own centring included, without another pass over the shapes.
#include "apathy/dataset.hpp"
#include "folds.hpp"

#include <Eigen/Core>
#include <vector>

namespace apathy::folds {

struct ModeStatistics {
    int persons = 0, expressions = 0;
    Eigen::MatrixXd person_gram;  ///< G2 (P x P): <person i's shapes, person i''s shapes>, centred at the cohort's mean shape
    /// A_i = X_i^T X_i (E x E) for person i's centred shapes X_i (3N x E): their expression Gram.
    std::vector<Eigen::MatrixXd> person_expression_grams;
    /// B_i = X_i^T S (E x E) with S = sum_i X_i, the expressions' sums over the persons.
    std::vector<Eigen::MatrixXd> person_sum_products;
    Eigen::MatrixXd expression_gram;  ///< G3 = sum_i A_i
    Eigen::MatrixXd sum_gram;         ///< T = S^T S = sum_i B_i
};

/// From the shapes themselves: one pass, O(3N P E (P + E)).
ModeStatistics mode_statistics(const Dataset& data);
/// From factored shapes, through their isometric coordinates (the shapes are never formed).
ModeStatistics mode_statistics(const FactoredDataset& data);
/// From a cohort's centred Gram matrix (no pass over the shapes).
ModeStatistics mode_statistics(const ShapeGram& shapes);

/// The expression Gram of the cohort without person `person`, centred at that fold's mean shape.
Eigen::MatrixXd expression_gram_without_person(const ModeStatistics& s, int person);
/// The expression Gram of the cohort without expression `expression` ((E-1) x (E-1), the others in
/// order), centred at that fold's mean shape.
Eigen::MatrixXd expression_gram_without_expression(const ModeStatistics& s, int expression);
/// sum over persons of |predicted - true|^2 for expression `expression` predicted, at every
/// person, as the combination `weights` (E - 1, over the other expressions in order) of that
/// person's shapes in the fold without that expression (its own mean shape included).
double held_expression_error(const ModeStatistics& s, int expression, const Eigen::VectorXd& weights);

}  // namespace apathy::folds
