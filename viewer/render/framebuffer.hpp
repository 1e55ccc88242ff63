#pragma once
// GL read-backs into the core's RGBA images (PNG encoding and decoding live in the core).
#include "apathy/image.hpp"

namespace apathy::viewer {

using apathy::Image;
using apathy::png_bytes;
using apathy::read_image;
using apathy::write_png;

/// Reads the current framebuffer (GL_RGBA, bottom-up) into a top-down image.
Image read_framebuffer(int width, int height);

}  // namespace apathy::viewer
