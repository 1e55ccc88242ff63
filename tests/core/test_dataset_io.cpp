#include "apathy/atomic_file.hpp"
#include "apathy/dataset.hpp"
#include "apathy/error.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>

using namespace apathy;
namespace fs = std::filesystem;

namespace {
struct TempFolder {
    fs::path path;
    explicit TempFolder(const std::string& name) : path(fs::temp_directory_path() / ("apathy_test_" + name)) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempFolder() { fs::remove_all(path); }
    std::string str() const { return path.string(); }
};
Dataset small() {
    PlantedSpec spec;
    spec.persons = 3;
    spec.emotions = 2;
    spec.levels = 2;
    spec.grid = 3;
    return make_planted_dataset(spec).data;
}
void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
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
    {
        std::ofstream(manifest, std::ios::app) << "p000_anger_1.obj,p000,anger,1\n";
    }
    CHECK(error_of(t.str()) == manifest + ":17: duplicate shape for person p000, anger_1");

    fresh();
    write_text(manifest, "file,person,emotion,level\np000_neutral_0.obj,p000,neutral,0\np001_anger_1.obj,p001,anger,1\n");
    CHECK(error_of(t.str()) == manifest + ": person p000 has no anger_1 (every person needs every expression)");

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

TEST_CASE("OBJ reader: polygons are triangulated, points-only files have no faces") {
    TempFolder t("obj");
    write_text(t.path / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    const Mesh quad = read_obj((t.path / "quad.obj").string());
    CHECK(quad.vertex_count() == 4);
    CHECK(quad.faces.cols() == 2);
    write_text(t.path / "points.obj", "# landmarks\nv 0 0 0\nv 1 2 3\n");
    const Mesh points = read_obj((t.path / "points.obj").string());
    CHECK(points.vertex_count() == 2);
    CHECK(points.faces.cols() == 0);
    CHECK(points.positions[5] == 3);
}

TEST_CASE("atomic writes leave no temporary file and report unwritable folders") {
    TempFolder t("atomic");
    const std::string path = (t.path / "out.txt").string();
    write_file_atomically(path, "first");
    write_file_atomically(path, "second");
    CHECK(read_file(path) == "second");
    int files = 0;
    for (const auto& entry : fs::directory_iterator(t.path)) files += entry.is_regular_file();
    CHECK(files == 1);
    CHECK_THROWS_AS(write_file_atomically("/nonexistent-folder/x.txt", "x"), InputError);
    CHECK_THROWS_AS(write_file_atomically(t.str(), "x"), InputError);  // a folder is not replaced
    // A device is written in place, never replaced by a regular file.
    write_file_atomically("/dev/null", "discarded");
    struct stat info {};
    REQUIRE(::stat("/dev/null", &info) == 0);
    CHECK(S_ISCHR(info.st_mode));
}
