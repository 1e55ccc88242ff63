// Reading images from bytes (core/io/src/image.cpp): bad bytes are one clear error naming the
// source, never a crash (the fuzzers' findings in fuzz/regressions/image/ among them).
#include "apathy/error.hpp"
#include "apathy/image.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace apathy;

namespace {

std::string regression(const std::string& name) {
    std::ifstream in(std::filesystem::path(APATHY_SOURCE_DIR) / "fuzz/regressions/image" / name, std::ios::binary);
    REQUIRE(in);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

}  // namespace

TEST_CASE("decode_image: a PNM shorter than its header's size is truncated, not read past its end") {
    CHECK_THROWS_WITH_AS(decode_image(regression("pnm-shorter-than-its-header.pgm"), "a.pgm"),
                         doctest::Contains("a.pgm: cannot read PNM image: 1111115 x 69 pixels named"), InputError);
    // The same header with every byte present reads.
    std::string whole = "P5\n3 2\n255\n";
    whole += std::string(6, '\x80');
    const Image image = decode_image(whole, "b.pgm");
    CHECK(image.width == 3);
    CHECK(image.height == 2);
    CHECK(image.rgba[0] == 0x80);
    // A header naming more pixels than the file has bytes is truncated.
    CHECK_THROWS_WITH_AS(decode_image("P5\n10 10\n255\n" + std::string(6, '\x80'), "c.pgm"),
                         doctest::Contains("c.pgm: cannot read PNM image: 10 x 10 pixels named"), InputError);
}

TEST_CASE("decode_image: empty and non-image bytes are one clear error") {
    CHECK_THROWS_WITH_AS(decode_image("", "e.png"), doctest::Contains("e.png: empty file"), InputError);
    CHECK_THROWS_WITH_AS(decode_image("hello, not a picture", "t.png"), doctest::Contains("t.png: not an image stb can read"), InputError);
}
