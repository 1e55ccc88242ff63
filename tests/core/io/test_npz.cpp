// The npz reader and writer (core/io/src/npz.cpp): numpy's archive of arrays, the model file's format.
#include "apathy/error.hpp"
#include "apathy/npz.hpp"

#include <doctest/doctest.h>

#include <string>

using namespace apathy;

TEST_CASE("npz: deflated entries read back, and a mutated size or method is a clear error") {
    NpzWriter writer(/*deflate=*/true);
    Eigen::MatrixXd m = Eigen::MatrixXd::Random(50, 7);
    writer.add("m", m);
    writer.add_raw("note.txt", std::string(1000, 'a'));
    std::string bytes = writer.finish();
    CHECK(bytes.size() < 50 * 7 * 8 + 1000);
    const NpzReader reader(bytes, "x.npz");
    CHECK(reader.matrix("m") == m);
    CHECK(reader.raw("note.txt") == std::string(1000, 'a'));
    // The directory's uncompressed size of the first entry made huge: refused before allocating.
    const size_t directory = bytes.rfind(std::string("\x50\x4b\x01\x02", 4));
    std::string huge = bytes;
    huge[directory + 24 + 3] = '\x7f';
    CHECK_THROWS_WITH_AS(NpzReader(huge, "x.npz"), doctest::Contains("x.npz: corrupt archive"), InputError);
    std::string method = bytes;
    method[directory + 10] = 12;  // bzip2
    CHECK_THROWS_WITH_AS(NpzReader(method, "x.npz"), doctest::Contains("uses ZIP method 12"), InputError);
}
