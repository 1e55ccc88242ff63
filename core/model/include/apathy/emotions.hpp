#pragma once
// The six BU-3DFE emotions in the project's order, for the models, the generators and the readers
// alike (their colours are the report layer's: apathy/plot.hpp).
#include <array>
#include <string>

namespace apathy {

/// anger, disgust, fear, happiness, sadness, surprise: alphabetical, the order of every model's lines.
constexpr std::array<const char*, 6> kBu3dfeEmotions = {"anger", "disgust", "fear", "happiness", "sadness", "surprise"};

/// Whether `name` is one of the six.
bool is_bu3dfe_emotion(const std::string& name);

}  // namespace apathy
