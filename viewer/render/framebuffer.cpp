#include "framebuffer.hpp"

#include <GL/gl.h>
#include <algorithm>

namespace apathy::viewer {

Image read_framebuffer(int width, int height) {
    Image image{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height * 4)};
    std::vector<uint8_t> bottom_up(image.rgba.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    const size_t row = static_cast<size_t>(width) * 4;
    for (int y = 0; y < height; ++y)  // GL rows start at the bottom
        std::copy_n(bottom_up.data() + (height - 1 - y) * row, row, image.rgba.data() + y * row);
    return image;
}

}  // namespace apathy::viewer
