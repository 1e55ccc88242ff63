#include "apathy/atomic_file.hpp"
#include "apathy/dataset.hpp"
#include "apathy/dataset_io.hpp"
#include "apathy/error.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/planted.hpp"
#include "temp_folder.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

using namespace apathy;
namespace fs = std::filesystem;
using apathy::testing::TempFolder;
using apathy::testing::write_text;

namespace {
Dataset small() {
    PlantedSpec spec;
    spec.persons = 3;
    spec.emotions = 2;
    spec.levels = 2;
    spec.grid = 3;
    return make_planted_dataset(spec).data;
}
std::string error_of(const std::string& folder) {
    try {
        read_dataset(folder);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}
}  // namespace

TEST_CASE("dataset write/read round trip") {
    TempFolder t("roundtrip");
    Dataset d = small();
    d.landmarks["ibug68"] = {1, 2, 3};
    write_dataset(d, t.str());
    const Dataset back = read_dataset(t.str());
    CHECK(back.persons == d.persons);
    REQUIRE(back.expressions.size() == d.expressions.size());
    for (size_t j = 0; j < d.expressions.size(); ++j) CHECK(back.expressions[j] == d.expressions[j]);
    CHECK(back.shapes == d.shapes);  // shortest round-trip text is exact
    CHECK(back.faces == d.faces);
    CHECK(back.landmarks == d.landmarks);
}

TEST_CASE("manifest row order does not matter, labels are sorted canonically") {
    TempFolder t("order");
    Dataset d = small();
    write_dataset(d, t.str());
    std::ifstream in(t.path / "manifest.csv");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::reverse(lines.begin() + 1, lines.end());
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    write_text(t.path / "manifest.csv", text);
    const Dataset back = read_dataset(t.str());
    CHECK(back.expressions.front().name() == "neutral_0");
    CHECK(back.expressions.back().name() == "disgust_2");
    CHECK(back.shapes == d.shapes);
}

TEST_CASE("every bad dataset input is one clear error naming the file (and line)") {
    TempFolder t("bad");
    const Dataset d = small();
    auto fresh = [&] {
        fs::remove_all(t.path);
        write_dataset(d, t.str());
    };
    const std::string manifest = (t.path / "manifest.csv").string();

    fresh();
    fs::remove(t.path / "p001_anger_2.obj");
    CHECK(error_of(t.str()) == (t.path / "p001_anger_2.obj").string() + ": file not found (listed in manifest.csv line 9)");

    fresh();
    write_text(t.path / "p002_disgust_1.obj", "v 1 2 3\nv 1 2\nf 1 2 3\n");
    CHECK(error_of(t.str()) == (t.path / "p002_disgust_1.obj").string() + ":2: vertex needs three numbers");

    fresh();
    write_text(t.path / "p000_anger_1.obj", "this is not an obj file\nf 1 2 3\n");
    CHECK(error_of(t.str()).rfind((t.path / "p000_anger_1.obj").string() + ": ", 0) == 0);

    fresh();
    write_text(t.path / "p001_neutral_0.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    CHECK(error_of(t.str()) == (t.path / "p001_neutral_0.obj").string() + ": 3 vertices, expected 9 as in p000_neutral_0.obj");

    fresh();
    write_text(t.path / "p001_anger_1.obj", "v 0 0 0\nv nan 0 0\n");
    CHECK(error_of(t.str()) == (t.path / "p001_anger_1.obj").string() + ":2: vertex coordinate is not finite");
    write_text(t.path / "p001_anger_1.obj", "v 0 0 inf\n");
    CHECK(error_of(t.str()) == (t.path / "p001_anger_1.obj").string() + ":1: vertex coordinate is not finite");

    fresh();
    { std::ofstream(manifest, std::ios::app) << "p000_anger_1.obj,p000,anger,1\n"; }
    CHECK(error_of(t.str()) == manifest + ":17: duplicate shape for person p000, anger_1");

    fresh();
    write_text(manifest, "file,person,emotion,level\np000_neutral_0.obj,p000,neutral,0\np001_anger_1.obj,p001,anger,1\n");
    CHECK(error_of(t.str()) == manifest + ": 2 of 4 shapes missing: p001 neutral_0, p000 anger_1 (complete them, or pass --impute)");

    fresh();
    write_text(manifest, "file,person,emotion,level\n");
    CHECK(error_of(t.str()) == manifest + ": empty manifest (no shapes listed)");
    write_text(manifest, "");
    CHECK(error_of(t.str()) == manifest + ": empty manifest (no header)");

    fresh();
    write_text(manifest, "path,subject,emotion,level\nx.obj,p0,neutral,0\n");
    CHECK(error_of(t.str()) == manifest + ":1: header must be 'file,person,emotion,level'");
    write_text(manifest, "file,person,emotion,level\nx.obj,p0,anger,zero\n");
    CHECK(error_of(t.str()) == manifest + ":2: level 'zero' is not a non-negative integer");
    write_text(manifest, "file,person,emotion,level\nx.obj,p0,neutral\n");
    CHECK(error_of(t.str()) == manifest + ":2: expected 4 fields, found 3");

    fs::remove_all(t.path);
    CHECK(error_of(t.str()) == t.str() + ": dataset folder not found");
    fs::create_directories(t.path);
    CHECK(error_of(t.str()) == manifest + ": file not found");
}

TEST_CASE("binary cache: written on the first read, reused while the sources are unchanged, rebuilt when stale or corrupt") {
    TempFolder t("cache");
    const Dataset data = small();
    write_dataset(data, t.str());
    DatasetReadInfo info;
    const Dataset first = read_dataset(t.str(), {}, &info);
    CHECK_FALSE(info.from_cache);
    CHECK(info.cache_written);
    CHECK(fs::exists(t.path / ".apathy-cache.npz"));
    const Dataset second = read_dataset(t.str(), {}, &info);
    CHECK(info.from_cache);
    CHECK(second.shapes == first.shapes);  // bit for bit
    CHECK(second.faces == first.faces);
    CHECK(second.persons == first.persons);
    CHECK(second.expressions == first.expressions);

    // A changed source (new contents, another size) makes the cache stale.
    Eigen::VectorXd moved = data.shape(1, 2);
    moved[0] += 1.5;
    write_obj((t.path / "p001_anger_2.obj").string(), moved, data.faces, Existing::replace);
    const Dataset third = read_dataset(t.str(), {}, &info);
    CHECK_FALSE(info.from_cache);
    CHECK(info.cache_note == "sources changed since the cache was written");
    CHECK(third.shape(1, data.expressions.size() > 2 ? 2 : 0)[0] == doctest::Approx(moved[0]));
    CHECK(read_dataset(t.str(), {}, &info).shapes == third.shapes);
    CHECK(info.from_cache);

    // A corrupt cache is rebuilt, not trusted.
    write_text(t.path / ".apathy-cache.npz", "PK garbage");  // (the cache is apathy's own: replaced when rebuilt)
    const Dataset fourth = read_dataset(t.str(), {}, &info);
    CHECK_FALSE(info.from_cache);
    CHECK(info.cache_note.find("cache unreadable") == 0);
    CHECK(fourth.shapes == third.shapes);
    CHECK(info.cache_written);

    // Unreadable caches close what they open: reading one many times leaves no descriptor behind.
    auto open_descriptors = [] { return std::distance(fs::directory_iterator("/proc/self/fd"), fs::directory_iterator{}); };
    const auto descriptors_before = open_descriptors();
    for (int i = 0; i < 50; ++i) {
        write_text(t.path / ".apathy-cache.npz", "PK\x05\x06 not a directory");
        read_dataset(t.str(), {}, &info);
        CHECK_FALSE(info.from_cache);
    }
    CHECK(open_descriptors() == descriptors_before);

    DatasetReadOptions no_cache;
    no_cache.use_cache = false;
    read_dataset(t.str(), no_cache, &info);
    CHECK_FALSE(info.from_cache);
    CHECK_FALSE(info.cache_written);
}

TEST_CASE("a file with another topology is refused by name, though its vertex count matches") {
    TempFolder t("topology");
    const Dataset data = small();
    write_dataset(data, t.str());
    Eigen::Matrix3Xi other = data.faces;
    std::swap(other(1, 0), other(2, 0));  // one triangle wound the other way
    write_obj((t.path / "p002_neutral_0.obj").string(), data.shape(2, 0), other, Existing::replace);
    DatasetReadOptions no_cache;
    no_cache.use_cache = false;
    CHECK_THROWS_WITH(read_dataset(t.str(), no_cache), doctest::Contains("p002_neutral_0.obj: faces differ from those of"));
}

TEST_CASE("imputation recovers planted shapes removed from a dataset") {
    PlantedSpec spec;
    spec.persons = 12;
    spec.grid = 8;
    spec.noise = 0.0;
    const Dataset truth = make_planted_dataset(spec).data;
    TempFolder t("impute");
    write_dataset(truth, t.str());
    // Remove five shapes from the manifest (and their files).
    const std::vector<std::pair<int, int>> removed = {{0, 3}, {4, 10}, {7, 0}, {11, 24}, {5, 17}};
    std::ifstream in(t.path / "manifest.csv");
    std::string line, kept;
    while (std::getline(in, line)) {
        bool drop = false;
        for (auto [p, e] : removed)
            drop |= line.rfind(truth.persons[static_cast<size_t>(p)] + "_" + truth.expressions[static_cast<size_t>(e)].name() + ".obj,",
                               0) == 0;
        if (!drop) kept += line + "\n";
    }
    in.close();
    write_text(t.path / "manifest.csv", kept);
    CHECK_THROWS_WITH(read_dataset(t.str()), doctest::Contains("5 of 300 shapes missing"));
    DatasetReadOptions impute;
    impute.impute = true;
    DatasetReadInfo info;
    const Dataset completed = read_dataset(t.str(), impute, &info);
    REQUIRE(info.imputed.size() == 5);
    CHECK_FALSE(info.cache_written);  // the cache only holds complete data
    const double scale = std::sqrt((truth.shapes.colwise() - truth.shapes.rowwise().mean()).squaredNorm() / truth.shapes.cols());
    for (auto [p, e] : removed) {
        const double error = (completed.shape(p, e) - truth.shape(p, e)).norm() / std::sqrt(truth.shapes.rows() / 3.0);
        MESSAGE("imputed " << truth.persons[static_cast<size_t>(p)] << " " << truth.expressions[static_cast<size_t>(e)].name()
                           << ": RMS error " << error << " mm per vertex (shape spread " << scale / std::sqrt(truth.shapes.rows() / 3.0)
                           << ")");
        CHECK(error < 0.01 * scale / std::sqrt(truth.shapes.rows() / 3.0));
    }
}
