#include "camera.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace apathy::viewer {

glm::vec3 Camera::eye() const {
    const glm::vec3 direction(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
    return target + distance * direction;
}

glm::mat4 Camera::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }

glm::mat4 Camera::projection(float aspect) const {
    const float near_plane = std::max(1.0f, distance - 3 * scene_radius);
    // fov_degrees spans the view's shorter side, so a view narrower than it is tall (a small
    // window between the panels) still shows the whole framed face.
    float fov_y = glm::radians(fov_degrees);
    if (aspect < 1) fov_y = 2 * std::atan(std::tan(fov_y / 2) / aspect);
    return glm::perspective(fov_y, aspect, near_plane, distance + 3 * scene_radius);
}

void Camera::orbit(float dx, float dy) {
    yaw -= dx * 0.008f;
    pitch = std::clamp(pitch + dy * 0.008f, -1.5f, 1.5f);
}

void Camera::pan(float dx, float dy, float viewport_height) {
    // One pixel moves the target by the size of a pixel at the target's depth.
    const float pixel = 2 * distance * std::tan(glm::radians(fov_degrees) / 2) / std::max(viewport_height, 1.0f);
    const glm::vec3 forward = glm::normalize(target - eye());
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(right, forward);
    target += (-dx * right + dy * up) * pixel;
}

void Camera::zoom(float steps) { distance = std::clamp(distance * std::pow(0.9f, steps), scene_radius * 0.3f, scene_radius * 30); }

void Camera::frame(const glm::vec3& centre, float radius) {
    scene_radius = std::max(radius, 1e-3f);
    target = centre;
    front();
}

void Camera::front() {
    yaw = 0;
    pitch = 0;
    distance = scene_radius / std::sin(glm::radians(fov_degrees) / 2) * 1.05f;
}

void Camera::side() {
    front();
    yaw = glm::radians(90.0f);
}

void Camera::three_quarter() {
    front();
    yaw = glm::radians(40.0f);
    pitch = glm::radians(8.0f);
}

void photo_view(const PhotoCamera& c, int photo_width, int photo_height, float scene_radius, glm::mat4& view, glm::mat4& projection) {
    const float distance = 10 * scene_radius, depth = 2 * scene_radius;
    view = glm::mat4(1.0f);
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) view[k][r] = static_cast<float>(c.rotation(r, k));  // glm is column-major
    view[3][2] = -distance;
    // Pixels u = s w x + tx, v = -s w y + ty in camera coordinates, w = 1 for the orthographic
    // camera and d / (d - q.z) for the pinhole, q.z = z + distance: clip w = 1 / w, and NDC
    // x = 2u/W - 1, y = 1 - 2v/H. Depth: NDC -1 at q.z = depth (near), +1 at q.z = -depth.
    const float W = static_cast<float>(photo_width), H = static_cast<float>(photo_height), s = static_cast<float>(c.scale);
    const float kappa = c.perspective() ? static_cast<float>(1 / c.distance) : 0.0f;
    const float range = c.perspective() ? std::min(depth, 0.9f * static_cast<float>(c.distance)) : depth;
    const float x_offset = 2 * static_cast<float>(c.translation.x()) / W - 1, y_offset = 1 - 2 * static_cast<float>(c.translation.y()) / H;
    projection = glm::mat4(0.0f);
    projection[2][3] = -kappa;  // clip w = 1 - kappa q.z
    projection[3][3] = 1 - kappa * distance;
    projection[0][0] = 2 * s / W;
    projection[2][0] = x_offset * projection[2][3];
    projection[3][0] = x_offset * projection[3][3];
    projection[1][1] = 2 * s / H;
    projection[2][1] = y_offset * projection[2][3];
    projection[3][1] = y_offset * projection[3][3];
    projection[2][2] = -1 / range;
    projection[3][2] = -distance / range + kappa * range;
}

}  // namespace apathy::viewer
