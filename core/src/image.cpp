#include "apathy/image.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

namespace apathy {

std::string png_bytes(const Image& image) {
    std::string out;
    auto append = [](void* context, void* data, int size) { static_cast<std::string*>(context)->append(static_cast<char*>(data), size); };
    if (!stbi_write_png_to_func(append, &out, image.width, image.height, 4, image.rgba.data(), image.width * 4))
        throw Error("PNG encoding failed");
    return out;
}

void write_png(const Image& image, const std::string& path, Existing existing) {
    write_file_atomically(path, png_bytes(image), existing);
}

Image read_png(const std::string& path) {
    int w = 0, h = 0, channels = 0;
    unsigned char* pixels = stbi_load(path.c_str(), &w, &h, &channels, 4);
    if (!pixels) throw InputError(path, std::string("cannot read image: ") + stbi_failure_reason());
    Image image{w, h, std::vector<uint8_t>(pixels, pixels + static_cast<size_t>(w) * h * 4)};
    stbi_image_free(pixels);
    return image;
}

}  // namespace apathy
