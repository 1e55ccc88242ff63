#include "apathy/image.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

#include <filesystem>
#include <limits>

namespace apathy {

std::string png_bytes(const Image& image) {
    // One row filter ("up") instead of stb's trial of all five per row, and a middle zlib level:
    // a screenshot encodes in about a third of the time at about the same size. stb keeps these
    // settings in globals; they are set once.
    static const bool configured = [] {
        stbi_write_force_png_filter = 2;
        stbi_write_png_compression_level = 4;
        return true;
    }();
    (void)configured;
    std::string out;
    auto append = [](void* context, void* data, int size) { static_cast<std::string*>(context)->append(static_cast<char*>(data), size); };
    if (!stbi_write_png_to_func(append, &out, image.width, image.height, 4, image.rgba.data(), image.width * 4))
        throw Error("PNG encoding failed");
    return out;
}

void write_png(const Image& image, const std::string& path, Existing existing) { write_file_atomically(path, png_bytes(image), existing); }

namespace {

const char* format_of(const std::string& bytes) {
    auto starts = [&](const char* magic, size_t n) { return bytes.size() >= n && bytes.compare(0, n, magic, n) == 0; };
    if (starts("\x89PNG", 4)) return "PNG";
    if (starts("\xFF\xD8", 2)) return "JPEG";
    if (starts("GIF8", 4)) return "GIF";
    if (starts("BM", 2)) return "BMP";
    if (starts("8BPS", 4)) return "PSD";
    if (starts("#?RADIANCE", 10) || starts("#?RGBE", 6)) return "HDR";
    if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '6')) return "PNM";
    return nullptr;  // TGA has no signature: stb tries it last
}

}  // namespace

Image decode_image(const std::string& bytes, const std::string& source) {
    if (bytes.empty()) throw InputError(source, "empty file, not an image");
    if (bytes.size() > static_cast<size_t>(std::numeric_limits<int>::max())) throw InputError(source, "image file too large");
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int length = static_cast<int>(bytes.size());
    const char* format = format_of(bytes);
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(data, length, &w, &h, &channels)) {
        if (!format) throw InputError(source, "not an image stb can read (PNG, JPEG, BMP, GIF, TGA, PSD, HDR, PNM)");
        // (stb's own reason is the last format it tried, "unknown image type": not this one's.)
        throw InputError(source,
                         std::string("cannot read ") + format + " image: its header is truncated, corrupt or names an impossible size");
    }
    if (w <= 0 || h <= 0 || static_cast<long long>(w) * h > kMaxImagePixels)
        throw InputError(source, std::to_string(w) + " x " + std::to_string(h) + " pixels: more than the " +
                                     std::to_string(kMaxImagePixels / 1'000'000) + " megapixels apathy reads");
    // PNM's pixels are raw bytes after the header: a file shorter than its header's size is
    // truncated, and Debian's stb reads past the end of such a file (a fuzzer found it crash).
    if (format && std::string(format) == "PNM" && static_cast<long long>(w) * h * channels > static_cast<long long>(bytes.size()))
        throw InputError(source, "cannot read PNM image: " + std::to_string(w) + " x " + std::to_string(h) +
                                     " pixels named, but the file is too short to hold them (truncated)");
    unsigned char* pixels = stbi_load_from_memory(data, length, &w, &h, &channels, 4);
    if (!pixels) {
        const char* reason = stbi_failure_reason();
        throw InputError(source,
                         std::string("cannot read ") + (format ? format : "image") + " image: " +
                             (reason && *reason ? std::string(reason) + " (truncated or corrupt data)" : "truncated or corrupt data"));
    }
    Image image{w, h, std::vector<uint8_t>(pixels, pixels + static_cast<size_t>(w) * h * 4)};
    stbi_image_free(pixels);
    return image;
}

Image read_image(const std::string& path) {
    if (path.empty()) throw InputError("no image path given");
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path, "image file not found");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not an image file");
    return decode_image(read_file(path), path);
}

}  // namespace apathy
