#pragma once
// A headless OpenGL 3.3 core context on OSMesa (llvmpipe): no display needed.
#include "framebuffer.hpp"

#include <memory>

namespace apathy::viewer {

class OffscreenContext {
public:
    OffscreenContext(int width, int height);  ///< makes the context current; throws Error when OSMesa refuses
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;
    int width() const { return width_; }
    int height() const { return height_; }
    Image read() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int width_, height_;
};

}  // namespace apathy::viewer
