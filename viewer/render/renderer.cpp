#include "renderer.hpp"

#include "heat_colours.hpp"
#include "shader_sources.hpp"

#include "apathy/error.hpp"

// Compiled with GL_GLEXT_PROTOTYPES and linked against no GL library: the executable brings
// libGL (window) or libOSMesa (headless), never both (see ../shared/notes/toolchain.md).
#include <GL/gl.h>
#include <GL/glext.h>
#include <glm/gtc/type_ptr.hpp>

namespace apathy::viewer {
namespace {

unsigned compile(GLenum type, const char* source, const char* name) {
    const unsigned shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        throw Error(std::string("shader ") + name + " does not compile: " + log);
    }
    return shader;
}

int uniform(unsigned program, const char* name) { return glGetUniformLocation(program, name); }

unsigned link(const char* vertex, const char* fragment, const char* name) {
    const unsigned vs = compile(GL_VERTEX_SHADER, vertex, name);
    const unsigned fs = compile(GL_FRAGMENT_SHADER, fragment, name);
    const unsigned program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) throw Error(std::string("shader program ") + name + " does not link");
    return program;
}

// Fills a vertex buffer and points attribute `location` of the bound vertex array at it.
void upload_attribute(unsigned buffer, GLuint location, int size, const float* data, Eigen::Index count, GLenum usage) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(count * sizeof(float)), data, usage);
    glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(location);
}

}  // namespace

Renderer::Renderer() {
    if (!glGetString(GL_VERSION)) throw Error("no current OpenGL context");
    program_ = link(k_mesh_vert, k_mesh_frag, "mesh");
    glUseProgram(program_);
    glUniform1fv(glGetUniformLocation(program_, "heat_polynomials"), static_cast<GLsizei>(kHeatPolynomials.size()),
                 kHeatPolynomials.data());
    glUseProgram(0);
    photo_program_ = link(k_photo_vert, k_photo_frag, "photo");
    glGenVertexArrays(1, &vao_);
    glGenVertexArrays(1, &empty_vao_);
    glGenTextures(1, &photo_texture_);
    glGenBuffers(1, &position_buffer_);
    glGenBuffers(1, &normal_buffer_);
    glGenBuffers(1, &heat_buffer_);
    glGenBuffers(1, &triangle_buffer_);
    glGenBuffers(1, &landmark_buffer_);
    glGenBuffers(1, &albedo_buffer_);
    glGenBuffers(1, &specular_buffer_);
}

Renderer::~Renderer() {
    const unsigned buffers[] = {position_buffer_, normal_buffer_, heat_buffer_,    triangle_buffer_,
                                landmark_buffer_, albedo_buffer_, specular_buffer_};
    glDeleteBuffers(7, buffers);
    glDeleteVertexArrays(1, &vao_);
    glDeleteVertexArrays(1, &empty_vao_);
    glDeleteTextures(1, &photo_texture_);
    glDeleteProgram(program_);
    glDeleteProgram(photo_program_);
}

std::string Renderer::gl_version() const { return reinterpret_cast<const char*>(glGetString(GL_VERSION)); }

void Renderer::set_topology(const Eigen::Matrix3Xi& faces, int vertex_count, const std::vector<int>& landmarks) {
    vertex_count_ = vertex_count;
    glBindVertexArray(vao_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, triangle_buffer_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(faces.size() * sizeof(int)), faces.data(), GL_STATIC_DRAW);
    triangle_index_count_ = static_cast<int>(faces.size());
    glBindVertexArray(0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, landmark_buffer_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(landmarks.size() * sizeof(int)), landmarks.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    landmark_count_ = static_cast<int>(landmarks.size());
    const Eigen::VectorXf zeros = Eigen::VectorXf::Zero(3 * vertex_count);
    update_vertices(zeros, zeros, nullptr);
    set_materials(vertex_materials({}, vertex_count));
}

void Renderer::set_materials(const VertexMaterials& materials, bool from_photo) {
    photo_colours_ = from_photo;
    glBindVertexArray(vao_);
    upload_attribute(albedo_buffer_, 3, 4, materials.albedo_heat.data(), materials.albedo_heat.size(), GL_STATIC_DRAW);
    upload_attribute(specular_buffer_, 4, 2, materials.specular.data(), materials.specular.size(), GL_STATIC_DRAW);
    glBindVertexArray(0);
}

void Renderer::update_vertices(const Eigen::VectorXf& positions, const Eigen::VectorXf& normals, const Eigen::VectorXf* heat) {
    glBindVertexArray(vao_);
    upload_attribute(position_buffer_, 0, 3, positions.data(), positions.size(), GL_DYNAMIC_DRAW);
    upload_attribute(normal_buffer_, 1, 3, normals.data(), normals.size(), GL_DYNAMIC_DRAW);
    if (heat) {
        upload_attribute(heat_buffer_, 2, 1, heat->data(), heat->size(), GL_DYNAMIC_DRAW);
    } else {
        glDisableVertexAttribArray(2);
        glVertexAttrib1f(2, 0.0f);
    }
    glBindVertexArray(0);
}

void Renderer::set_photo(const Image& image) {
    glBindTexture(GL_TEXTURE_2D, photo_texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
}

void Renderer::draw_photo(int x, int y, int width, int height) {
    glViewport(x, y, width, height);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(photo_program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, photo_texture_);
    glUniform1i(uniform(photo_program_, "photo"), 0);
    glBindVertexArray(empty_vao_);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glBindVertexArray(0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glUseProgram(0);
}

void Renderer::clear() {
    glClearColor(0.16f, 0.17f, 0.19f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Renderer::draw(const Camera& camera, const DisplayOptions& display, int x, int y, int width, int height, bool clear) {
    draw(camera.view(), camera.projection(static_cast<float>(width) / std::max(height, 1)), display, x, y, width, height, clear, 1.0f);
}

void Renderer::draw(const glm::mat4& view, const glm::mat4& projection, const DisplayOptions& display, int x, int y, int width, int height,
                    bool clear, float opacity) {
    if (clear) this->clear();
    glViewport(x, y, width, height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_CULL_FACE);
    glEnable(GL_PROGRAM_POINT_SIZE);
    if (opacity < 1) {  // over a photo
        glClear(GL_DEPTH_BUFFER_BIT);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    }
    glUseProgram(program_);
    glUniform1f(uniform(program_, "opacity"), opacity);
    glUniformMatrix4fv(uniform(program_, "model_view"), 1, GL_FALSE, glm::value_ptr(view));
    glUniformMatrix4fv(uniform(program_, "projection"), 1, GL_FALSE, glm::value_ptr(projection));
    glUniform1f(uniform(program_, "heat_max"), display.heat_max_mm);
    glUniform1i(uniform(program_, "photo_colours"), photo_colours_ ? 1 : 0);
    glUniform1f(uniform(program_, "point_size"), 7.0f);
    glBindVertexArray(vao_);

    if (triangle_index_count_ > 0) {
        glUniform1i(uniform(program_, "mode"), display.heat_map ? 1 : 0);
        glUniform1f(uniform(program_, "depth_bias"), 0.0f);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, triangle_buffer_);
        glDrawElements(GL_TRIANGLES, triangle_index_count_, GL_UNSIGNED_INT, nullptr);
        if (display.wireframe) {
            glUniform1i(uniform(program_, "mode"), 2);
            glUniform3f(uniform(program_, "flat_colour"), 0.42f, 0.36f, 0.33f);  // a shade darker than skin: lines, not a net
            glUniform1f(uniform(program_, "depth_bias"), 2e-4f);
            glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
            glDrawElements(GL_TRIANGLES, triangle_index_count_, GL_UNSIGNED_INT, nullptr);
            glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        }
    } else {  // a point set: every vertex as a point, flat (points have no normals to shade by)
        glUniform1i(uniform(program_, "mode"), display.heat_map ? 1 : 2);
        glUniform3f(uniform(program_, "flat_colour"), 0.86f, 0.70f, 0.60f);
        glUniform1f(uniform(program_, "depth_bias"), 0.0f);
        glUniform1f(uniform(program_, "point_size"), 4.0f);
        glDrawArrays(GL_POINTS, 0, vertex_count_);
        glUniform1f(uniform(program_, "point_size"), 7.0f);
    }
    if (display.landmarks && landmark_count_ > 0) {
        glUniform1i(uniform(program_, "mode"), 2);
        glUniform3f(uniform(program_, "flat_colour"), 0.95f, 0.25f, 0.20f);
        glUniform1f(uniform(program_, "depth_bias"), 1e-3f);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, landmark_buffer_);
        glDrawElements(GL_POINTS, landmark_count_, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
    glUseProgram(0);
    glDisable(GL_BLEND);
}

}  // namespace apathy::viewer
