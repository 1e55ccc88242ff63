// The ICT-FaceKit importer, on the user's checkout named by ICT_FACEKIT_DIR (CI: the shared
// development copy). Without it these cases say so and check nothing else.
#include "apathy/error.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/model.hpp"
#include "fixtures.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <set>

using namespace apathy;
using apathy::testing::ict_facekit_dir;

TEST_CASE("ICT-FaceKit import: 25 BU-3DFE expressions per person, the kit's 68 landmarks, the same seed the same files") {
    if (!ict_facekit_dir()) {
        MESSAGE("skipped: set ICT_FACEKIT_DIR to an ICT-FaceKit checkout to test the importer");
        return;
    }
    IctImportOptions options;
    options.persons = 4;
    const IctCohort a = import_ict(ict_facekit_dir(), options);
    CHECK(a.data.person_count() == 4);
    CHECK(a.data.expression_count() == 25);
    CHECK(a.data.vertex_count() == 9409);
    CHECK(a.identity_modes >= 1);
    CHECK(a.data.labels.faces.cols() > 15000);
    const std::vector<int>& landmarks = a.data.labels.landmarks.at("ibug68");
    REQUIRE(landmarks.size() == 68);
    CHECK(std::set<int>(landmarks.begin(), landmarks.end()).size() == 68);
    // The nose tip (iBUG 30) is the landmark nearest the viewer, the chin (8) below the eyes.
    const Eigen::VectorXd neutral = a.apathy_shape(0);
    auto z = [&](int i) { return neutral[3 * landmarks[static_cast<size_t>(i)] + 2]; };
    auto y = [&](int i) { return neutral[3 * landmarks[static_cast<size_t>(i)] + 1]; };
    for (int i = 0; i < 68; ++i)
        if (i != 30) CHECK(z(30) >= z(i));
    CHECK(y(8) < y(36));
    // Millimetres: a face is some 10-25 cm tall, not 1-2.5.
    CHECK(y(19) - y(8) > 60);
    CHECK(y(19) - y(8) < 250);
    const IctCohort b = import_ict(ict_facekit_dir(), options);
    CHECK(a.data.coefficients == b.data.coefficients);
    CHECK(a.data.basis == b.data.basis);
    options.seed = 2;
    CHECK(import_ict(ict_facekit_dir(), options).data.coefficients != a.data.coefficients);
    options.region = IctRegion::narrow;
    CHECK(import_ict(ict_facekit_dir(), options).data.vertex_count() == 6706);
}

TEST_CASE("ICT-FaceKit cohort: the star holds and the model recovers each person's apathy better than the neutral") {
    if (!ict_facekit_dir()) {
        MESSAGE("skipped: set ICT_FACEKIT_DIR to an ICT-FaceKit checkout to test the importer");
        return;
    }
    IctImportOptions options;
    options.persons = 12;
    const IctCohort cohort = import_ict(ict_facekit_dir(), options);
    const Model model = train_model(cohort.data);
    REQUIRE(model.star().available);
    double ratio_sum = 0;
    int closer = 0;
    for (int p = 0; p < cohort.data.person_count(); ++p) {
        const Eigen::VectorXd recovered = model.synthesize(model.person_coefficients(p), model.star().apathy);
        const double error = (recovered - cohort.apathy_shape(p)).norm();
        const double neutral = (cohort.data.shape(p, 0) - cohort.apathy_shape(p)).norm();
        ratio_sum += error / neutral;
        closer += error < neutral;
    }
    const double ratio = ratio_sum / cohort.data.person_count();
    MESSAGE("apathy error / neutral distance " << ratio << ", " << closer << " of " << cohort.data.person_count()
                                               << " persons closer to their true apathy; star residual " << model.star().residual);
    CHECK(ratio < 0.5);
    CHECK(closer == cohort.data.person_count());
}

TEST_CASE("ICT-FaceKit import: a recipe naming a missing shape, a bad recipe and a folder that is not a kit are clear errors") {
    CHECK_THROWS_WITH_AS(import_ict("/nonexistent-kit", {}), "/nonexistent-kit: not an ICT-FaceKit checkout (no FaceXModel/ folder)",
                         InputError);
    CHECK_THROWS_WITH_AS(parse_recipe("{\"units\": {}, \"emotions\": {\"joy\": {}}}", "r.json"),
                         "r.json: emotion 'joy' is not one of the six BU-3DFE emotions", InputError);
    CHECK_THROWS_WITH_AS(parse_recipe("{\"units\": {\"AU1\": {\"x\": 1}}, \"emotions\": {\"anger\": {\"AU9\": 1}}}", "r.json"),
                         "r.json: emotion anger uses unit AU9, which 'units' does not define", InputError);
    CHECK_THROWS_WITH_AS(parse_recipe("not json", "r.json"), doctest::Contains("r.json: not a valid recipe"), InputError);
    CHECK(default_recipe().emotions.size() == 6);
    if (!ict_facekit_dir()) {
        MESSAGE("skipped the kit part: set ICT_FACEKIT_DIR");
        return;
    }
    IctImportOptions options;
    options.persons = 2;
    options.recipe = default_recipe();
    options.recipe.source = "mine.json";
    options.recipe.units["AU12"]["mouthGrin_L"] = 1;
    CHECK_THROWS_WITH_AS(import_ict(ict_facekit_dir(), options), doctest::Contains("mine.json: names shape 'mouthGrin_L', which"),
                         InputError);
}
