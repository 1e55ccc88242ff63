// The built-in real face: the committed asset (its checksum, its contents against the kit it
// came from), the cohort drawn from it, the factored training against the dense one, and the
// ground truth the trained model must find.
#include "apathy/error.hpp"
#include "apathy/face_kit.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/model.hpp"
#include "apathy/npz.hpp"
#include "fixtures.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <map>
#include <set>

using namespace apathy;
using apathy::testing::ict_facekit_dir;

namespace {

uint64_t fnv1a(const std::string& bytes) {
    uint64_t hash = 1469598103934665603ull;
    for (unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
    return hash;
}

// Largest difference of two matrices relative to the larger's largest entry.
double largest_relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    REQUIRE(a.rows() == b.rows());
    REQUIRE(a.cols() == b.cols());
    return (a - b).cwiseAbs().maxCoeff() / std::max(a.cwiseAbs().maxCoeff(), 1e-300);
}

}  // namespace

TEST_CASE("built-in face asset: the committed bytes, as recorded in assets/ict/README.md") {
    const std::string bytes = builtin_face_asset_bytes();
    MESSAGE("assets/ict/face.npz: " << bytes.size() << " bytes, FNV-1a 64 " << std::hex << fnv1a(bytes));
    CHECK(bytes.size() == 2692766);
    CHECK(fnv1a(bytes) == 2264486184317246743ull);
}

TEST_CASE("built-in face asset: the head's parts, the kit's shapes and landmarks") {
    const FaceKit& face = builtin_face();
    CHECK(face.vertex_count() == 24591);
    CHECK(face.identity_names.size() == 20);
    CHECK(face.shape_names.size() == 57);
    CHECK(face.faces.cols() == 48836);
    CHECK(face.face_uv.cols() == face.faces.cols());
    CHECK(face.uv.minCoeff() >= 0.0);
    CHECK(face.uv.maxCoeff() <= 8.0);  // the kit's UDIM layout: one unit tile per part group
    // Every part is there, in the kit's vertex ranges: teeth [17039:21450], the eyes after them.
    std::map<std::string, int> count;
    for (int part : face.parts.of_vertex) ++count[face.parts.names[static_cast<size_t>(part)]];
    for (const char* part : {"skin", "lips", "mouth", "eye_socket", "gums", "teeth", "sclera", "iris", "pupil"})
        CHECK_MESSAGE(count[part] > 0, part);
    CHECK(count["teeth"] == 4412);
    CHECK(count["gums"] == 2977);
    CHECK(count["mouth"] == 2046);
    CHECK(count["sclera"] + count["iris"] + count["pupil"] == 2 * 1570);
    CHECK(face.parts.of_vertex[17039] == face.parts.of_vertex[21450]);
    // The lips hold the lip contour's landmarks, and no other.
    const std::vector<int> lips = face.parts.vertices_of("lips");
    const std::set<int> lip_set(lips.begin(), lips.end());
    for (int k = 48; k < 68; ++k) CHECK_MESSAGE(lip_set.count(face.landmarks[static_cast<size_t>(k)]), "landmark " << k);
    for (int k = 0; k < 48; ++k) CHECK_FALSE(lip_set.count(face.landmarks[static_cast<size_t>(k)]));
    // The lower teeth move with the jaw.
    const int jaw = face.shape_index("jawOpen", "test");
    CHECK(face.shapes.col(jaw).middleRows(3 * 17039, 3 * 4412).cwiseAbs().maxCoeff() > 5);
}

TEST_CASE("built-in face asset: equal to the kit it was built from, to its stated resolution, and rebuilt byte for byte") {
    if (!ict_facekit_dir()) {
        MESSAGE("skipped: set ICT_FACEKIT_DIR to an ICT-FaceKit checkout to compare the asset with the kit");
        return;
    }
    const FaceKit kit = read_facekit(ict_facekit_dir(), IctRegion::head);
    const FaceKit& face = builtin_face();
    CHECK((kit.neutral - face.neutral).cwiseAbs().maxCoeff() <= kAssetNeutralMm / 2 + 1e-9);
    CHECK((kit.identity - face.identity).cwiseAbs().maxCoeff() <= kAssetDisplacementMm / 2 + 1e-9);
    CHECK((kit.shapes - face.shapes).cwiseAbs().maxCoeff() <= kAssetDisplacementMm / 2 + 1e-9);
    CHECK(kit.faces == face.faces);
    CHECK(kit.landmarks == face.landmarks);
    CHECK(build_face_asset(ict_facekit_dir()) == builtin_face_asset_bytes());
}

TEST_CASE("factored training equals dense training on a small real-face cohort (1e-9)") {
    const IctCohort cohort = draw_face_cohort(builtin_face(), builtin_cohort_options(6, 3));
    TrainOptions options;
    options.ranks.expression_rank = 7;
    const Model factored = train_model(cohort.data, options);
    const Model dense = train_model(cohort.data.dense(), options);
    REQUIRE(factored.person_rank() == dense.person_rank());
    REQUIRE(factored.expression_rank() == dense.expression_rank());
    CHECK(largest_relative_difference(factored.hosvd().mean_shape, dense.hosvd().mean_shape) < 1e-9);
    CHECK(largest_relative_difference(factored.hosvd().person_basis, dense.hosvd().person_basis) < 1e-9);
    CHECK(largest_relative_difference(factored.hosvd().expression_basis, dense.hosvd().expression_basis) < 1e-9);
    CHECK(largest_relative_difference(factored.hosvd().projected, dense.hosvd().projected) < 1e-9);
    CHECK(largest_relative_difference(factored.hosvd().expression_spectrum, dense.hosvd().expression_spectrum) < 1e-9);
    CHECK(std::abs(factored.hosvd().total_energy - dense.hosvd().total_energy) < 1e-9 * dense.hosvd().total_energy);
    REQUIRE(factored.star().available);
    CHECK(largest_relative_difference(factored.star().apathy, dense.star().apathy) < 1e-9);
    CHECK(factored.parts.of_vertex == builtin_face().parts.of_vertex);
}

TEST_CASE("builtin cohort: 100 x 25 real-face shapes, and the trained model finds each person's true apathy") {
    const IctCohort cohort = builtin_cohort();
    CHECK(cohort.data.person_count() == 100);
    CHECK(cohort.data.expression_count() == 25);
    CHECK(cohort.data.vertex_count() == 24591);
    CHECK(cohort.data.labels.landmarks.at("ibug68").size() == 68);
    const Model model = train_on_data("builtin");
    REQUIRE(model.star().available);
    CHECK(model.person_rank() == kBuiltinPersonRank);  // as cross-validation chose them (test_rank_selection.cpp)
    CHECK(model.expression_rank() == kBuiltinExpressionRank);
    double ratio_sum = 0, worst = 0;
    int closer = 0;
    for (int p = 0; p < cohort.data.person_count(); ++p) {
        const Eigen::VectorXd recovered = model.synthesize(model.person_coefficients(p), model.star().apathy);
        const double error = (recovered - cohort.apathy_shape(p)).norm();
        const double neutral = (cohort.data.shape(p, 0) - cohort.apathy_shape(p)).norm();
        REQUIRE(neutral > 0);  // the neutral is not apathy
        ratio_sum += error / neutral;
        worst = std::max(worst, error / neutral);
        closer += error < neutral;
    }
    const double ratio = ratio_sum / cohort.data.person_count();
    MESSAGE("builtin: apathy error / neutral distance mean " << ratio << ", worst " << worst << "; " << closer
                                                             << " of 100 persons closer to their true apathy than their neutral is");
    CHECK(closer == 100);
    CHECK(ratio <= 0.25);  // the cross-validated ranks' target (docs/MODEL.md); 0.12 as measured
    // Each emotion's level-4 shape moves the face visibly from apathy (mean over vertices > 0.3 mm).
    for (const auto& line : model.star().lines) {
        const Eigen::VectorXd apathy = model.synthesize(model.person_coefficients(0), model.star().apathy);
        const Eigen::VectorXd full = model.synthesize(model.person_coefficients(0), model.emotion_coefficients(line.emotion, 4));
        CHECK_MESSAGE((full - apathy).norm() / std::sqrt(model.vertex_count()) > 0.3, line.emotion);
    }
}
