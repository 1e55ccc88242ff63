// The figure writer (core/io/src/plot.cpp): its raster and SVG, ticks, and the emotion colours.
#include "apathy/plot.hpp"
#include "fixtures.hpp"

#include <doctest/doctest.h>

#include <set>
#include <tuple>

using namespace apathy;
using apathy::testing::colour_at;

namespace {
bool is_white(Colour c) { return c.r == 255 && c.g == 255 && c.b == 255; }

// Bounding box of the non-white pixels.
struct Box {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
Box ink_box(const Image& image) {
    Box b;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (!is_white(colour_at(image, x, y)))
                b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y), b.x1 = std::max(b.x1, x), b.y1 = std::max(b.y1, y);
    return b;
}

}  // namespace

TEST_CASE("raster: discs, lines and rectangles cover the pixels they are drawn on, and no others") {
    Figure f(100, 80);
    f.circle(30, 30, 10, {255, 0, 0});
    f.line(0, 70.5, 100, 70.5, {0, 0, 255}, 3);
    f.rectangle(60, 10, 20, 20, {0, 255, 0});
    const Image image = f.raster();
    REQUIRE(image.width == 100);
    REQUIRE(image.height == 80);
    const Colour centre = colour_at(image, 30, 30), line = colour_at(image, 50, 70), square = colour_at(image, 70, 20);
    CHECK((centre.r == 255 && centre.g == 0 && centre.b == 0));
    CHECK((line.r == 0 && line.b == 255));
    CHECK((square.g == 255 && square.r == 0));
    CHECK(is_white(colour_at(image, 30, 45)));  // 15 px from the disc's centre
    CHECK(is_white(colour_at(image, 50, 65)));  // 5 px from a 3 px line
    CHECK(is_white(colour_at(image, 85, 20)));  // right of the square
    CHECK(is_white(colour_at(image, 5, 5)));
}

TEST_CASE("raster text: horizontal text is wide, vertical text is tall, anchors move it") {
    Figure across(200, 200), up(200, 200), ending(200, 200);
    across.text(100, 100, "cross-validation", {0, 0, 0}, 9);
    up.text(100, 100, "cross-validation", {0, 0, 0}, 9, Anchor::start, true);
    ending.text(100, 100, "cross-validation", {0, 0, 0}, 9, Anchor::end);
    const Box a = ink_box(across.raster()), v = ink_box(up.raster()), e = ink_box(ending.raster());
    CHECK(a.x1 - a.x0 > 4 * (a.y1 - a.y0));
    CHECK(v.y1 - v.y0 > 4 * (v.x1 - v.x0));
    CHECK(a.x0 >= 99);        // starts at the anchor
    CHECK(a.y1 <= 102);       // sits on the baseline
    CHECK(a.y0 >= 100 - 12);  // about the cap height above it
    CHECK(e.x1 <= 101);       // ends at the anchor
    CHECK(v.y1 <= 101);       // vertical text reads upwards from the anchor
}

TEST_CASE("SVG: one element per primitive, text escaped, same size as the raster") {
    Figure f(320, 240);
    f.line(0, 0, 10, 10, {0, 0, 0}, 1, true);
    f.circle(5, 5, 2, {10, 20, 30});
    f.text(5, 5, "a < b & c", {0, 0, 0});
    const std::string svg = f.svg();
    CHECK(svg.find("width=\"320\" height=\"240\"") != std::string::npos);
    CHECK(svg.find("stroke-dasharray") != std::string::npos);
    CHECK(svg.find("fill=\"#0a141e\"") != std::string::npos);
    CHECK(svg.find("a &lt; b &amp; c") != std::string::npos);
    CHECK(svg.find("</svg>") != std::string::npos);
}

TEST_CASE("nice ticks are round and cover the range") {
    const std::vector<double> t = nice_ticks(0, 1);
    REQUIRE(t.size() == 6);
    CHECK(t.front() == 0);
    CHECK(t[1] == doctest::Approx(0.2));
    CHECK(t.back() == doctest::Approx(1));
    const std::vector<double> u = nice_ticks(0.013, 0.47);
    CHECK(u.front() >= 0.013);
    CHECK(u.back() <= 0.47);
    CHECK(u.size() >= 4);
}

TEST_CASE("emotion colours are the paper's and distinct") {
    std::set<std::tuple<int, int, int>> seen;
    for (const char* e : {"neutral", "anger", "disgust", "fear", "happiness", "sadness", "surprise"}) {
        const Colour c = emotion_colour(e);
        seen.insert({c.r, c.g, c.b});
    }
    CHECK(seen.size() == 7);
    const Colour fear = emotion_colour("fear");
    CHECK((fear.r > 200 && fear.g > 150 && fear.b < 60));  // yellow
}
