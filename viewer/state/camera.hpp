#pragma once
// An orbit camera around a target: yaw and pitch about the target, a distance, a pan offset.
// Plain math (glm); no GL, so the viewer's input handling is testable without a window.
#include "apathy/landmark_fit.hpp"

#include <glm/glm.hpp>

namespace apathy::viewer {

struct Camera {
    glm::vec3 target{0, 0, 0};
    float distance = 400;      ///< mm from the target
    float yaw = 0, pitch = 0;  ///< radians; yaw 0 looks at the face from the front (+z)
    float fov_degrees = 30;
    float scene_radius = 100;  ///< size of what is shown, for clipping planes and presets

    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;
    glm::vec3 eye() const;

    /// Mouse drag in pixels: left orbits, right/middle pans, wheel zooms.
    void orbit(float dx_pixels, float dy_pixels);
    void pan(float dx_pixels, float dy_pixels, float viewport_height);
    void zoom(float wheel_steps);

    /// Frames a bounding sphere from the front / the side; reset = front.
    void frame(const glm::vec3& centre, float radius);
    void front();
    void side();
    void three_quarter();
};

/// View and projection that show the model as a fitted photo camera (orthographic or pinhole) saw
/// it in a photo of photo_width x photo_height pixels (the viewport must have the photo's aspect).
/// The view puts the face far down -z so the shader's eye direction is the camera's.
void photo_view(const PhotoCamera& camera, int photo_width, int photo_height, float scene_radius, glm::mat4& view, glm::mat4& projection);

}  // namespace apathy::viewer
