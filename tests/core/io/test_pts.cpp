// The .pts reader and writer (core/io/src/pts.cpp): 68 landmarks of a photo, as ibug writes them.
#include "apathy/error.hpp"
#include "apathy/pts.hpp"

#include <doctest/doctest.h>

using namespace apathy;

TEST_CASE(".pts files: round trip, and every malformed file names its line") {
    Eigen::Matrix2Xd points(2, 3);
    points << 1.5, 2, 3, 4, 5.25, 6;
    const Eigen::Matrix2Xd back = parse_pts(pts_text(points), "p.pts");
    CHECK((back - points).norm() < 1e-6);
    CHECK_THROWS_WITH(parse_pts("version: 1\nn_points: 2\n{\n1 2\n3 x\n}\n", "a.pts"), "a.pts:5: expected two numbers 'x y'");
    CHECK_THROWS_WITH(parse_pts("version: 1\nn_points: 3\n{\n1 2\n3 4\n}\n", "b.pts"), "b.pts: n_points says 3, the file has 2");
    CHECK_THROWS_WITH(parse_pts("version: 1\nn_points: 2\n{\n1 2\n3 4\n", "c.pts"), "c.pts:5: missing '}' at the end of the points");
    CHECK_THROWS_WITH(parse_pts("hello\n", "d.pts"), doctest::Contains("d.pts:1:"));
    CHECK_THROWS_WITH(parse_pts("", "e.pts"), "e.pts: not a .pts file (no n_points line)");
    CHECK_THROWS_WITH(parse_pts("n_points: -4\n", "f.pts"), "f.pts:1: n_points is not a positive whole number");
    CHECK_THROWS_WITH(parse_pts("n_points: 1\n{\n1 nan\n}\n", "g.pts"), "g.pts:3: expected two numbers 'x y'");
}
