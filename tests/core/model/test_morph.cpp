#include "apathy/morph.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

using namespace apathy;

TEST_CASE("the morpher gives what synthesize gives, for any person then any expression") {
    PlantedSpec spec;
    spec.persons = 8;
    spec.grid = 9;
    const PlantedDataset planted = make_planted_dataset(spec);
    const Model model = train_model(planted.data);
    Morpher morpher(model);
    for (int p : {0, 5}) {
        morpher.set_person(model.person_coefficients(p));
        for (double s : {0.0, 2.0, -1.0}) {
            const Eigen::VectorXd u3 = model.emotion_coefficients("fear", s);
            morpher.set_expression(u3);
            CHECK((morpher.shape() - model.synthesize(model.person_coefficients(p), u3)).norm() < 1e-9);
            CHECK((morpher.positions().cast<double>() - morpher.shape()).cwiseAbs().maxCoeff() < 1e-3);
        }
    }
}

TEST_CASE("vertex normals of a flat grid point up, of a sphere, outwards") {
    PlantedSpec spec;
    spec.grid = 5;
    Dataset d = make_planted_dataset(spec).data;
    Eigen::VectorXd flat(3 * 25);
    for (int i = 0; i < 25; ++i) flat.segment<3>(3 * i) << i % 5, i / 5, 0.0;
    Eigen::VectorXf normals;
    compute_vertex_normals(flat, d.faces, normals);
    for (int i = 0; i < 25; ++i) CHECK(normals.segment<3>(3 * i).isApprox(Eigen::Vector3f(0, 0, 1), 1e-6f));
    // A dome bulging towards +z: normals tilt away from the centre.
    Eigen::VectorXd dome = flat;
    for (int i = 0; i < 25; ++i) dome[3 * i + 2] = 4 - 0.3 * (std::pow(i % 5 - 2, 2) + std::pow(i / 5 - 2, 2));
    compute_vertex_normals(dome, d.faces, normals);
    CHECK(normals[3 * 0 + 0] < 0);  // corner (0, 0) leans to -x
    CHECK(normals[3 * 24 + 0] > 0);
    CHECK(normals.segment<3>(3 * 12).isApprox(Eigen::Vector3f(0, 0, 1), 1e-5f));
}

TEST_CASE("morph frames: named per target and frame, from the start to the target in equal steps") {
    const Eigen::VectorXd start = Eigen::Vector2d(1, 0), happy = Eigen::Vector2d(0, 2), sad = Eigen::Vector2d(-1, -1);
    const auto plan = morph_frames(start, {{"happiness_4", happy}, {"sadness_4", sad}}, 5, "out", "face1_", "png");
    REQUIRE(plan.size() == 10);
    CHECK(plan[0].file == "out/face1_happiness_4_000.png");
    CHECK(plan[4].file == "out/face1_happiness_4_004.png");
    CHECK(plan[5].file == "out/face1_sadness_4_000.png");
    CHECK(plan[5].target == "sadness_4");
    CHECK(plan[0].expression == start);
    CHECK(plan[4].expression.isApprox(happy));
    CHECK(plan[2].expression.isApprox(0.5 * (start + happy)));
    CHECK(plan[9].expression.isApprox(sad));
}
