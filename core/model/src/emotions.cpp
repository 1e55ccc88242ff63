#include "apathy/emotions.hpp"

#include <algorithm>

namespace apathy {

bool is_bu3dfe_emotion(const std::string& name) {
    return std::find(kBu3dfeEmotions.begin(), kBu3dfeEmotions.end(), name) != kBu3dfeEmotions.end();
}

}  // namespace apathy
