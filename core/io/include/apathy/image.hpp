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
/// Reads an image file: PNG, JPEG, BMP, GIF, TGA, PSD, HDR or PNM (what stb decodes), any
/// channel count, returned as RGBA. InputError naming the path and saying why on failure: no
/// path, a missing or unreadable file, an empty file, not an image, a truncated or corrupt one,
/// or one larger than kMaxImagePixels.
Image read_image(const std::string& path);
/// The same for bytes in memory (`source` names them in errors).
Image decode_image(const std::string& bytes, const std::string& source);

/// The largest image read: 100 megapixels (a 10,000 x 10,000 photo), so a mutated header cannot
/// ask for gigabytes.
constexpr long long kMaxImagePixels = 100'000'000;

}  // namespace apathy
