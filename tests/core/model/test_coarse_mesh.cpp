// Vertex clustering on planted grids whose groups are known by construction.
#include "apathy/coarse_mesh.hpp"
#include "apathy/error.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <random>
#include <set>

using namespace apathy;

namespace {

// An n x n grid of unit squares in the z = 0 plane (coordinates 0..n-1), every triangle facing +z;
// `jitter` moves each vertex by up to that much in x and y (seeded).
void grid(int n, double jitter, Eigen::VectorXd& positions, Eigen::Matrix3Xi& faces) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> offset(-jitter, jitter);
    positions.resize(3 * n * n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) positions.segment<3>(3 * (y * n + x)) = Eigen::Vector3d(x + offset(random), y + offset(random), 0);
    faces.resize(3, 2 * (n - 1) * (n - 1));
    int f = 0;
    for (int y = 0; y + 1 < n; ++y)
        for (int x = 0; x + 1 < n; ++x) {
            const int a = y * n + x, b = a + 1, c = a + n, d = c + 1;
            faces.col(f++) = Eigen::Vector3i(a, b, d);
            faces.col(f++) = Eigen::Vector3i(a, d, c);
        }
}

double facing_z(const Eigen::VectorXd& positions, const CoarseMesh& coarse, Eigen::Index f) {
    auto p = [&](int k) { return Eigen::Vector3d(positions.segment<3>(3 * coarse.kept[static_cast<size_t>(coarse.faces(k, f))])); };
    return (p(1) - p(0)).cross(p(2) - p(0)).z();
}

}  // namespace

TEST_CASE("coarse mesh: a 21 x 21 grid in cubes of 4 keeps one real vertex per cube and triangles that face as before") {
    Eigen::VectorXd positions;
    Eigen::Matrix3Xi faces;
    grid(21, 0.0, positions, faces);
    // Cubes of 20 / 5 = 4 units: x (and y) in [0, 4), [4, 8), ..., [16, 20) and the edge at 20: 6 x 6.
    const CoarseMesh coarse = cluster_vertices(positions, faces, {}, 5);
    CHECK(coarse.kept.size() == 36);
    std::set<std::pair<int, int>> cubes;
    for (int v : coarse.kept) {
        REQUIRE(v >= 0);
        REQUIRE(v < 21 * 21);
        cubes.emplace(static_cast<int>(positions[3 * v]) / 4, static_cast<int>(positions[3 * v + 1]) / 4);
    }
    CHECK(cubes.size() == 36);  // one vertex in each cube, none twice
    REQUIRE(coarse.faces.cols() > 0);
    CHECK(coarse.faces.minCoeff() >= 0);
    CHECK(coarse.faces.maxCoeff() < static_cast<int>(coarse.kept.size()));
    for (Eigen::Index f = 0; f < coarse.faces.cols(); ++f) {
        CHECK(coarse.faces(0, f) != coarse.faces(1, f));
        CHECK(coarse.faces(1, f) != coarse.faces(2, f));
        CHECK(coarse.faces(0, f) != coarse.faces(2, f));
        CHECK(facing_z(positions, coarse, f) > 0);
    }
}

TEST_CASE("coarse mesh: parts never share a group, so a cube across a part's edge keeps a vertex of each") {
    Eigen::VectorXd positions;
    Eigen::Matrix3Xi faces;
    grid(21, 0.0, positions, faces);
    std::vector<int> part(21 * 21);
    for (int v = 0; v < 21 * 21; ++v) part[static_cast<size_t>(v)] = positions[3 * v] >= 10 ? 1 : 0;
    // The cubes [8, 12) in x straddle the edge at x = 10: each of their 6 is split in two.
    const CoarseMesh coarse = cluster_vertices(positions, faces, part, 5);
    CHECK(coarse.kept.size() == 36 + 6);
    int left = 0, right = 0;
    for (int v : coarse.kept) (part[static_cast<size_t>(v)] ? right : left) += 1;
    CHECK(left == 3 * 6);   // x in [0, 4), [4, 8), [8, 10)
    CHECK(right == 4 * 6);  // x in [10, 12), [12, 16), [16, 20), 20
}

TEST_CASE("coarse mesh: on a jittered grid no kept triangle is turned over") {
    Eigen::VectorXd positions;
    Eigen::Matrix3Xi faces;
    grid(41, 0.3, positions, faces);
    for (Eigen::Index f = 0; f < faces.cols(); ++f) {  // the planted grid itself faces +z everywhere
        auto p = [&](int k) { return Eigen::Vector3d(positions.segment<3>(3 * faces(k, f))); };
        REQUIRE((p(1) - p(0)).cross(p(2) - p(0)).z() > 0);
    }
    const CoarseMesh coarse = cluster_vertices(positions, faces, {}, 13);
    REQUIRE(coarse.faces.cols() > 100);
    int turned = 0;
    for (Eigen::Index f = 0; f < coarse.faces.cols(); ++f) turned += facing_z(positions, coarse, f) < 0;
    CHECK(turned == 0);
}

TEST_CASE("coarse mesh: bad input is one clear error") {
    Eigen::VectorXd positions;
    Eigen::Matrix3Xi faces;
    grid(4, 0.0, positions, faces);
    CHECK_THROWS_AS(cluster_vertices(positions, faces, std::vector<int>(3, 0), 2), InputError);  // parts for 3 of 16 vertices
    CHECK_THROWS_AS(cluster_vertices(positions, faces, {}, 0), InputError);
    Eigen::Matrix3Xi bad = faces;
    bad(0, 0) = 16;
    CHECK_THROWS_AS(cluster_vertices(positions, bad, {}, 2), InputError);
    CHECK_THROWS_AS(cluster_vertices(Eigen::VectorXd(4), faces, {}, 2), InputError);
}
