// The Person panel's thumbnails are drawn from a coarse copy of the mesh: each must look like the
// same person drawn from the full mesh (the ground truth here), and unlike other persons.
#include "app_state.hpp"
#include "framebuffer.hpp"
#include "offscreen.hpp"
#include "renderer.hpp"
#include "thumbnails.hpp"
#include "vertex_materials.hpp"

#include "apathy/morph.hpp"
#include "apathy/planted.hpp"
#include "sources.hpp"

#include <GL/gl.h>
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>

using namespace apathy;
using namespace apathy::viewer;

namespace {

constexpr int kTile = 64;

// A person's apathy face from the full mesh, drawn as a thumbnail tile is.
Image full_mesh_tile(const Model& model, int person) {
    Renderer renderer;
    renderer.set_topology(model.faces, model.vertex_count(), {});
    renderer.set_materials(vertex_materials(model.parts, model.vertex_count()));
    Morpher morpher(model);
    morpher.set_person(model.person_coefficients(person));
    morpher.set_expression(model.star().apathy);
    renderer.update_vertices(morpher.positions(), morpher.normals(), nullptr);
    Camera camera;
    frame_shape(camera, morpher.shape(), 0.3);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, kTile, kTile);
    glClearColor(0.22f, 0.23f, 0.26f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    renderer.draw(camera, DisplayOptions{}, 0, 0, kTile, kTile, false);
    glFinish();
    return read_framebuffer(kTile, kTile);
}

// The atlas tile of `person`, bottom-up rows as GL keeps them (as read_framebuffer's are not:
// it flips to top-down), so it is flipped the same way.
Image atlas_tile(const PersonThumbnails& thumbnails, int person) {
    unsigned texture = 0;
    float u0, v0, u1, v1;
    REQUIRE(thumbnails.tile(person, texture, u0, v0, u1, v1));
    GLint size = 0;
    glBindTexture(GL_TEXTURE_2D, texture);
    glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_WIDTH, &size);
    std::vector<unsigned char> atlas(static_cast<size_t>(size) * size * 4);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_UNSIGNED_BYTE, atlas.data());
    glBindTexture(GL_TEXTURE_2D, 0);
    const int x0 = static_cast<int>(u0 * size + 0.5f), y0 = static_cast<int>(v1 * size + 0.5f);  // v1: the tile's bottom row
    Image tile;
    tile.width = tile.height = kTile;
    tile.rgba.resize(static_cast<size_t>(kTile) * kTile * 4);
    for (int y = 0; y < kTile; ++y)
        for (int x = 0; x < kTile * 4; ++x)
            tile.rgba[static_cast<size_t>((kTile - 1 - y) * kTile * 4 + x)] = atlas[static_cast<size_t>((y0 + y) * size * 4 + x0 * 4 + x)];
    return tile;
}

double mean_difference(const Image& a, const Image& b) {
    double sum = 0;
    for (size_t p = 0; p < a.rgba.size(); p += 4)
        for (int c = 0; c < 3; ++c) sum += std::abs(int(a.rgba[p + c]) - int(b.rgba[p + c]));
    return sum / static_cast<double>(a.rgba.size() / 4 * 3);
}

}  // namespace

TEST_CASE("person thumbnails: each coarse-mesh tile looks like the same person drawn from the full mesh, and unlike the others") {
    OffscreenContext context(kTile, kTile);
    const auto model = std::make_shared<const Model>(train_on_data("builtin"));
    PersonThumbnails thumbnails(kTile);
    int updates = 0;
    while (thumbnails.update(model, std::chrono::milliseconds(50))) ++updates;
    CHECK(thumbnails.all_made());
    CHECK(updates >= 1);  // the first call only starts the preparation off and returns at once
    const int persons[] = {0, 37, 99};
    std::vector<Image> full, coarse;
    for (int p : persons) {
        full.push_back(full_mesh_tile(*model, p));
        coarse.push_back(atlas_tile(thumbnails, p));
    }
    if (const char* dir = std::getenv("APATHY_THUMBNAIL_DUMP"))  // for a person to look at
        for (size_t k = 0; k < full.size(); ++k) {
            write_png(full[k], (std::filesystem::path(dir) / ("full_" + std::to_string(persons[k]) + ".png")).string(), Existing::replace);
            write_png(coarse[k], (std::filesystem::path(dir) / ("coarse_" + std::to_string(persons[k]) + ".png")).string(),
                      Existing::replace);
        }
    for (size_t k = 0; k < full.size(); ++k) {
        const double same = mean_difference(full[k], coarse[k]);
        const double other = mean_difference(full[k], full[(k + 1) % full.size()]);
        INFO("person " << persons[k] << ": coarse against full " << same << ", against the next person " << other);
        CHECK(same < 3.0);  // 1.6-1.9 measured; a speckled or misframed tile is 3 and more
        CHECK(same < 0.5 * other);
    }
}

TEST_CASE("person thumbnails of a point set show every point: no triangles to face away") {
    PlantedSpec spec;
    spec.persons = 4;
    spec.grid = 9;  // 81 points a person, each in a cube of its own at 64 cubes across
    Dataset points = make_planted_dataset(spec).data;
    points.faces.resize(3, 0);
    const auto model = std::make_shared<const Model>(train_model(points));
    OffscreenContext context(kTile, kTile);
    PersonThumbnails thumbnails(kTile);
    while (thumbnails.update(model, std::chrono::milliseconds(50))) {}
    for (int person = 0; person < 4; ++person) {
        const Image tile = atlas_tile(thumbnails, person);
        int bright = 0;
        for (size_t p = 0; p < tile.rgba.size(); p += 4) bright += tile.rgba[p] > 90;
        CAPTURE(person);
        CHECK(bright >= 81 * 4);  // 81 points of 4 x 4 pixels, some overlapping at 64 pixels
    }
}
