// BU-3DFE and FaceWarehouse folders, written as those databases lay them out from planted data
// whose every shape is known.
#include "apathy/dataset_io.hpp"
#include "apathy/error.hpp"
#include "apathy/fit.hpp"
#include "apathy/layouts.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/model.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace apathy;
namespace fs = std::filesystem;

namespace {

struct Folder {
    fs::path path;
    explicit Folder(const std::string& name) : path(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Folder() { fs::remove_all(path); }
};

const char* code_of(const std::string& emotion) {
    static const std::map<std::string, std::string> codes = {{"neutral", "NE"},   {"anger", "AN"},   {"disgust", "DI"}, {"fear", "FE"},
                                                             {"happiness", "HA"}, {"sadness", "SA"}, {"surprise", "SU"}};
    return codes.at(emotion).c_str();
}

// Planted data on a 10 x 10 grid, of which the first 83 points are the "feature points".
Dataset planted_points() {
    PlantedSpec spec;
    spec.persons = 6;
    spec.grid = 10;
    Dataset d = make_planted_dataset(spec).data;
    d.shapes = Eigen::MatrixXd(d.shapes.topRows(3 * 83));
    d.faces.resize(3, 0);
    d.persons = {"F0001", "F0002", "F0003", "M0001", "M0002", "M0003"};
    return d;
}

void write_bu3dfe(const Dataset& d, const fs::path& root, bool with_index) {
    for (int p = 0; p < d.person_count(); ++p) {
        fs::create_directories(root / d.persons[static_cast<size_t>(p)]);
        for (int e = 0; e < d.expression_count(); ++e) {
            const ExpressionLabel& l = d.expressions[static_cast<size_t>(e)];
            char name[64];
            std::snprintf(name, sizeof name, "%s_%s%02dWH_F3D.bnd", d.persons[static_cast<size_t>(p)].c_str(), code_of(l.emotion), l.level);
            std::ofstream out(root / d.persons[static_cast<size_t>(p)] / name);
            out.precision(17);
            for (int i = 0; i < 83; ++i) {
                if (with_index) out << 1000 + 7 * i << " ";
                out << d.shape(p, e)[3 * i] << " " << d.shape(p, e)[3 * i + 1] << " " << d.shape(p, e)[3 * i + 2] << "\n";
            }
        }
    }
}

}  // namespace

TEST_CASE("BU-3DFE: the database's folders and .bnd names read as a points-only dataset, trained and fitted") {
    const Dataset truth = planted_points();
    for (const bool with_index : {false, true}) {
        Folder f("apathy_bu3dfe");
        write_bu3dfe(truth, f.path, with_index);
        CHECK(detect_layout(f.path.string()) == DatasetLayout::bu3dfe);
        const Dataset d = read_any_dataset(f.path.string());
        CHECK(d.persons == truth.persons);
        CHECK(d.expressions == truth.expressions);
        CHECK(d.vertex_count() == 83);
        CHECK(d.faces.cols() == 0);
        CHECK((d.shapes - truth.shapes).cwiseAbs().maxCoeff() < 1e-12);
        CHECK(d.landmarks.at("bu3dfe83").size() == 83);
        TrainOptions options;
        options.ranks.person_rank = 5;
        options.ranks.expression_rank = 7;
        const Model m = train_model(d, options);
        CHECK(m.star().available);
        const FitResult fit = fit_shape(m, d.shape(2, m.expression_index("surprise_3")), FitMethod::prop1);
        CHECK(m.star().lines[static_cast<size_t>(fit.reading.line)].emotion == "surprise");
    }
}

TEST_CASE("BU-3DFE: bad names, bad point files and missing scans are one clear error each") {
    const Dataset truth = planted_points();
    Folder f("apathy_bu3dfe_bad");
    write_bu3dfe(truth, f.path, false);
    const fs::path scan = f.path / "F0002" / "F0002_HA03WH_F3D.bnd";
    { std::ofstream(scan) << "1 2 3\n4 five 6\n"; }
    CHECK_THROWS_WITH_AS(read_any_dataset(f.path.string()), (scan.string() + ":2: expected numbers ('x y z' or 'index x y z')").c_str(),
                         InputError);
    { std::ofstream(scan) << "1 2 3\n"; }
    CHECK_THROWS_WITH_AS(read_any_dataset(f.path.string()), (scan.string() + ": 1 points, a BU-3DFE landmark file has 83").c_str(),
                         InputError);
    fs::remove(scan);
    CHECK_THROWS_WITH_AS(read_any_dataset(f.path.string()), doctest::Contains("1 of 150 shapes missing: F0002 happiness_3"), InputError);
    DatasetReadOptions impute;
    impute.impute = true;
    CHECK(read_any_dataset(f.path.string(), impute).person_count() == 6);
    std::ofstream(f.path / "F0002" / "F0002_XX01WH_F3D.bnd") << "1 2 3\n";
    CHECK_THROWS_WITH_AS(read_any_dataset(f.path.string()), doctest::Contains("unknown expression code XX"), InputError);
    fs::remove(f.path / "F0002" / "F0002_XX01WH_F3D.bnd");
    std::ofstream(f.path / "F0002" / "happy.bnd") << "1 2 3\n";
    CHECK_THROWS_WITH_AS(read_any_dataset(f.path.string()), doctest::Contains("happy.bnd: not a BU-3DFE name"), InputError);
    CHECK_THROWS_WITH_AS(detect_layout((f.path / "F0001").string()), doctest::Contains("not a dataset"), InputError);
}

TEST_CASE("FaceWarehouse: Tester_*/Blendshape/shape_k.obj read with their own labels, and the star says it is unavailable") {
    PlantedSpec spec;
    spec.persons = 5;
    spec.grid = 6;
    const Dataset planted = make_planted_dataset(spec).data;
    Folder f("apathy_facewarehouse");
    const int shapes = 10;  // shape_0 (neutral) .. shape_9
    for (int p = 0; p < planted.person_count(); ++p) {
        const fs::path blend = f.path / ("Tester_" + std::to_string(p + 1)) / "Blendshape";
        fs::create_directories(blend);
        for (int k = 0; k < shapes; ++k)
            write_obj((blend / ("shape_" + std::to_string(k) + ".obj")).string(), planted.shape(p, k), planted.faces);
    }
    CHECK(detect_layout(f.path.string()) == DatasetLayout::facewarehouse);
    const Dataset d = read_any_dataset(f.path.string());
    CHECK(d.person_count() == 5);
    REQUIRE(d.expression_count() == shapes);
    CHECK(d.expressions[0].is_neutral());
    CHECK(d.expressions[9].name() == "blendshape09_0");
    CHECK(d.faces == planted.faces);
    CHECK((d.shape(3, 7) - planted.shape(3, 7)).norm() < 1e-9);
    const Model m = train_model(d);
    CHECK_FALSE(m.star().available);
    const FitResult fit = fit_shape(m, d.shape(1, 4), FitMethod::prop1);
    CHECK(fit.reading.line == -1);  // no emotion lines to read
    CHECK_THROWS_AS(fit_shape(m, d.shape(1, 4), FitMethod::prop2), InputError);
    // Another topology in one file is refused by name.
    Eigen::Matrix3Xi other = planted.faces;
    std::swap(other(1, 0), other(2, 0));
    const fs::path odd = f.path / "Tester_2" / "Blendshape" / "shape_3.obj";
    write_obj(odd.string(), planted.shape(1, 3), other, Existing::replace);
    CHECK_THROWS_WITH_AS(read_any_dataset(f.path.string()), doctest::Contains((odd.string() + ": faces differ").c_str()), InputError);
}
