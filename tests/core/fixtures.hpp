#pragma once
// What several core test files share: the built-in model, trained once per test process, the
// ICT-FaceKit checkout that ICT_FACEKIT_DIR names (the importer's tests skip without one), and a
// pixel's colour.
#include "apathy/image.hpp"
#include "apathy/model.hpp"
#include "apathy/plot.hpp"
#include "sources.hpp"

#include <cstdlib>

namespace apathy::testing {

inline const Model& builtin_model() {
    static const Model model = train_on_data("builtin");
    return model;
}

inline const char* ict_facekit_dir() {
    const char* dir = std::getenv("ICT_FACEKIT_DIR");
    return dir && *dir ? dir : nullptr;
}

inline Colour colour_at(const Image& image, int x, int y) {
    const uint8_t* p = &image.rgba[(static_cast<size_t>(y) * image.width + static_cast<size_t>(x)) * 4];
    return {p[0], p[1], p[2]};
}

}  // namespace apathy::testing
