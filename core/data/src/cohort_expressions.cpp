// Facial action units (FACS) as smooth displacement fields on the cohort's face, and their
// EMFACS-style combinations into the six emotion prototypes.
#include "cohort_face.hpp"

#include <cmath>

namespace apathy {

int action_unit_index(int au) {
    for (int i = 0; i < kActionUnitCount; ++i)
        if (kActionUnits[static_cast<size_t>(i)] == au) return i;
    return -1;
}

namespace {
Activations prototype(std::initializer_list<std::pair<int, double>> units) {
    Activations a{};
    for (auto [au, weight] : units) a[static_cast<size_t>(action_unit_index(au))] = weight;
    return a;
}
}  // namespace

// After the EMFACS prototypes (Ekman and Friesen): happiness 6+12, sadness 1+4+15(+17),
// surprise 1+2+5B+26, fear 1+2+4+5+7+20+26, anger 4+5+7+23(+24), disgust 9+10+15+16(+17);
// the weights are each unit's activation at full strength, 25 (lips part) where the mouth opens.
const std::map<std::string, Activations>& emotion_prototypes() {
    static const std::map<std::string, Activations> prototypes = {
        {"anger", prototype({{4, 1.0}, {5, 0.6}, {7, 0.8}, {23, 0.8}, {24, 0.5}, {17, 0.3}})},
        {"disgust", prototype({{9, 1.0}, {10, 0.8}, {15, 0.5}, {16, 0.4}, {17, 0.4}, {25, 0.3}})},
        {"fear", prototype({{1, 0.9}, {2, 0.7}, {4, 0.6}, {5, 0.9}, {7, 0.3}, {20, 0.9}, {25, 0.6}, {26, 0.4}})},
        {"happiness", prototype({{6, 0.9}, {12, 1.0}, {25, 0.5}, {26, 0.15}})},
        {"sadness", prototype({{1, 1.0}, {4, 0.6}, {15, 0.9}, {17, 0.5}})},
        {"surprise", prototype({{1, 1.0}, {2, 1.0}, {5, 0.8}, {25, 0.8}, {26, 1.0}})},
    };
    return prototypes;
}

namespace cohort {
namespace {

// Displacement (mm, template scale) of one vertex for one unit at activation 1. x, y are the
// vertex's template front coordinates, jaw its lower-jaw membership (0 upper face, 1 lower).
Eigen::Vector3d unit_displacement(int au, double x, double y, double jaw, double mouth_y) {
    // Lateral motions use a smooth side factor: a sign() would move the two columns next to the
    // midline towards each other by the full amount and fold the triangles between them.
    const double ax = std::abs(x), side = std::tanh(x / 6);
    const double ex = ax - kEyeX, ey = y - kEyeY;
    const double corner = gauss(ax - kMouthHalfWidth, y - mouth_y, 11, 10);  // around each mouth corner
    const double upper_lip = (1 - jaw) * gauss(x, y - (mouth_y + 5), 22, 7);
    const double lower_lip = jaw * gauss(x, y - (mouth_y - 6), 19, 7);
    switch (au) {
        case 1: {  // inner brow raiser
            const double w = gauss(ax - 12, y - 47, 12, 12);
            return {0, 7 * w, 0.8 * w};
        }
        case 2: {  // outer brow raiser
            const double w = gauss(ax - 38, y - 46, 12, 11);
            return {0, 7 * w, 0};
        }
        case 4: {  // brow lowerer: brows down and together, glabella bunches
            const double w = gauss(ax - 20, y - 45, 16, 9);
            return {-5 * side * w, -7 * w, 2.5 * gauss(x, y - 40, 7, 7) + 1.5 * w};
        }
        case 5: {  // upper lid raiser
            const double w = gauss(ex, ey - 6, 12, 3.5);
            return {0, 3 * w, -1.5 * w};
        }
        case 6: {  // cheek raiser: cheeks up, lower lid pushed up
            const double cheek = gauss(ax - 38, y - 8, 15, 11), lid = gauss(ex, ey + 5, 12, 3.5);
            return {0, 4.5 * cheek + 2 * lid, 2 * cheek};
        }
        case 7: {  // lid tightener: lids towards the opening
            return {0, 2.5 * gauss(ex, ey + 5, 11, 3) - 2 * gauss(ex, ey - 6, 11, 3), 0};
        }
        case 9: {  // nose wrinkler: nose sides up, medial brows down
            const double w = gauss(ax - 10, y + 2, 9, 12);
            return {0, 6 * w - 4 * gauss(ax - 8, y - 44, 8, 6), 2.5 * w};
        }
        case 10:  // upper lip raiser
            return {0, 7 * upper_lip, 1.5 * upper_lip};
        case 12:  // lip corner puller: out, up and back
            return {6 * side * corner, 6 * corner, -3 * corner};
        case 15:  // lip corner depressor
            return {-1 * side * corner, -5 * corner, 0};
        case 16:  // lower lip depressor
            return {0, -5 * lower_lip, 1 * lower_lip};
        case 17: {  // chin raiser: chin up, lower lip pushed out
            const double chin = jaw * gauss(x, y + 62, 18, 12);
            return {0, 4 * chin + 1 * lower_lip, 2 * chin + 1.5 * lower_lip};
        }
        case 20:  // lip stretcher
            return {6 * side * corner, -1 * corner, -1 * corner};
        case 23: {  // lip tightener: lips thinned towards the mouth line, corners in
            return {-3 * side * corner, -2.5 * upper_lip + 2.5 * lower_lip, -1.5 * (upper_lip + lower_lip)};
        }
        case 24:  // lip pressor
            return {0, -1.5 * upper_lip + 1.5 * lower_lip, -3 * (upper_lip + lower_lip)};
        case 25:  // lips part
            return {0, 1 * upper_lip - 3 * jaw * gauss(x, y - (mouth_y - 3), 20, 6), 0};
        default:
            return {0, 0, 0};
    }
}

constexpr double kJawDropRadians = 14 * 3.141592653589793 / 180;  // AU26 at activation 1

}  // namespace

const std::vector<Eigen::Matrix3Xd>& action_unit_fields() {
    // Fields depend on the template only; persons scale them by their proportions.
    static const std::vector<Eigen::Matrix3Xd> fields = [] {
        const FaceTemplate& face = face_template();
        std::vector<Eigen::Matrix3Xd> out;
        for (int au : kActionUnits) {
            Eigen::Matrix3Xd field(3, face.vertex_count());
            for (int v = 0; v < face.vertex_count(); ++v)
                field.col(v) = unit_displacement(au, face.front(0, v), face.front(1, v), face.jaw[v], face.mouth_y);
            out.push_back(field);
        }
        return out;
    }();
    return fields;
}

Eigen::Matrix3Xd expressive_face(const FaceTemplate& face, const Anatomy& anatomy, const Eigen::Matrix3Xd& apathy,
                                 const Activations& activations) {
    const int n = face.vertex_count();
    Eigen::Matrix3Xd out = apathy;
    const Eigen::Vector3d scale(anatomy.face_width, anatomy.face_height, anatomy.face_depth);
    const auto& fields = action_unit_fields();
    for (int u = 0; u < kActionUnitCount; ++u) {
        const double a = activations[static_cast<size_t>(u)];
        if (a == 0 || kActionUnits[static_cast<size_t>(u)] == 26) continue;
        out.noalias() += (a * scale).asDiagonal() * fields[static_cast<size_t>(u)];
    }
    // AU26 (jaw drop) rotates the lower jaw about the hinge axis (left-right), each vertex by its
    // jaw membership: the chin and lower lip swing down and back instead of bulging.
    const double drop = activations[static_cast<size_t>(action_unit_index(26))];
    if (drop != 0) {
        const Eigen::Vector2d hinge(kHingeY * anatomy.face_height, kHingeZ * anatomy.face_depth);
        for (int v = 0; v < n; ++v) {
            const double angle = drop * kJawDropRadians * face.jaw[v];
            if (angle == 0) continue;
            const double c = std::cos(angle), s = std::sin(angle);
            const Eigen::Vector2d r(out(1, v) - hinge.x(), out(2, v) - hinge.y());
            // Opening the mouth turns the chin down: a positive angle takes +z towards -y.
            out(1, v) = hinge.x() + c * r.x() - s * r.y();
            out(2, v) = hinge.y() + s * r.x() + c * r.y();
        }
    }
    return out;
}

}  // namespace cohort
}  // namespace apathy
