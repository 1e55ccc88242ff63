#pragma once
// Why a model has its ranks: kept with the model (model file, `apathy info`, the viewer).
#include <string>
#include <vector>

namespace apathy {

/// One (L2, L3) pair's cross-validated errors (prop1 fits of held-out shapes, lambdas as trained).
struct RankScore {
    int person_rank = 0, expression_rank = 0;
    double expression_transfer = 0;  ///< (c): held-out persons, estimated u2 with the true u3
    double person_transfer = 0;      ///< (b): held-out expressions, the true u2 with estimated u3
    double centroid_error = 0;       ///< held-out persons' expressions misread by the nearest centroid (prop1)
    double star_error = 0;           ///< ... by the star rule (apathy_angular); 0 without a star
    double score = 0;                ///< the mean of those that apply (the two transfers, and each rule when there are emotions / a star)
};

/// How a model's ranks were chosen, kept in the model file; `apathy info` and the viewer show it.
struct RankReason {
    std::string rule = "energy";    ///< "cv" (cross-validated), "energy" (energy shares), "given" (asked for)
    std::string summary;            ///< one line: why these ranks
    std::vector<RankScore> scores;  ///< cv: every pair tried, in the order tried
};

}  // namespace apathy
