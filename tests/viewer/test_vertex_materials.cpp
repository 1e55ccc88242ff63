// Per-part materials, without a window: every part of the built-in face gets its own material,
// and the heat map (and so the landmarks, which sit on the skin) stays on the skin and lips.
#include "vertex_materials.hpp"

#include "apathy/face_kit.hpp"

#include <doctest/doctest.h>

#include <set>

using namespace apathy;
using namespace apathy::viewer;

TEST_CASE("materials: each part of the real face its own colour, the heat map on the skin and lips only") {
    const FaceKit& face = builtin_face();
    const VertexMaterials m = vertex_materials(face.parts, face.vertex_count());
    REQUIRE(m.albedo_heat.cols() == face.vertex_count());
    std::set<std::tuple<float, float, float>> colours;
    for (const std::string& part : face.parts.names) {
        const Material material = material_of_part(part);
        colours.insert({material.red, material.green, material.blue});
        for (int v : face.parts.vertices_of(part)) {
            CHECK(m.albedo_heat(3, v) == ((part == "skin" || part == "lips" || part == "head") ? 1.0f : 0.0f));
            CHECK(m.albedo_heat(0, v) == material.red);
        }
    }
    CHECK(colours.size() == face.parts.names.size() - 1);  // no two parts alike, but the scalp and neck are skin
    CHECK(material_of_part("head").red == material_of_part("skin").red);
    // Teeth are light and the mouth dark; the pupil darkest of all.
    CHECK(material_of_part("teeth").red > 0.85f);
    CHECK(material_of_part("mouth").red < 0.4f);
    CHECK(material_of_part("pupil").red < 0.1f);
    for (int v : face.landmarks) CHECK(m.albedo_heat(3, v) == 1.0f);
    // Without parts (the procedural face, a plain OBJ dataset): skin everywhere.
    const VertexMaterials plain = vertex_materials({}, 10);
    CHECK(plain.albedo_heat.row(0).isConstant(material_of_part("skin").red));
    CHECK(material_of_part("no-such-part").red == material_of_part("skin").red);
}
