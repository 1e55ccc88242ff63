// Landmarks of the built-in cohort: the 68-point iBUG / Multi-PIE markup and the 83 BU-3DFE
// points, as the template vertices nearest to anatomical positions in front view. Point order
// follows each markup (image left = the subject's right first, as in iBUG).
#include "cohort_face.hpp"

#include <cmath>
#include <limits>

namespace apathy::cohort {
namespace {

struct Point {
    double x, y;
};

// The vertex nearest (x, y) in front view among the front-facing grid vertices (not the
// lower-lip copies: inner-lip points choose their side explicitly).
int nearest_vertex(const FaceTemplate& face, Point p) {
    int best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int v = 0; v < face.rows * face.columns; ++v) {
        if (face.base(2, v) < 0.2 * kDepth) continue;
        const double d = std::hypot(face.front(0, v) - p.x, face.front(1, v) - p.y);
        if (d < best_distance) best_distance = d, best = v;
    }
    return best;
}

int nearest_on_slit(const FaceTemplate& face, double x, bool lower) {
    const auto& side = lower ? face.slit_lower : face.slit_upper;
    int best = side.front();
    for (int v : side)
        if (std::abs(face.front(0, v) - x) < std::abs(face.front(0, best) - x)) best = v;
    return best;
}

double brow_y(double x) { return 48 - 0.004 * x * x; }
double upper_lid(double x) {
    const double q = (std::abs(x) - kEyeX) / 15;
    return kEyeY + 5.5 * std::pow(std::max(0.0, 1 - q * q), 0.7) - 0.6;
}
double lower_lid(double x) {
    const double q = (std::abs(x) - kEyeX) / 15;
    return kEyeY - 4.0 * std::pow(std::max(0.0, 1 - q * q), 0.7) + 0.4;
}
// The face outline from the subject's right temple, round the chin, to the left temple.
Point contour(double t /* 0..1 */) {
    const double angle = 3.141592653589793 * t;
    return {-66 * std::cos(angle), 25 - 103 * std::pow(std::sin(angle), 1.3)};
}

// The iBUG 68 points on the template: jaw contour, brows, nose, eyes, lips (outer, then inner).
std::vector<int> ibug68_vertices(const FaceTemplate& face) {
    const double m = face.mouth_y;
    auto at = [&](double x, double y) { return nearest_vertex(face, {x, y}); };
    const double right = -kEyeX, left = kEyeX;
    std::vector<int> ibug;
    for (int k = 0; k <= 16; ++k) {  // 0-16 jaw contour
        const Point p = contour(k / 16.0);
        ibug.push_back(at(p.x, p.y));
    }
    for (double x : {-50.0, -41.0, -32.0, -23.0, -14.0}) ibug.push_back(at(x, brow_y(x)));     // 17-21
    for (double x : {14.0, 23.0, 32.0, 41.0, 50.0}) ibug.push_back(at(x, brow_y(x)));          // 22-26
    for (double y : {31.0, 21.0, 10.0, -5.0}) ibug.push_back(at(0, y));                        // 27-30 nose bridge
    for (double x : {-11.0, -6.0, 0.0, 6.0, 11.0}) ibug.push_back(at(x, x == 0 ? -14 : -13));  // 31-35 nose base
    for (Point p : std::initializer_list<Point>{{right - 15, kEyeY},
                                                {right - 5, upper_lid(right - 5)},
                                                {right + 5, upper_lid(right + 5)},
                                                {right + 15, kEyeY},
                                                {right + 5, lower_lid(right + 5)},
                                                {right - 5, lower_lid(right - 5)}})
        ibug.push_back(at(p.x, p.y));  // 36-41 right eye
    for (Point p : std::initializer_list<Point>{{left - 15, kEyeY},
                                                {left - 5, upper_lid(left - 5)},
                                                {left + 5, upper_lid(left + 5)},
                                                {left + 15, kEyeY},
                                                {left + 5, lower_lid(left + 5)},
                                                {left - 5, lower_lid(left - 5)}})
        ibug.push_back(at(p.x, p.y));  // 42-47 left eye
    for (Point p : std::initializer_list<Point>{{-kMouthHalfWidth, m},
                                                {-15, m + 5},
                                                {-6, m + 8},
                                                {0, m + 7.5},
                                                {6, m + 8},
                                                {15, m + 5},
                                                {kMouthHalfWidth, m},
                                                {15, m - 7},
                                                {6, m - 10},
                                                {0, m - 10.5},
                                                {-6, m - 10},
                                                {-15, m - 7}})
        ibug.push_back(at(p.x, p.y));                                                   // 48-59 outer lips
    ibug.push_back(at(-kMouthHalfWidth + 3, m));                                        // 60 inner corner
    for (double x : {-8.0, 0.0, 8.0}) ibug.push_back(nearest_on_slit(face, x, false));  // 61-63 upper inner lip
    ibug.push_back(at(kMouthHalfWidth - 3, m));                                         // 64 inner corner
    for (double x : {8.0, 0.0, -8.0}) ibug.push_back(nearest_on_slit(face, x, true));   // 65-67 lower inner lip

    return ibug;
}

// BU-3DFE's 83: eyes (8 each), brows (10 each), nose (12), mouth (20), face contour (15).
std::vector<int> bu3dfe83_vertices(const FaceTemplate& face) {
    const double m = face.mouth_y;
    auto at = [&](double x, double y) { return nearest_vertex(face, {x, y}); };
    const double right = -kEyeX, left = kEyeX;
    std::vector<int> bu;
    for (double cx : {left, right}) {
        bu.push_back(at(cx - 15, kEyeY));
        for (double dx : {-8.0, 0.0, 8.0}) bu.push_back(at(cx + dx, upper_lid(cx + dx)));
        bu.push_back(at(cx + 15, kEyeY));
        for (double dx : {8.0, 0.0, -8.0}) bu.push_back(at(cx + dx, lower_lid(cx + dx)));
    }
    for (double sign : {1.0, -1.0}) {
        for (double x : {14.0, 23.0, 32.0, 41.0, 50.0}) bu.push_back(at(sign * x, brow_y(x) + 3));
        for (double x : {50.0, 41.0, 32.0, 23.0, 14.0}) bu.push_back(at(sign * x, brow_y(x) - 3));
    }
    for (Point p : std::initializer_list<Point>{
             {-7, 25}, {-9, 10}, {-12, -2}, {-15, -9}, {-11, -13}, {-5, -14}, {5, -14}, {11, -13}, {15, -9}, {12, -2}, {9, 10}, {7, 25}})
        bu.push_back(at(p.x, p.y));
    for (Point p : std::initializer_list<Point>{{-kMouthHalfWidth, m},
                                                {-17, m + 4},
                                                {-9, m + 7.5},
                                                {0, m + 7},
                                                {9, m + 7.5},
                                                {17, m + 4},
                                                {kMouthHalfWidth, m},
                                                {17, m - 6},
                                                {9, m - 9.5},
                                                {0, m - 10.5},
                                                {-9, m - 9.5},
                                                {-17, m - 6}})
        bu.push_back(at(p.x, p.y));
    for (double x : {-14.0, -6.0, 6.0, 14.0}) bu.push_back(nearest_on_slit(face, x, false));
    for (double x : {14.0, 6.0, -6.0, -14.0}) bu.push_back(nearest_on_slit(face, x, true));
    for (int k = 0; k < 15; ++k) {
        const Point p = contour(k / 14.0);
        bu.push_back(at(p.x, p.y));
    }
    return bu;
}

}  // namespace

LandmarkSets face_landmarks(const FaceTemplate& face) { return {{"ibug68", ibug68_vertices(face)}, {"bu3dfe83", bu3dfe83_vertices(face)}}; }

}  // namespace apathy::cohort
