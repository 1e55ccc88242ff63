#include "apathy/materials.hpp"

#include <map>

namespace apathy {

Material material_of_part(const std::string& part) {
    // Colours picked by eye under the renderer's two lights; wet surfaces (eyes, mouth) shine
    // with a tight highlight, teeth with a broad one, skin with a soft one.
    static const std::map<std::string, Material> table = {
        {"skin", {0.86f, 0.70f, 0.60f, 0.18f, 40.0f, true}},    {"lips", {0.78f, 0.47f, 0.45f, 0.25f, 50.0f, true}},
        {"head", {0.86f, 0.70f, 0.60f, 0.18f, 40.0f, true}},  // the scalp and neck: skin
        {"mouth", {0.30f, 0.10f, 0.10f, 0.10f, 30.0f, false}},  {"gums", {0.72f, 0.36f, 0.38f, 0.30f, 60.0f, false}},
        {"teeth", {0.93f, 0.90f, 0.82f, 0.35f, 30.0f, false}},  {"eye_socket", {0.62f, 0.38f, 0.36f, 0.30f, 60.0f, false}},
        {"sclera", {0.93f, 0.92f, 0.89f, 0.55f, 90.0f, false}}, {"iris", {0.40f, 0.27f, 0.17f, 0.55f, 90.0f, false}},
        {"pupil", {0.03f, 0.03f, 0.04f, 0.60f, 90.0f, false}},  {"other", {0.55f, 0.45f, 0.42f, 0.10f, 30.0f, false}},
    };
    const auto it = table.find(part);
    return it == table.end() ? table.at("skin") : it->second;
}

}  // namespace apathy
