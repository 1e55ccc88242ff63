#pragma once
// Keeps the renderer's buffers in step with an AppState: re-uploads only what the state's versions
// say changed (a person change re-contracts the core; an expression change is one product).
#include "app_state.hpp"
#include "renderer.hpp"

#include "apathy/morph.hpp"

#include <memory>

namespace apathy::viewer {

class MeshView {
public:
    MeshView();
    /// Brings the GPU mesh up to date with the state: re-uploads what changed since the last sync
    /// (the state's person and expression versions, the model, the texture, the heat map). The
    /// photo edit is the state's (update_photo_edit before drawing).
    void sync(const AppState& state);
    /// Draws the mesh with the orbit camera, or over the photo through its fitted camera
    /// (letterboxed to the photo's aspect inside the viewport).
    void draw(const AppState& state, int x, int y, int width, int height, bool clear = true);
    Renderer& renderer() { return renderer_; }

private:
    Renderer renderer_;
    std::shared_ptr<const Model> model_;  // held, so a new model never takes an old one's address
    uint64_t person_version_ = 0, expression_version_ = 0;
    std::unique_ptr<Morpher> morpher_;
    Eigen::VectorXd apathy_shape_;  // the current person's, for the heat map
    Eigen::VectorXf heat_;
    bool heat_was_on_ = false;
    uint64_t photo_generation_ = 0;
    bool photo_is_edited_ = false;
    uint64_t texture_generation_ = 0;  // of the photo texture on the mesh, 0 = the part materials
};

/// Where the photo goes inside a viewport (x, y from the lower left): its aspect, centred.
void photo_viewport(const AppState& state, int x, int y, int width, int height, int& px, int& py, int& pw, int& ph);

}  // namespace apathy::viewer
