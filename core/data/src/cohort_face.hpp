#pragma once
// Internal to the built-in cohort: the face template (grid topology with a mouth slit) and
// the geometry of a person's face at apathy. Not installed; see cohort.hpp for the API.
#include "apathy/cohort.hpp"
#include "apathy/random.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace apathy::cohort {

// Template proportions (mm): half width, half height and depth of the base ellipsoid, and
// where the mouth line and the eyes sit in front-view coordinates (X right, Y up).
constexpr double kHalfWidth = 73, kHalfHeight = 98, kDepth = 88;
constexpr double kMouthY = -35, kMouthHalfWidth = 24;
constexpr double kEyeX = 32, kEyeY = 30;
// Where the jaw hinge sits (Y, Z in mm, scaled by the person's height and depth): behind the
// cheeks at ear level.
constexpr double kHingeY = 2, kHingeZ = -35;

struct FaceTemplate {
    int columns = 0, rows = 0;
    Eigen::Matrix2Xd front;            ///< template front-view coordinates (X, Y), mm, per vertex
    Eigen::Matrix3Xd base;             ///< base ellipsoid point (mm) per vertex
    std::vector<char> lower_lip_copy;  ///< 1 for the duplicated vertices on the lower side of the mouth slit
    Eigen::VectorXd jaw;               ///< membership of the lower jaw in [0, 1] (rotates with AU26)
    Eigen::Matrix3Xi faces;
    double mouth_y = kMouthY;  ///< Y of the grid row that carries the mouth slit, at the midline
    int mouth_row = 0;
    std::vector<int> slit_upper, slit_lower;  ///< the slit's vertex pairs, left to right
    int vertex_count() const { return static_cast<int>(front.cols()); }
    int grid_vertex(int column, int row) const { return row * columns + column; }
};

/// The template, built once.
const FaceTemplate& face_template();

/// Draws a person's anatomy from the distributions documented in cohort.hpp.
Anatomy draw_anatomy(Random& random);

/// A person's face with every action unit at zero (3 x N, mm).
Eigen::Matrix3Xd apathy_face(const FaceTemplate& face, const Anatomy& anatomy);

/// Each action unit's displacement field at activation 1 (3 x N, template scale), in
/// kActionUnits order; AU26's entry is zero (the jaw drop is a rotation, see expressive_face).
const std::vector<Eigen::Matrix3Xd>& action_unit_fields();

/// A person's face with activations applied to their apathy face (3 x N, mm).
Eigen::Matrix3Xd expressive_face(const FaceTemplate& face, const Anatomy& anatomy, const Eigen::Matrix3Xd& apathy,
                                 const Activations& activations);

/// Vertex indices of the 68-point iBUG / Multi-PIE markup and of the 83 BU-3DFE points.
LandmarkSets face_landmarks(const FaceTemplate& face);

/// A normal draw clipped at 2.5 standard deviations (every distribution of the cohort).
inline double clamped_normal(Random& random, double mean, double sd) { return mean + sd * std::max(-2.5, std::min(2.5, random.normal())); }

/// Smooth helpers shared by the face and its action units.
inline double gauss(double dx, double dy, double sx, double sy) {
    const double e = 0.5 * (dx * dx / (sx * sx) + dy * dy / (sy * sy));
    return e > 30 ? 0.0 : std::exp(-e);  // below 1e-13: not worth an exp
}
inline double smoothstep(double edge0, double edge1, double x) {
    double t = (x - edge0) / (edge1 - edge0);
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return t * t * (3 - 2 * t);
}

}  // namespace apathy::cohort
