// The OBJ reader (core/io/src/mesh_io.cpp).
#include "apathy/mesh_io.hpp"
#include "temp_folder.hpp"

#include <doctest/doctest.h>

using namespace apathy;
using apathy::testing::TempFolder;
using apathy::testing::write_text;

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
