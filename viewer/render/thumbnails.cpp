#include "thumbnails.hpp"

#include "app_state.hpp"

#include "materials.hpp"

#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>

namespace apathy::viewer {
namespace {

constexpr int kMaxThumbnails = 1024;  // a 32 x 32 atlas; persons beyond it are listed without one

}  // namespace

PersonThumbnails::PersonThumbnails(int tile_pixels) : tile_(tile_pixels) {}

PersonThumbnails::~PersonThumbnails() {
    if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
    if (texture_) glDeleteTextures(1, &texture_);
    if (depth_) glDeleteRenderbuffers(1, &depth_);
}

void PersonThumbnails::allocate(int persons) {
    const int count = std::min(persons, kMaxThumbnails);
    columns_ = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count)))));
    const int size = columns_ * tile_;
    if (!framebuffer_) glGenFramebuffers(1, &framebuffer_);
    if (!texture_) glGenTextures(1, &texture_);
    if (!depth_) glGenRenderbuffers(1, &depth_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, size, size, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, size, size);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

bool PersonThumbnails::update(const std::shared_ptr<const Model>& shared, int budget) {
    if (!shared) return false;
    const Model& model = *shared;
    if (shared != model_) {
        model_ = shared;
        morpher_ = std::make_unique<Morpher>(model);
        done_.assign(static_cast<size_t>(std::min(model.person_count(), kMaxThumbnails)), 0);
        next_ = 0;
        renderer_.set_topology(model.faces, model.vertex_count(), {});
        renderer_.set_materials(vertex_materials(model.parts, model.vertex_count()));
        allocate(model.person_count());
    }
    if (next_ >= static_cast<int>(done_.size())) return false;  // all made: no GL work this frame
    const Eigen::VectorXd expression =
        model.star.available ? model.star.apathy : Eigen::VectorXd(model.hosvd().expression_basis.colwise().mean().transpose());
    const DisplayOptions display;  // shaded, no wireframe, no landmarks
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    for (; budget > 0 && next_ < static_cast<int>(done_.size()); --budget, ++next_) {
        morpher_->set_person(model.person_coefficients(next_));
        morpher_->set_expression(expression);
        renderer_.update_vertices(morpher_->positions(), morpher_->normals(), nullptr);
        // The face, not the whole head and neck: a sphere a little smaller than the viewer's.
        Camera camera;
        frame_shape(camera, morpher_->shape(), 0.3);
        const int x = (next_ % columns_) * tile_, y = (next_ / columns_) * tile_;
        glEnable(GL_SCISSOR_TEST);
        glScissor(x, y, tile_, tile_);
        glClearColor(0.22f, 0.23f, 0.26f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDisable(GL_SCISSOR_TEST);
        renderer_.draw(camera, display, x, y, tile_, tile_, false);
        done_[static_cast<size_t>(next_)] = 1;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return next_ < static_cast<int>(done_.size());
}

bool PersonThumbnails::tile(int person, unsigned& texture, float& u0, float& v0, float& u1, float& v1) const {
    if (person < 0 || person >= static_cast<int>(done_.size()) || !done_[static_cast<size_t>(person)]) return false;
    const float step = 1.0f / static_cast<float>(columns_);
    texture = texture_;
    u0 = static_cast<float>(person % columns_) * step;
    u1 = u0 + step;
    // Rendered bottom-up (GL's rows), shown top-down: the tile's top is its higher v.
    v1 = static_cast<float>(person / columns_) * step;
    v0 = v1 + step;
    return true;
}

}  // namespace apathy::viewer
