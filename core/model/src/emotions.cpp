#include "apathy/emotions.hpp"

#include <algorithm>
#include <functional>

namespace apathy {

bool is_bu3dfe_emotion(const std::string& name) {
    return std::find(kBu3dfeEmotions.begin(), kBu3dfeEmotions.end(), name) != kBu3dfeEmotions.end();
}

Rgb emotion_rgb(const std::string& emotion) {
    if (emotion == "neutral") return {150, 150, 150};
    if (emotion == "anger") return {25, 45, 140};
    if (emotion == "disgust") return {240, 130, 20};
    if (emotion == "fear") return {225, 195, 0};
    if (emotion == "happiness") return {140, 60, 190};
    if (emotion == "sadness") return {40, 150, 60};
    if (emotion == "surprise") return {80, 180, 235};
    static const Rgb palette[] = {{140, 86, 75}, {227, 119, 194}, {188, 189, 34}, {23, 190, 207}, {127, 127, 127}};
    return palette[std::hash<std::string>{}(emotion) % 5];
}

Rgb emotion_rgb_on_dark(const std::string& emotion) {
    // A fifth of the way to white: anger's dark blue reads on a dark panel, the hues stay.
    const Rgb c = emotion_rgb(emotion);
    auto lift = [](unsigned char v) { return static_cast<unsigned char>(v + (255 - v) / 5); };
    return {lift(c.red), lift(c.green), lift(c.blue)};
}

}  // namespace apathy
