#pragma once
// The star-shaped expression space (paper Sec. III-A): each emotion's strength levels lie
// near a line, and all lines meet at one vertex, the point of apathy.
#include "apathy/dataset.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apathy {

/// One emotion's fitted line a + t * direction in expression coordinates.
struct EmotionLine {
    std::string emotion;
    Eigen::VectorXd direction;      ///< unit vector, oriented so that strength grows along it
    std::vector<int> expressions;   ///< indices of the training expressions on this line, by level
    std::vector<int> levels;        ///< their levels (ascending)
    std::vector<double> positions;  ///< t = direction . (x - a) of each, same order
    double residual = 0;            ///< RMS distance of the line's points from the line
};

/// The pencil of lines with a common vertex, fitted in least squares:
///   min over a, |d_k| = 1 of  sum_k sum_l || (I - d_k d_k^T)(x_{k,l} - a) ||^2
/// (neutral is left out of the fit).
struct StarStructure {
    bool available = false;  ///< false when the data has no emotion with two or more levels
    Eigen::VectorXd apathy;  ///< a, L3
    std::vector<EmotionLine> lines;
    int iterations = 0;
    double residual = 0;  ///< RMS distance over all fitted points
    /// A face nearer to apathy than this (in levels of its nearest line, in any direction) reads
    /// as neutral: TrainOptions::neutral_threshold (docs/MODEL.md, "Reading an expression").
    double neutral_threshold = 0.5;

    /// Index of the line for an emotion name, or -1.
    int line_of(const std::string& emotion) const;
    /// Strength on the level scale for line position t: 0 at apathy, level l at the position
    /// where the training level l lies (piecewise linear between), extrapolated beyond the last
    /// level and on the conjugate side (t < 0) with the mean slope (last level / its position).
    double strength_at(int line, double t) const;
    /// Inverse of strength_at.
    double position_at(int line, double strength) const;
    /// Expression coordinates of an emotion at a strength (may be > 4 or < 0).
    Eigen::VectorXd point(int line, double strength) const;
};

/// Fits the pencil by alternating: for fixed a, d_k is the top eigenvector of the scatter of
/// line k about a; for fixed d_k, a solves sum_k n_k (I - d_k d_k^T) a = sum_k (I - d_k d_k^T) sum_l x_kl.
/// `coordinates` is E x L3 (row j = expression j). Converges to a stationary point; the
/// objective never increases. It stops when the objective falls by less than `tolerance` of
/// itself in a sweep (the rank rule, which fits hundreds of folds' stars, asks for 1e-9).
StarStructure fit_pencil_of_lines(const Eigen::MatrixXd& coordinates, const std::vector<ExpressionLabel>& labels, double tolerance = 1e-13);

/// How clearly a face reads as one emotion (reading.hpp's read_expression).
enum class Clarity {
    clear,    ///< close to one line: `emotion` at `strength`
    neutral,  ///< close to apathy (levels_from_apathy below the star's neutral threshold) or nearer the neutral face than any line
    between,  ///< off every line but in the plane of the two nearest: a mix of `emotion` and `second_emotion`
    unclear,  ///< far from every line and from the plane of the two nearest: "no clear emotion"
};
const char* clarity_name(Clarity clarity);

/// Where an expression sits relative to the star.
struct StarReading {
    std::string emotion;         ///< the nearest line's emotion, "" when the star is unavailable
    int line = -1;               ///< that line's index in StarStructure::lines, -1 when unavailable
    double strength = 0;         ///< on the level scale (negative = conjugate side)
    double distance = 0;         ///< distance from that line in expression coordinates
    double apathy_distance = 0;  ///< |x - a|
    /// read_expression: the face's distance from its nearest line over its distance from apathy,
    /// both in the shape (millimetres, not coordinates): 0 on a line, about 1 at right angles to
    /// every line. How well the face lies on the star.
    double off_star = 0;
    /// read_expression: the face's distance from apathy (in any direction) in levels of its
    /// nearest line: below the star's neutral_threshold the face reads as neutral.
    double levels_from_apathy = 0;
    /// read_expression: the person's (scaled) training neutral face explains the face better than any line.
    bool nearer_neutral = false;
    std::string second_emotion;  ///< the next nearest line's emotion
    int second_line = -1;
    double second_strength = 0, second_off_star = 0;
    double pair_off_star = 0;  ///< off the plane of the two nearest lines (same scale as off_star)
    Clarity clarity = Clarity::clear;
    /// Whether off_star, clarity and the second line were measured (read_expression, in the
    /// shape's metric). read_star finds the nearest half-line in expression coordinates only: its
    /// off_star and clarity are placeholders, and the JSON and Python say "not measured".
    bool off_star_measured = false;
};

/// The emotion whose half-line from apathy is nearest to x in expression coordinates, and x's
/// strength along its line. (Fits read through read_expression, in the shape's own metric.)
StarReading read_star(const StarStructure& star, const Eigen::VectorXd& x);

/// What a user reads: "happiness 3.43", "neutral", "between happiness and surprise", or
/// "no clear emotion (nearest happiness, surprise)"; "" without a star.
std::string describe_reading(const StarReading& reading);

}  // namespace apathy
