// The viewer's photo view: the model drawn over a photo lands where the fitted camera projects it,
// for the orthographic camera and the pinhole, and nearer surfaces get the nearer depth.
#include "camera.hpp"

#include <doctest/doctest.h>
#include <glm/glm.hpp>

using namespace apathy;

namespace {

// Pixel (x right, y down) and NDC depth of a model point through view and projection.
glm::vec3 drawn_at(const glm::mat4& view, const glm::mat4& projection, const Eigen::Vector3d& x, int width, int height) {
    const glm::vec4 clip =
        projection * view * glm::vec4(static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z()), 1);
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    return {(ndc.x + 1) / 2 * static_cast<float>(width), (1 - ndc.y) / 2 * static_cast<float>(height), ndc.z};
}

}  // namespace

TEST_CASE("the photo view draws each point where the photo's camera projects it, orthographic or pinhole") {
    for (const double distance : {0.0, 450.0}) {
        CAPTURE(distance);
        PhotoCamera camera = PhotoCamera::from_angles(25, -10, 4, 1.6, {300, 210});
        camera.distance = distance;
        glm::mat4 view, projection;
        viewer::photo_view(camera, 640, 480, 150, view, projection);
        for (const Eigen::Vector3d& x : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(60, -40, 90), Eigen::Vector3d(-70, 80, -100)}) {
            const glm::vec3 pixel = drawn_at(view, projection, x, 640, 480);
            const Eigen::Vector2d expected = camera.project(x);
            CHECK(pixel.x == doctest::Approx(expected.x()).epsilon(1e-4));
            CHECK(pixel.y == doctest::Approx(expected.y()).epsilon(1e-4));
            CHECK(pixel.z > -1);
            CHECK(pixel.z < 1);
        }
        // Along the camera's axis, the point nearer the camera is drawn in front.
        const Eigen::Vector3d axis = camera.rotation.row(2).transpose();
        CHECK(drawn_at(view, projection, 100 * axis, 640, 480).z < drawn_at(view, projection, -100 * axis, 640, 480).z);
    }
}
