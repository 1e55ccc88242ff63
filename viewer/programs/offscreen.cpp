#include "offscreen.hpp"

#include "apathy/error.hpp"

#include <GL/osmesa.h>
#include <vector>

namespace apathy::viewer {

struct OffscreenContext::Impl {
    OSMesaContext context = nullptr;
    std::vector<unsigned char> buffer;
};

OffscreenContext::OffscreenContext(int width, int height) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
    if (width < 1 || height < 1 || width > 8192 || height > 8192) throw InputError("image size must be 1..8192 pixels a side");
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              8,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!impl_->context) throw Error("OSMesa could not create an OpenGL 3.3 core context");
    impl_->buffer.resize(static_cast<size_t>(width) * height * 4);
    if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height))
        throw Error("OSMesa could not make its context current");
}

OffscreenContext::~OffscreenContext() {
    if (impl_->context) OSMesaDestroyContext(impl_->context);
}

Image OffscreenContext::read() const {
    glFinish();
    return read_framebuffer(width_, height_);
}

}  // namespace apathy::viewer
