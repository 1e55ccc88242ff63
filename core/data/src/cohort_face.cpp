// The procedural face of the built-in cohort: a grid over the front of an ellipsoid, shaped by
// smooth anatomical features placed in front-view template coordinates (X right, Y up, mm),
// with the mouth line cut as a slit (duplicated vertices) so the lips can part.
#include "cohort_face.hpp"

#include <algorithm>
#include <cmath>

namespace apathy::cohort {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr int kColumns = 86, kRows = 85;
constexpr double kMaxYaw = 80 * kPi / 180, kMinPitch = -64 * kPi / 180, kMaxPitch = 70 * kPi / 180;

// Grid parameters in [-1, 1] are spread with an odd cubic so vertices crowd where the features
// are (about 1.4 mm apart between the eyes and the mouth, about 4.5 mm at the sides).
double crowd(double s, double strength) { return (s + strength * s * s * s) / (1 + strength); }

// Base surface: a superellipsoid front (flatter than an ellipsoid across the eyes and cheeks)
// whose lower border rises towards the ears along the jaw and whose top is rounded.
Eigen::Vector3d base_point(double u, double v, double& x_front, double& y_front) {
    const double yaw = kMaxYaw * crowd(u, 0.8);
    const double bottom = kMinPitch + 0.45 * std::pow(yaw / kMaxYaw, 2);
    const double top = kMaxPitch - 0.12 * std::pow(yaw / kMaxYaw, 2);
    const double centre = -0.05, s = crowd(v, 0.6);
    const double pitch = s < 0 ? centre + (centre - bottom) * s : centre + (top - centre) * s;
    x_front = kHalfWidth * std::sin(yaw) * std::cos(pitch);
    y_front = kHalfHeight * std::sin(pitch);
    const double z = kDepth * std::pow(std::cos(yaw), 0.65) * std::pow(std::cos(pitch), 0.75);
    return {x_front, y_front, z};
}

// Two triangles per cell, counter-clockwise seen from the front; the cells just below the
// mouth row use the lower-lip copies (`lower_of`, by column), which is what opens the slit.
Eigen::Matrix3Xi grid_triangles(int mouth_row, const std::vector<int>& lower_of) {
    std::vector<Eigen::Vector3i> triangles;
    for (int j = 0; j + 1 < kRows; ++j)
        for (int i = 0; i + 1 < kColumns; ++i) {
            int v00 = j * kColumns + i, v10 = v00 + 1, v01 = v00 + kColumns, v11 = v01 + 1;
            if (j + 1 == mouth_row) {
                if (lower_of[static_cast<size_t>(i)] >= 0) v01 = lower_of[static_cast<size_t>(i)];
                if (lower_of[static_cast<size_t>(i + 1)] >= 0) v11 = lower_of[static_cast<size_t>(i + 1)];
            }
            triangles.emplace_back(v00, v10, v11);
            triangles.emplace_back(v00, v11, v01);
        }
    Eigen::Matrix3Xi faces(3, static_cast<Eigen::Index>(triangles.size()));
    for (size_t f = 0; f < triangles.size(); ++f) faces.col(static_cast<Eigen::Index>(f)) = triangles[f];
    return faces;
}

// Lower-jaw membership (the AU26 rotation's weight): 1 on the lower lip and below, less
// towards the mouth corners (a lens-shaped opening); above the mouth line zero on the upper
// lip, fading out over the cheeks beside the corners (the skin that stretches). It never
// grows from one row to the row above, so the rotation stretches rows and never folds them.
Eigen::VectorXd jaw_weights(const FaceTemplate& t) {
    const int n = static_cast<int>(t.front.cols());
    const int mouth_row = t.mouth_row;
    Eigen::VectorXd jaw(n);
    for (int v = 0; v < n; ++v) {
        const double x = t.front(0, v), y = t.front(1, v), ax = std::abs(x);
        const bool below = v < kRows * kColumns && v / kColumns < mouth_row;
        const double lens = 1 - 0.85 * gauss(ax - kMouthHalfWidth, y - t.mouth_y, 9, 8);
        if (t.lower_lip_copy[static_cast<size_t>(v)] || below)
            jaw[v] = lens;
        else
            jaw[v] = smoothstep(kMouthHalfWidth - 1, kMouthHalfWidth + 14, ax) * (1 - 0.85 * gauss(ax - kMouthHalfWidth, 0, 9, 8)) *
                     (1 - smoothstep(0, 28, y - t.mouth_y));
    }
    return jaw;
}

FaceTemplate build_template() {
    FaceTemplate t;
    t.columns = kColumns;
    t.rows = kRows;
    auto grid_u = [](int i) { return -1 + 2.0 * i / (kColumns - 1); };
    auto grid_v = [](int j) { return -1 + 2.0 * j / (kRows - 1); };
    // The row nearest the mouth line (at the midline) carries the slit.
    int mouth_row = 0;
    double best = 1e9;
    for (int j = 0; j < kRows; ++j) {
        double x, y;
        base_point(0, grid_v(j), x, y);
        if (std::abs(y - kMouthY) < best) best = std::abs(y - kMouthY), mouth_row = j;
    }
    std::vector<Eigen::Vector2d> front;
    std::vector<Eigen::Vector3d> base;
    for (int j = 0; j < kRows; ++j)
        for (int i = 0; i < kColumns; ++i) {
            double x, y;
            base.push_back(base_point(grid_u(i), grid_v(j), x, y));
            front.emplace_back(x, y);
        }
    t.mouth_y = front[static_cast<size_t>(mouth_row * kColumns + kColumns / 2)].y();
    t.mouth_row = mouth_row;
    t.lower_lip_copy.assign(front.size(), 0);

    // Slit: the mouth row's vertices strictly between the corners get a copy for the lower lip.
    std::vector<int> lower_of(static_cast<size_t>(kColumns), -1);
    for (int i = 0; i < kColumns; ++i) {
        const int v = mouth_row * kColumns + i;
        const double x = front[static_cast<size_t>(v)].x();
        if (std::abs(x) >= kMouthHalfWidth) continue;
        const bool corner = std::abs(front[static_cast<size_t>(v - 1)].x()) >= kMouthHalfWidth ||
                            std::abs(front[static_cast<size_t>(v + 1)].x()) >= kMouthHalfWidth;
        if (corner) continue;  // corners stay shared: the lips meet there
        lower_of[static_cast<size_t>(i)] = static_cast<int>(front.size());
        front.push_back(front[static_cast<size_t>(v)]);
        base.push_back(base[static_cast<size_t>(v)]);
        t.lower_lip_copy.push_back(1);
        t.slit_upper.push_back(v);
        t.slit_lower.push_back(lower_of[static_cast<size_t>(i)]);
    }
    const int n = static_cast<int>(front.size());
    t.front.resize(2, n);
    t.base.resize(3, n);
    for (int v = 0; v < n; ++v) {
        t.front.col(v) = front[static_cast<size_t>(v)];
        t.base.col(v) = base[static_cast<size_t>(v)];
    }

    t.faces = grid_triangles(mouth_row, lower_of);

    t.jaw = jaw_weights(t);
    return t;
}

// Height of the nose above the base surface along its midline, mm, by template Y.
double nose_profile(double y, const Anatomy& a) {
    // A longer nose reaches further down; its tip moves, the skin around it does not.
    const double nasion = 31, tip = -7 - 12 * (a.nose_length - 1);
    if (y > nasion + 8) return 0;
    if (y >= tip) {
        const double t = std::max(0.0, (nasion - y) / (nasion - tip));  // 0 at the nasion, 1 at the tip
        return (3.5 + 7 * t * a.nose_bridge + 8 * std::pow(t, 2.2)) * smoothstep(nasion + 8, nasion, y);
    }
    // Under the tip the nose turns back towards the upper lip (columella).
    return (11.5 + 7 * a.nose_bridge) * std::exp(-0.5 * std::pow((y - tip) / 4.5, 2));
}

// Forward (z) relief of the face in template coordinates.
double relief(double x, double y, const Anatomy& a, double mouth_y) {
    const double ax = std::abs(x);
    double z = 0;
    // Forehead and temples: a flatter brow plane, slight hollows at the temples.
    z -= 4 * gauss(ax - 62, y - 40, 10, 18);
    // Brow ridge: an arched bar above the eyes.
    const double brow_y = 46 - 0.004 * x * x;
    z += 6 * std::exp(-0.5 * std::pow((y - brow_y) / 7, 2)) * (1 - smoothstep(38, 62, ax));
    // Eye socket with the eyeball inside it, and almond-shaped lids around the opening.
    const double ex = ax - kEyeX, ey = y - kEyeY;
    z -= 15 * gauss(ex, ey + 1, 17, 13);
    z += 10.5 * gauss(ex, ey, 11, 8.5);
    const double q = ex / 15, inside = std::max(0.0, 1 - q * q);
    const double along = 1 - smoothstep(0.85, 1.15, std::abs(q));  // fades out past the corners
    const double upper = 5.5 * std::pow(inside, 0.7) - 0.6, lower = -4.0 * std::pow(inside, 0.7) + 0.4;
    z += 2.0 * gauss(ex, ey, 6, 5);           // cornea
    z -= 3.0 * gauss(ex, ey - 10, 14, 4);     // hollow between brow and upper lid
    z -= 1.5 * gauss(ex + 2, ey + 9, 12, 3);  // under the lower lid
    z += 1.8 * smoothstep(upper - 0.5, upper + 1.5, ey) * (1 - smoothstep(upper + 4, upper + 8, ey)) * along;
    z += 1.0 * smoothstep(lower + 0.5, lower - 1.0, ey) * (1 - smoothstep(lower - 3, lower - 6, ey)) * along;
    z -= 1.8 * std::exp(-std::pow((ey - upper) / 1.4, 2)) * along;  // lid margins
    z -= 1.3 * std::exp(-std::pow((ey - lower) / 1.4, 2)) * along;
    z -= 0.8 * std::exp(-std::pow((ey - upper - 5.5) / 1.3, 2)) * along;  // upper lid fold
    // Nose: bridge to tip along the midline, a rounded tip, alar wings and nostril openings.
    const double width = 7 * a.nose_width + 3.5 * smoothstep(31, -7, y) * a.nose_width;
    z += nose_profile(y, a) * std::exp(-0.5 * std::pow(x / width, 2));
    z += 3 * gauss(x, y + 5, 6.5 * a.nose_width, 5.5);
    z += 5 * gauss(ax - 12.5 * a.nose_width, y + 8, 5, 4.5);
    z -= 3.5 * gauss(ax - 7 * a.nose_width, y + 12, 3.2, 2.2);
    // Nasolabial folds from the alae towards the mouth corners.
    const double fold = ax - (15 + 0.55 * (-8 - y));
    z += 1.8 * std::exp(-0.5 * std::pow(fold / 4, 2)) * smoothstep(-6, -14, y) * (1 - smoothstep(-40, -55, y));
    // Cheekbones.
    z += 6 * a.cheekbones * gauss(ax - 44, y - 12, 14, 9);
    // Lips: upper and lower lip bulges with a philtrum, and the mouth line between them.
    const double lip = a.lip_thickness;
    const double lip_span = std::pow(std::max(0.0, 1 - std::pow(x / 27, 2)), 0.8);  // lips taper to the corners
    z += 4.5 * lip * lip_span * std::exp(-0.5 * std::pow((y - (mouth_y + 4.5)) / 4.2, 2)) * (1 - 0.2 * gauss(x, 0, 4, 1));
    z -= 1.2 * gauss(x, y - (mouth_y + 14), 2.5, 5);
    z += 5 * lip * lip_span * std::exp(-0.5 * std::pow((y - (mouth_y - 5.5)) / 4.8, 2));
    z -= 1.2 * std::exp(-0.5 * std::pow((y - mouth_y) / 1.3, 2)) * (1 - smoothstep(kMouthHalfWidth - 4, kMouthHalfWidth + 3, ax));
    // Chin, with the groove under the lower lip.
    z += 7 * a.chin * gauss(x, y + 69, 15, 9);
    z -= 2 * gauss(x, y - (mouth_y - 16), 13, 3);
    return z;
}

}  // namespace

const FaceTemplate& face_template() {
    static const FaceTemplate t = build_template();
    return t;
}

Anatomy draw_anatomy(Random& random) {
    Anatomy a;
    a.face_width = clamped_normal(random, 1, 0.05);
    a.face_height = clamped_normal(random, 1, 0.05);
    a.face_depth = clamped_normal(random, 1, 0.05);
    a.jaw_width = clamped_normal(random, 1, 0.07);
    a.chin = clamped_normal(random, 1, 0.2);
    a.nose_length = clamped_normal(random, 1, 0.08);
    a.nose_width = clamped_normal(random, 1, 0.1);
    a.nose_bridge = clamped_normal(random, 1, 0.15);
    a.eye_spacing = clamped_normal(random, 0, 2);
    a.eye_size = clamped_normal(random, 1, 0.08);
    a.brow_height = clamped_normal(random, 0, 2.5);
    a.lip_thickness = clamped_normal(random, 1, 0.15);
    a.cheekbones = clamped_normal(random, 1, 0.2);
    a.low_frequency.resize(3 * 3 * 3);
    for (double& c : a.low_frequency) c = clamped_normal(random, 0, 1);
    return a;
}

Eigen::Matrix3Xd apathy_face(const FaceTemplate& face, const Anatomy& a) {
    const int n = face.vertex_count();
    Eigen::Matrix3Xd out(3, n);
    for (int v = 0; v < n; ++v) {
        double x = face.front(0, v), y = face.front(1, v);
        double z = face.base(2, v) + relief(x, y, a, face.mouth_y);
        // In-plane warps move vertices, not features, so each vertex keeps its anatomical meaning.
        const double ax = std::abs(x), side = std::tanh(x / 8);
        const double eye_region = gauss(ax - kEyeX, y - kEyeY, 20, 16);
        double dx = a.eye_spacing * side * eye_region, dy = 0;
        const double eye_weight = gauss(ax - kEyeX, y - kEyeY, 13, 10);
        dx += (a.eye_size - 1) * (x - (x < 0 ? -kEyeX : kEyeX)) * eye_weight;
        dy += (a.eye_size - 1) * (y - kEyeY) * eye_weight;
        const double nose_band = smoothstep(face.mouth_y + 9, face.mouth_y + 20, y) * (1 - smoothstep(30, 40, y));
        dx += (a.nose_width - 1) * 0.3 * x * std::exp(-0.5 * std::pow(x / 20, 2)) * nose_band;
        dy += a.brow_height * gauss(ax - 28, y - 47, 30, 9);
        dy += (a.lip_thickness - 1) * 0.4 * (y - face.mouth_y) * gauss(x, y - face.mouth_y, 24, 9);
        x += dx;
        y += dy;
        // Overall proportions; the jaw narrows (or widens) the face below the cheekbones.
        const double taper = 1 + (a.jaw_width - 1) * smoothstep(0, -60, y) - 0.12 * smoothstep(-10, -75, y);
        Eigen::Vector3d p(x * a.face_width * taper, y * a.face_height, z * a.face_depth);
        // Smooth low-frequency variation, 3 x 3 cosine modes per axis, amplitude 1.5 mm / (1 + i + j).
        const double u = 0.5 * (face.front(0, v) / kHalfWidth + 1), w = 0.5 * (face.front(1, v) / kHalfHeight + 1);
        const double cu[3] = {1, std::cos(kPi * u), std::cos(2 * kPi * u)};
        const double cw[3] = {1, std::cos(kPi * w), std::cos(2 * kPi * w)};
        for (int axis = 0; axis < 3; ++axis)
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    p[axis] += 1.5 / (1 + i + j) * a.low_frequency[static_cast<size_t>(axis * 9 + i * 3 + j)] * cu[i] * cw[j];
        out.col(v) = p;
    }
    return out;
}

}  // namespace apathy::cohort
