#pragma once
// The material of each part of a head (skin, lips, sclera, iris, pupil, teeth, gums, the mouth
// and eye sockets): the one table the renderer, the photo texture (for what the photo never
// saw) and the textured OBJ's .mtl all read.
#include <string>

namespace apathy {

struct Material {
    float red = 0.86f, green = 0.70f, blue = 0.60f;  ///< albedo, 0..1
    float specular = 0.18f;                          ///< strength of the highlight
    float shininess = 40.0f;                         ///< Blinn-Phong exponent
    bool shows_heat = true;                          ///< the heat map colours it (skin and lips only)
};

/// The material of a named part; unknown names (and datasets without parts) get skin.
Material material_of_part(const std::string& part);

}  // namespace apathy
