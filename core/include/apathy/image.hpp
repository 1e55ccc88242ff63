#pragma once
// RGBA images: PNG encoding (written atomically) and decoding of the formats stb reads
// (PNG, JPEG, BMP, ...). Used by the report figures, the photo fit and the viewer's snapshots.
#include "apathy/atomic_file.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace apathy {

struct Image {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;  ///< top row first
};

/// PNG bytes of an image (deterministic for the same pixels).
std::string png_bytes(const Image& image);
/// Writes a PNG atomically; InputError naming the path when it cannot.
void write_png(const Image& image, const std::string& path, Existing existing = Existing::keep);
/// Decodes an image file (any channel count, returned as RGBA); InputError naming the path on failure.
Image read_png(const std::string& path);

}  // namespace apathy
