#pragma once
// How typical a fitted person is: the distance of their apathy face from the mean training
// person's, in units of the training persons' own RMS distance. A training person lies near 1;
// a fit that lands far outside the training cloud gives a head nobody in the cohort has
// (the photos issue measured 3.1-4.7 for photo fits against at most 2.16 for a training person).
#include "apathy/model.hpp"

#include <Eigen/Core>

namespace apathy {

struct PersonSpread {
    Eigen::VectorXd mean;  ///< u2 of the mean training person
    /// L2 x L2: |apathy face of (mean + z) - apathy face of mean|^2 = z^T apathy_gram z.
    Eigen::MatrixXd apathy_gram;
    double rms_mm = 0;    ///< RMS distance of a training person's apathy face from the mean's
    double farthest = 0;  ///< the farthest training person, in units of rms_mm
};

/// The training persons' spread about their mean, measured on apathy faces (in the core space:
/// no pass over the vertices).
PersonSpread person_spread(const Model& model);

/// The distance of person u2's apathy face from the mean training person's, over `spread.rms_mm`.
double person_distance(const PersonSpread& spread, const Eigen::VectorXd& u2);

}  // namespace apathy
