#pragma once
// The trained star-shaped tensor face model: HOSVD factors, the point of apathy with its
// emotion lines, the apathy-centred projection-pursuit basis, and what fitting precomputes.
#include "apathy/dataset.hpp"
#include "apathy/hosvd.hpp"
#include "apathy/pursuit.hpp"
#include "apathy/rank_reason.hpp"
#include "apathy/star.hpp"

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace apathy {

/// Regularisation weights of Eq. 5, relative to the model's shape scale (the mean squared
/// norm of a mean-corrected training shape), so that the same values suit data in any unit.
struct Lambdas {
    double person_tikhonov = 1e-3;      ///< lambda_1 on ||p2||^2
    double person_sum = 1.0;            ///< lambda_2 on (1^T p2 - 1)^2
    double expression_tikhonov = 1e-3;  ///< lambda_3 on ||p3||^2 (prop1) or ||c||^2 (prop2)
    double expression_sum = 1.0;        ///< lambda_4 on (1^T p3 - 1)^2 (prop1)
};

/// The neutral threshold (StarStructure::neutral_threshold) when none is cross-validated: half a
/// level. (On the built-in cohort cross-validation finds no threshold that helps: its neutrals lie
/// farther from apathy than level 1, and read as neutral by the neutral face; docs/MODEL.md,
/// "Reading an expression".)
constexpr double kDefaultNeutralThreshold = 0.5;

struct TrainOptions {
    RankChoice ranks;
    Lambdas lambdas;
    double neutral_threshold = kDefaultNeutralThreshold;  ///< the trained star's (lambda cross-validation chooses one)
};

struct Model {
    std::vector<std::string> persons;
    std::vector<ExpressionLabel> expressions;
    Eigen::Matrix3Xi faces;
    LandmarkSets landmarks;
    VertexParts parts;      ///< the head's parts, for materials (empty when the data had none)
    TextureLayout texture;  ///< UVs for photo textures (empty when the data had none)
    Lambdas lambdas;
    RankReason rank_reason;  ///< how L2 and L3 were chosen (train_model: "energy" or "given")

    /// The HOSVD: W0, U2, U3, the projected core M and the spectra.
    const Hosvd& hosvd() const { return hosvd_; }
    /// Derived from the HOSVD whenever it is set, never stored: the Gram matrix M^T M of the
    /// projected core, so a fit costs one pass over M (for M^T w) plus small L2/L3-sized solves.
    const Eigen::MatrixXd& core_gram() const { return core_gram_; }
    /// Sets the HOSVD and with it the core Gram: `core_gram` when given (cross-validation folds
    /// compute it from the shapes' Gram matrix and never form M; Error unless r x r), else M^T M.
    /// The only way to change either, so the two cannot disagree.
    void set_hosvd(Hosvd hosvd, Eigen::MatrixXd core_gram = {});

    /// The pencil of emotion lines and its point of apathy (Sec. III-A), and the apathy-centred
    /// axes (Sec. IV): derived from the HOSVD's U3 and the labels by training, or read back from a
    /// model file, so they are set only together, after the HOSVD they belong to.
    const StarStructure& star() const { return star_; }
    const PursuitBasis& pursuit() const { return pursuit_; }  ///< empty (0 x 0) when the star is unavailable
    /// Sets both; Error unless they fit the HOSVD (apathy, the lines and the axes L3 long, the
    /// lines' expressions the model's own).
    void set_star(StarStructure star, PursuitBasis pursuit = {});
    /// The strength below which a reading is neutral (StarStructure::neutral_threshold).
    void set_neutral_threshold(double threshold) { star_.neutral_threshold = threshold; }

    int person_count() const { return static_cast<int>(persons.size()); }
    int expression_count() const { return static_cast<int>(expressions.size()); }
    int vertex_count() const { return static_cast<int>(hosvd_.mean_shape.size() / 3); }
    int person_rank() const { return hosvd_.person_rank(); }
    int expression_rank() const { return hosvd_.expression_rank(); }
    /// Mean squared norm of a mean-corrected training shape; absolute lambda = relative * this.
    double shape_scale() const;

    /// Index of a person ID / expression label; InputError naming the valid choices when absent.
    int person_index(const std::string& id) const;
    int expression_index(const std::string& label) const;
    /// Index of the neutral expression, or -1.
    int neutral_index() const;

    /// u2 of a training person (row of U2), u3 of a training expression (row of U3).
    Eigen::VectorXd person_coefficients(int person) const;
    Eigen::VectorXd expression_coefficients(int expression) const;
    /// u2 = U2^T p2 for weights over training persons (p2 as given: weights that sum to one
    /// stay inside the person space spanned by the cohort).
    Eigen::VectorXd person_mix(const std::vector<std::pair<std::string, double>>& weights) const;
    /// u3 of an emotion at a strength on the level scale (0 = apathy, 1..4 the training levels).
    Eigen::VectorXd emotion_coefficients(const std::string& emotion, double strength) const;
    /// u3 of the point of apathy.
    Eigen::VectorXd apathy_coefficients() const;
    /// u3 = apathy + U3~ c for apathy-centred pursuit-axis coordinates c.
    Eigen::VectorXd axes_to_expression(const Eigen::VectorXd& c) const;
    Eigen::VectorXd expression_to_axes(const Eigen::VectorXd& u3) const;

    /// The shape (3N, absolute coordinates) for person coefficients u2 and expression
    /// coefficients u3: W0 + M x2 u2^T x3 u3^T (Eq. 2).
    Eigen::VectorXd synthesize(const Eigen::VectorXd& u2, const Eigen::VectorXd& u3) const;

private:
    Hosvd hosvd_;
    Eigen::MatrixXd core_gram_;
    StarStructure star_;
    PursuitBasis pursuit_;
};

/// How training chose the HOSVD's ranks from `ranks` (training_ranks' output): "given" when both
/// were asked for, else "energy", with describe_rank_choice's line.
RankReason training_rank_reason(const Hosvd& hosvd, const RankChoice& ranks);

/// Trains the model on a dataset: HOSVD (Eq. 1), pencil of lines (Sec. III-A) and
/// projection pursuit about apathy (Sec. IV, Eq. 6).
Model train_model(const Dataset& data, const TrainOptions& options = {});
/// The same for shapes given in factored form (a linear face kit's cohort), without forming them:
/// equal to training on data.dense() up to rounding.
Model train_model(const FactoredDataset& data, const TrainOptions& options = {});

}  // namespace apathy
