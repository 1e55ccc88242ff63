#pragma once
// Thumbnails of every training person's apathy face for the Person panel: rendered once per model
// by the one renderer into tiles of a texture atlas through a framebuffer object, for a few
// milliseconds a frame so the window never waits for them. A 64-pixel tile needs no 49,000
// triangles: each is drawn from a coarse copy of the mesh (vertex clustering), and every
// person's shape on it comes from one product with the model's rows for the kept vertices.
#include "camera.hpp"
#include "renderer.hpp"

#include "apathy/coarse_mesh.hpp"
#include "apathy/model.hpp"

#include <chrono>
#include <future>
#include <memory>
#include <vector>

namespace apathy::viewer {

class PersonThumbnails {
public:
    explicit PersonThumbnails(int tile_pixels = 64);
    ~PersonThumbnails();
    PersonThumbnails(const PersonThumbnails&) = delete;
    PersonThumbnails& operator=(const PersonThumbnails&) = delete;

    /// Renders thumbnails not yet made until `budget` has passed, at least one. A new model
    /// starts over: its coarse mesh and shapes are made on another thread, and nothing is drawn
    /// until they are. Leaves the default framebuffer bound. Returns true while some are missing.
    bool update(const std::shared_ptr<const Model>& model, std::chrono::milliseconds budget);
    bool all_made() const { return model_ && next_ >= static_cast<int>(done_.size()); }
    /// The GL texture and the tile's corners (u0, v0 top left, u1, v1 bottom right, as ImGui::Image
    /// takes them) of a person's thumbnail; false until it is rendered.
    bool tile(int person, unsigned& texture, float& u0, float& v0, float& u1, float& v1) const;
    int tile_pixels() const { return tile_; }

private:
    struct Prepared {
        CoarseMesh coarse;
        VertexParts parts;       // of the kept vertices
        Eigen::MatrixXd shapes;  // every person's apathy shape on the coarse mesh
    };
    static Prepared prepare(std::shared_ptr<const Model> model, int persons);
    void allocate(int persons);
    void start(const std::shared_ptr<const Model>& model);
    void set_up_drawing();
    void render(int person);
    Renderer renderer_;
    std::shared_ptr<const Model> model_;  // held, so a new model is never mistaken for it
    std::future<Prepared> preparing_;
    bool ready_ = false;
    CoarseMesh coarse_;
    Eigen::MatrixXd shapes_;  // every person's apathy shape on the coarse mesh
    Eigen::VectorXf normals_;
    std::vector<char> done_;
    int tile_, columns_ = 0, next_ = 0;
    unsigned framebuffer_ = 0, texture_ = 0, depth_ = 0;
};

}  // namespace apathy::viewer
