#pragma once
// The heat map's colour map, "turbo" (Mikhailov 2019, his degree-5 polynomial fit): the one table
// the mesh's fragment shader (the renderer uploads it as a uniform) and the legend's gradient read.
#include <algorithm>
#include <array>

namespace apathy::viewer {

/// Red, green and blue: six coefficients each, the constant term first (shaders/mesh.frag's
/// `heat_polynomials` in this order).
inline constexpr std::array<float, 18> kHeatPolynomials = {
    0.13572138f, 4.61539260f,  -42.66032258f, 132.13108234f, -152.94239396f, 59.28637943f,  // red
    0.09140261f, 2.19418839f,  4.84296658f,   -14.18503333f, 4.27729857f,    2.82956604f,   // green
    0.10667330f, 12.64194608f, -60.58204836f, 110.36276771f, -89.90310912f,  27.34824973f,  // blue
};

/// The colour at t in [0, 1] (clamped), each channel in [0, 1]: what the shader computes.
inline std::array<float, 3> heat_colour(float t) {
    t = std::clamp(t, 0.0f, 1.0f);
    std::array<float, 3> rgb{};
    for (int channel = 0; channel < 3; ++channel) {
        float c = 0;
        for (int i = 5; i >= 0; --i) c = c * t + kHeatPolynomials[static_cast<size_t>(6 * channel + i)];
        rgb[static_cast<size_t>(channel)] = std::clamp(c, 0.0f, 1.0f);
    }
    return rgb;
}

}  // namespace apathy::viewer
