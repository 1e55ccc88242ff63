// The trained model (core/model/src/model.cpp): its derived parts set only with the HOSVD they
// belong to, and degenerate and extreme data: one person, one expression, identical shapes (a
// centred tensor of rank 0), huge and negative numbers. Each is a clear error or a correct result,
// never a crash, a NaN or a hang.
#include "apathy/dataset.hpp"
#include "apathy/dataset_io.hpp"
#include "apathy/error.hpp"
#include "apathy/experiments.hpp"
#include "apathy/fit.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/model.hpp"
#include "apathy/model_file.hpp"
#include "apathy/planted.hpp"
#include "apathy/pts.hpp"

#include <doctest/doctest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

using namespace apathy;
namespace fs = std::filesystem;

namespace {
PlantedDataset planted(int persons) {
    PlantedSpec spec;
    spec.persons = persons;
    spec.grid = 6;
    spec.person_dims = 3;
    return make_planted_dataset(spec);
}

// Only the expressions listed, in dataset order.
Dataset keep_expressions(const Dataset& data, const std::vector<int>& keep) {
    Dataset out = data;
    out.expressions.clear();
    out.shapes.resize(data.shapes.rows(), static_cast<Eigen::Index>(data.person_count() * keep.size()));
    for (size_t k = 0; k < keep.size(); ++k) {
        out.expressions.push_back(data.expressions[static_cast<size_t>(keep[k])]);
        for (int p = 0; p < data.person_count(); ++p) out.shapes.col(out.column(p, static_cast<int>(k))) = data.shape(p, keep[k]);
    }
    return out;
}

// Every training shape comes back from its own coefficients, to `tolerance` of its size.
void check_reproduces(const Model& m, const Dataset& data, double tolerance) {
    for (int p = 0; p < data.person_count(); ++p)
        for (int e = 0; e < data.expression_count(); ++e) {
            const Eigen::VectorXd shape = m.synthesize(m.person_coefficients(p), m.expression_coefficients(e));
            CHECK((shape - data.shape(p, e)).norm() <= tolerance * data.shape(p, e).norm());
        }
}

bool model_is_finite(const Model& m) {
    return m.hosvd().projected.allFinite() && m.hosvd().person_basis.allFinite() && m.hosvd().expression_basis.allFinite() &&
           m.hosvd().mean_shape.allFinite() && (!m.star().available || m.star().apathy.allFinite());
}

// The planted tensor's full ranks (1 + person_dims persons at most, 1 + 6 emotions), so a
// noise-free dataset is reproduced exactly rather than to the default energy thresholds.
TrainOptions full_ranks(int persons, int expressions) {
    TrainOptions options;
    options.ranks.person_rank = std::min(persons, 4);
    options.ranks.expression_rank = std::min(expressions, 7);
    return options;
}

struct Scratch {
    fs::path path = fs::temp_directory_path() / ("apathy_degenerate_" + std::to_string(::getpid()));
    Scratch() {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Scratch() { fs::remove_all(path); }
    std::string at(const std::string& name) const { return (path / name).string(); }
};
}  // namespace

TEST_CASE("one person: trains at person rank 1, reproduces its shapes and keeps its star, and leave-one-out needs more persons") {
    const PlantedDataset one = planted(1);
    CHECK(train_model(one.data).person_rank() == 1);  // by the default energy rule too
    const Model m = train_model(one.data, full_ranks(1, 25));
    CHECK(m.person_rank() == 1);
    CHECK(model_is_finite(m));
    check_reproduces(m, one.data, 1e-8);  // noise-free planted data: the expression rank holds all of it
    REQUIRE(m.star().available);
    CHECK(m.star().lines.size() == 6);
    // Within the priors' bias (errors are relative to the shape minus the mean, a few mm here).
    const FitResult fit = fit_shape(m, one.data.shape(0, 9), FitMethod::prop2);
    CHECK(fit.relative_error < 0.02);
    EvaluationOptions options;
    CHECK_THROWS_WITH_AS(evaluate(one.data, options), doctest::Contains("at least 3 persons"), InputError);
}

TEST_CASE("one expression: trains at expression rank 1, reproduces its shapes, and says the star is unavailable") {
    const Dataset neutral_only = keep_expressions(planted(6).data, {0});
    CHECK(train_model(neutral_only).expression_rank() == 1);
    const Model m = train_model(neutral_only, full_ranks(6, 1));
    CHECK(m.expression_rank() == 1);
    CHECK(model_is_finite(m));
    check_reproduces(m, neutral_only, 1e-8);
    CHECK_FALSE(m.star().available);
    CHECK(fit_shape(m, neutral_only.shape(3, 0), FitMethod::prop1).relative_error < 0.02);  // the priors' bias
    CHECK_THROWS_WITH_AS(fit_shape(m, neutral_only.shape(3, 0), FitMethod::prop2), doctest::Contains("emotion"), InputError);
    CHECK_THROWS_AS(m.emotion_coefficients("happiness", 2), InputError);
}

TEST_CASE("identical shapes (rank 0 about the mean): a finite model whose every shape is that shape") {
    Dataset same = planted(5).data;
    for (Eigen::Index c = 1; c < same.shapes.cols(); ++c) same.shapes.col(c) = same.shapes.col(0);
    const Model m = train_model(same);
    CHECK(model_is_finite(m));
    CHECK(m.person_rank() == 1);
    CHECK(m.expression_rank() == 1);
    check_reproduces(m, same, 1e-12);
    const Eigen::VectorXd far = m.synthesize(m.person_coefficients(0) * 3, m.expression_coefficients(4) * -2);
    CHECK((far - same.shapes.col(0)).norm() < 1e-9 * same.shapes.col(0).norm());
    for (FitMethod method : {FitMethod::baseline, FitMethod::prop1}) {
        const FitResult fit = fit_shape(m, same.shapes.col(0), method);
        REQUIRE(fit.u2.allFinite());
        REQUIRE(fit.u3.allFinite());
        CHECK((m.synthesize(fit.u2, fit.u3) - same.shapes.col(0)).norm() < 1e-9 * same.shapes.col(0).norm());
    }
    // The round trip through a model file keeps it.
    const Model back = model_from_bytes(model_bytes(m), "identical.npz");
    CHECK((back.synthesize(back.person_coefficients(2), back.expression_coefficients(3)) - same.shapes.col(0)).norm() < 1e-9);
}

TEST_CASE("negative and large coordinates train exactly, and beyond 1e7 every reader and the synthesis give a clear error") {
    PlantedDataset shifted = planted(4);
    shifted.data.shapes.array() -= 2.5e6;  // far from the origin, still a valid face
    const Model m = train_model(shifted.data, full_ranks(4, 25));
    CHECK(model_is_finite(m));
    check_reproduces(m, shifted.data, 1e-9);

    Dataset huge = shifted.data;
    huge.shapes(4, 7) = 3e7;
    CHECK_THROWS_WITH_AS(validate_dataset(huge, "huge"), doctest::Contains("huge: coordinate out of range"), InputError);
    CHECK_THROWS_WITH_AS(m.synthesize(m.person_coefficients(0), m.expression_coefficients(3) * 1e300),
                         doctest::Contains("coefficients are too large"), InputError);
    CHECK_THROWS_AS(m.emotion_coefficients("anger", std::numeric_limits<double>::infinity()), InputError);

    Scratch s;
    std::ofstream(s.at("huge.obj")) << "v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n";
    CHECK_THROWS_WITH_AS(read_obj(s.at("huge.obj")), doctest::Contains("huge.obj:2: vertex coordinate is out of range"), InputError);
    std::ofstream(s.at("overflow.obj")) << "v 0 0 0\nv 1e999 0 0\nv 0 1 0\n";
    CHECK_THROWS_WITH_AS(read_obj_positions(s.at("overflow.obj")), doctest::Contains("overflow.obj:2:"), InputError);
    std::ofstream(s.at("negative.obj")) << "v -1e6 -2.5 -0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\n";
    CHECK(read_obj(s.at("negative.obj")).positions[0] == -1e6);

    CHECK_THROWS_WITH_AS(parse_pts("version: 1\nn_points: 1\n{\n1e12 3\n}\n", "far.pts"),
                         doctest::Contains("far.pts:4: point out of range"), InputError);
    CHECK_THROWS_WITH_AS(parse_pts("version: 1\nn_points: -4\n{\n}\n", "negative.pts"), doctest::Contains("negative.pts:2:"), InputError);
    CHECK_THROWS_WITH_AS(parse_pts("version: 1\nn_points: 99999999999999999999\n{\n}\n", "many.pts"), doctest::Contains("many.pts:2:"),
                         InputError);
    CHECK(parse_pts("version: 1\nn_points: 1\n{\n-20 -7.5\n}\n", "negative.pts")(0, 0) == -20);

    std::ofstream(s.at("manifest.csv")) << "file,person,emotion,level\nnegative.obj,p0,neutral,0\nnegative.obj,p0,anger,-2\n";
    CHECK_THROWS_WITH_AS(read_dataset(s.path.string()), doctest::Contains("manifest.csv:3: level '-2'"), InputError);
    std::ofstream(s.at("manifest.csv"))
        << "file,person,emotion,level\nnegative.obj,p0,neutral,0\nnegative.obj,p0,anger,99999999999999999999\n";
    CHECK_THROWS_WITH_AS(read_dataset(s.path.string()), doctest::Contains("manifest.csv:3: level"), InputError);
}

TEST_CASE("a model's core Gram follows its HOSVD: set_hosvd is the only way to change either") {
    Model model = train_model(planted(8).data);
    Hosvd doubled = model.hosvd();
    doubled.projected *= 2;  // a different core: its Gram is four times the old one
    const Eigen::MatrixXd old_gram = model.core_gram();
    model.set_hosvd(doubled);
    CHECK((model.core_gram() - 4 * old_gram).norm() <= 1e-12 * old_gram.norm());
    // The Gram the folds supply is taken as given, when its size fits.
    const Eigen::MatrixXd given = Eigen::MatrixXd::Identity(old_gram.rows(), old_gram.cols());
    model.set_hosvd(doubled, given);
    CHECK(model.core_gram() == given);
    CHECK_THROWS_AS(model.set_hosvd(doubled, Eigen::MatrixXd::Identity(2, 2)), Error);
    CHECK(model.core_gram() == given);  // a refused HOSVD leaves the model as it was
}

TEST_CASE("the star and the axes are set together and only when they fit the HOSVD") {
    Model model = train_model(planted(6).data);
    REQUIRE(model.star().available);
    REQUIRE(model.pursuit().axes.size() > 0);
    const StarStructure star = model.star();
    const PursuitBasis axes = model.pursuit();
    StarStructure short_apathy = star;
    short_apathy.apathy.conservativeResize(star.apathy.size() - 1);
    CHECK_THROWS_WITH_AS(model.set_star(short_apathy, axes), doctest::Contains("point of apathy"), Error);
    StarStructure missing_expression = star;
    missing_expression.lines[0].expressions.push_back(model.expression_count());
    CHECK_THROWS_WITH_AS(model.set_star(missing_expression, axes), doctest::Contains("missing expression"), Error);
    CHECK_THROWS_AS(model.set_star(StarStructure{}, axes), Error);  // axes about an apathy that is not there
    CHECK(model.star().apathy == star.apathy);                      // refused: the model as it was
    model.set_star(StarStructure{});
    CHECK_FALSE(model.star().available);
    CHECK(model.pursuit().axes.size() == 0);
    CHECK_THROWS_AS(model.apathy_coefficients(), InputError);
    model.set_star(star, axes);
    CHECK(model.apathy_coefficients() == star.apathy);
}
