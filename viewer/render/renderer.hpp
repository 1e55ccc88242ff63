#pragma once
// The one renderer: owns the GL objects (program, buffers) and draws into whatever context is
// current, a GLFW window or an OSMesa buffer. It never calls GLFW or OSMesa itself.
#include "app_state.hpp"
#include "camera.hpp"
#include "framebuffer.hpp"
#include "vertex_materials.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apathy::viewer {

class Renderer {
public:
    /// Compiles the embedded shaders; needs a current OpenGL 3.3 core context.
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Triangles (may be empty: point sets are drawn as points) and landmark vertex indices.
    void set_topology(const Eigen::Matrix3Xi& faces, int vertex_count, const std::vector<int>& landmarks);
    /// Per-vertex materials (set_topology resets every vertex to skin). `from_photo`: the
    /// colours are a photo's, already lit, so they get a softer shading and no gamma.
    void set_materials(const VertexMaterials& materials, bool from_photo = false);
    /// New positions and normals (3N floats each), and optionally per-vertex heat values (N).
    void update_vertices(const Eigen::VectorXf& positions, const Eigen::VectorXf& normals, const Eigen::VectorXf* heat);
    /// Draws the mesh with the camera into the viewport (x, y from the lower left, pixels);
    /// `clear` clears the whole framebuffer first (grids draw several viewports into one).
    void draw(const Camera& camera, const DisplayOptions& display, int x, int y, int width, int height, bool clear = true);
    /// The same with explicit matrices (the photo fit's camera); opacity below 1 blends over
    /// what is already drawn.
    void draw(const glm::mat4& view, const glm::mat4& projection, const DisplayOptions& display, int x, int y, int width, int height,
              bool clear, float opacity);
    /// Clears the whole framebuffer to the background colour.
    void clear();
    /// Uploads a photo (RGBA, top row first) and draws it over a viewport.
    void set_photo(const Image& image);
    void draw_photo(int x, int y, int width, int height);
    /// The GL_VERSION string of the context the renderer was made in.
    std::string gl_version() const;

private:
    unsigned program_ = 0, vao_ = 0, position_buffer_ = 0, normal_buffer_ = 0, heat_buffer_ = 0;
    unsigned triangle_buffer_ = 0, landmark_buffer_ = 0, albedo_buffer_ = 0, specular_buffer_ = 0;
    unsigned photo_program_ = 0, photo_texture_ = 0, empty_vao_ = 0;
    int triangle_index_count_ = 0, landmark_count_ = 0, vertex_count_ = 0;
    bool photo_colours_ = false;
};

}  // namespace apathy::viewer
