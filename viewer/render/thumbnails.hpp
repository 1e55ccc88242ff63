#pragma once
// Thumbnails of every training person's apathy face for the Person panel: rendered once per model
// by the one renderer into tiles of a texture atlas through a framebuffer object, a few per frame
// so the window never waits for them.
#include "camera.hpp"
#include "renderer.hpp"

#include "apathy/model.hpp"
#include "apathy/morph.hpp"

#include <memory>
#include <vector>

namespace apathy::viewer {

class PersonThumbnails {
public:
    explicit PersonThumbnails(int tile_pixels = 64);
    ~PersonThumbnails();
    PersonThumbnails(const PersonThumbnails&) = delete;
    PersonThumbnails& operator=(const PersonThumbnails&) = delete;

    /// Renders up to `budget` thumbnails not yet made (a new model starts over). Leaves the
    /// default framebuffer bound. Returns true while some are still missing.
    bool update(const std::shared_ptr<const Model>& model, int budget);
    /// The GL texture and the tile's corners (u0, v0 top left, u1, v1 bottom right, as ImGui::Image
    /// takes them) of a person's thumbnail; false until it is rendered.
    bool tile(int person, unsigned& texture, float& u0, float& v0, float& u1, float& v1) const;
    int tile_pixels() const { return tile_; }

private:
    void allocate(int persons);
    Renderer renderer_;
    std::shared_ptr<const Model> model_;  // held, so a new model is never mistaken for it
    std::unique_ptr<Morpher> morpher_;
    std::vector<char> done_;
    int tile_, columns_ = 0, next_ = 0;
    unsigned framebuffer_ = 0, texture_ = 0, depth_ = 0;
};

}  // namespace apathy::viewer
