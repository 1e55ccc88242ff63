#pragma once
// The one emotion table: the six BU-3DFE emotions in the project's order and the colour of each
// (the paper's Fig. 1), for the figures, the viewer and the generators alike.
#include <array>
#include <string>

namespace apathy {

/// anger, disgust, fear, happiness, sadness, surprise: alphabetical, the order of every model's lines.
constexpr std::array<const char*, 6> kBu3dfeEmotions = {"anger", "disgust", "fear", "happiness", "sadness", "surprise"};

/// Whether `name` is one of the six.
bool is_bu3dfe_emotion(const std::string& name);

struct Rgb {
    unsigned char red = 0, green = 0, blue = 0;
};

/// Fig. 1's colour of an emotion on a white page: neutral grey, anger dark blue, disgust orange,
/// fear yellow, happiness violet, sadness green, surprise light blue; another emotion name (a
/// FaceWarehouse label, say) gets a colour of its own from a small palette.
Rgb emotion_rgb(const std::string& emotion);
/// The same colour lifted towards white, to read on a dark background (the viewer's panels).
Rgb emotion_rgb_on_dark(const std::string& emotion);

}  // namespace apathy
