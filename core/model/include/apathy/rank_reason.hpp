#pragma once
// Why a model has its ranks: kept with the model (model file, `apathy info`, the viewer).
#include <string>
#include <utility>
#include <vector>

namespace apathy {

/// One (L2, L3) pair's figures. The rank rule (rank_selection.hpp) fills person_residual for each
/// L2 and star_transfer, apathy_spread and score for each L3; the other figures are from models
/// of earlier versions, whose rank search fitted held-out shapes.
struct RankScore {
    int person_rank = 0, expression_rank = 0;
    double expression_transfer = 0;  ///< (c): held-out persons, estimated u2 with the true u3
    double person_transfer = 0;      ///< (b): held-out expressions, the true u2 with estimated u3
    double centroid_error = 0;       ///< held-out persons' expressions misread by the nearest centroid (prop1)
    double star_error = 0;           ///< ... by the star rule (apathy_angular); 0 without a star
    /// (s): held-out expressions predicted by the star alone: the point of the fold's line at the
    /// expression's level (between apathy and the next level for level 1, beyond the last for the
    /// last), with the true u2. It tests where apathy and the lines are, which no fit does.
    double star_transfer = 0;
    double score = 0;  ///< the rule's: (s) + apathy_spread
    /// The point of apathy's spread over leave-one-person-out folds (RMS over the folds, summed over
    /// the persons' shapes), over the levels' distance from neutral.
    double apathy_spread = 0;
    /// The worst training person's reconstruction error at this L2 (RMS over its shapes) over its own expression variation.
    double person_residual = 0;
};

/// A score's figures by the names the model file and report.json give them.
inline std::vector<std::pair<const char*, double>> named_figures(const RankScore& s) {
    return {{"expression_transfer", s.expression_transfer},
            {"person_transfer", s.person_transfer},
            {"centroid_error", s.centroid_error},
            {"star_error", s.star_error},
            {"star_transfer", s.star_transfer},
            {"score", s.score},
            {"apathy_spread", s.apathy_spread},
            {"person_residual", s.person_residual}};
}

/// How a model's ranks were chosen, kept in the model file; `apathy info` and the viewer show it.
struct RankReason {
    std::string rule = "energy";    ///< "cv" (cross-validated), "energy" (energy shares), "given" (asked for)
    std::string summary;            ///< one line: why these ranks
    std::vector<RankScore> scores;  ///< cv: every pair tried, in the order tried
};

}  // namespace apathy
