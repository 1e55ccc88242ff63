#pragma once
// RGBA images from GL read-backs, PNG encoding (written atomically) and decoding (tests).
#include <cstdint>
#include <string>
#include <vector>

namespace apathy::viewer {

struct Image {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;  ///< top row first
};

/// Reads the current framebuffer (GL_RGBA, bottom-up) into a top-down image.
Image read_framebuffer(int width, int height);
/// PNG bytes of an image (deterministic for the same pixels).
std::string png_bytes(const Image& image);
/// Writes a PNG atomically; InputError naming the path when it cannot.
void write_png(const Image& image, const std::string& path);
/// Decodes a PNG (any channel count, returned as RGBA); InputError naming the path on failure.
Image read_png(const std::string& path);

}  // namespace apathy::viewer
