#include "thumbnails.hpp"

#include "app_state.hpp"

#include "vertex_materials.hpp"

#include "apathy/hosvd.hpp"
#include "apathy/morph.hpp"

#include <GL/gl.h>
#include <GL/glext.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <utility>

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

namespace {

// Every person's apathy face on the coarse mesh: the kept vertices' rows of the model's
// 3N x L2 L3 matrix times every person's core coefficients, once, instead of all its rows once
// per person. The rows are gathered 256 vertices at a time, so that the window's peak memory at
// start grows by the shapes only.
Eigen::MatrixXd coarse_apathy_shapes(const Model& model, const CoarseMesh& coarse, int persons) {
    const Eigen::MatrixXd& projected = model.hosvd().projected;
    const Eigen::VectorXd expression =
        model.star().available ? model.star().apathy : Eigen::VectorXd(model.hosvd().expression_basis.colwise().mean().transpose());
    Eigen::MatrixXd kron(projected.cols(), persons);
    for (int p = 0; p < persons; ++p) kron.col(p) = core_kron(model.person_coefficients(p), expression);
    const Eigen::Index kept = static_cast<Eigen::Index>(coarse.kept.size()), block = 256;
    Eigen::MatrixXd shapes(3 * kept, persons), rows;
    for (Eigen::Index first = 0; first < kept; first += block) {
        const Eigen::Index count = std::min(block, kept - first);
        rows.resize(3 * count, projected.cols());
        for (Eigen::Index k = 0; k < count; ++k)
            rows.middleRows<3>(3 * k) = projected.middleRows<3>(3 * coarse.kept[static_cast<size_t>(first + k)]);
        shapes.middleRows(3 * first, 3 * count).noalias() = rows * kron;
        for (Eigen::Index k = 0; k < count; ++k)
            shapes.middleRows<3>(3 * (first + k)).colwise() +=
                model.hosvd().mean_shape.segment<3>(3 * coarse.kept[static_cast<size_t>(first + k)]);
    }
    return shapes;
}

// A thumbnail shows the face from the front (+z): the triangles that face the back, the back of
// the head and the insides that face away, are never seen and would cost half the drawing (and
// their vertices half the shapes' rows).
void keep_front_faces(const Eigen::VectorXd& mean_shape, CoarseMesh& coarse) {
    auto point = [&](int k) { return Eigen::Vector3d(mean_shape.segment<3>(3 * coarse.kept[static_cast<size_t>(k)])); };
    Eigen::Index count = 0;
    for (Eigen::Index f = 0; f < coarse.faces.cols(); ++f) {
        const Eigen::Vector3d a = point(coarse.faces(0, f));
        const Eigen::Vector3d normal = (point(coarse.faces(1, f)) - a).cross(point(coarse.faces(2, f)) - a);
        if (normal.z() > -0.25 * normal.norm()) coarse.faces.col(count++) = coarse.faces.col(f);
    }
    coarse.faces.conservativeResize(3, count);
    std::vector<int> renumbered(coarse.kept.size(), -1), kept;
    for (Eigen::Index k = 0; k < coarse.faces.size(); ++k) {
        int& to = renumbered[static_cast<size_t>(coarse.faces.data()[k])];
        if (to < 0) {
            to = static_cast<int>(kept.size());
            kept.push_back(coarse.kept[static_cast<size_t>(coarse.faces.data()[k])]);
        }
        coarse.faces.data()[k] = to;
    }
    // The mean face's extreme vertices stay, in no triangle, so that each person's bounding box,
    // which frames the camera, is still the whole head's.
    const Eigen::Map<const Eigen::Matrix3Xd> points(mean_shape.data(), 3, mean_shape.size() / 3);
    for (int axis = 0; axis < 3; ++axis) {
        Eigen::Index low, high;
        points.row(axis).minCoeff(&low);
        points.row(axis).maxCoeff(&high);
        kept.push_back(static_cast<int>(low));
        kept.push_back(static_cast<int>(high));
    }
    coarse.kept = std::move(kept);
}

}  // namespace

// The coarse mesh and the shapes need no GL: they are made on another thread while the window
// draws its first frames.
PersonThumbnails::Prepared PersonThumbnails::prepare(std::shared_ptr<const Model> shared, int persons) {
    const Model& model = *shared;
    Prepared prepared;
    // 64 cubes along the head's longest side (about 4 mm on the built-in head, a pixel and a
    // half of a tile): 16,000 triangles of the built-in's 49,000, the front-facing ones drawn,
    // the same face at 64 pixels (tests/render/test_thumbnails.cpp compares them). A point set
    // has no triangles to face anywhere: all its kept points are drawn.
    prepared.coarse = cluster_vertices(model.hosvd().mean_shape, model.faces, model.parts.of_vertex, 64);
    if (prepared.coarse.faces.cols() > 0) keep_front_faces(model.hosvd().mean_shape, prepared.coarse);
    prepared.parts.names = model.parts.names;
    if (!model.parts.empty())
        for (int v : prepared.coarse.kept) prepared.parts.of_vertex.push_back(model.parts.of_vertex[static_cast<size_t>(v)]);
    prepared.shapes = coarse_apathy_shapes(model, prepared.coarse, persons);
    return prepared;
}

void PersonThumbnails::start(const std::shared_ptr<const Model>& shared) {
    model_ = shared;
    done_.assign(static_cast<size_t>(std::min(shared->person_count(), kMaxThumbnails)), 0);
    next_ = 0;
    ready_ = false;
    preparing_ = std::async(std::launch::async, &PersonThumbnails::prepare, shared, static_cast<int>(done_.size()));
}

void PersonThumbnails::set_up_drawing() {
    Prepared prepared = preparing_.get();
    coarse_ = std::move(prepared.coarse);
    shapes_ = std::move(prepared.shapes);
    const int kept = static_cast<int>(coarse_.kept.size());
    renderer_.set_topology(coarse_.faces, kept, {});
    renderer_.set_materials(vertex_materials(prepared.parts, kept));
    allocate(model_->person_count());
    ready_ = true;
}

void PersonThumbnails::render(int person) {
    const Eigen::VectorXd shape = shapes_.col(person);
    compute_vertex_normals(shape, coarse_.faces, normals_);
    renderer_.update_vertices(shape.cast<float>(), normals_, nullptr);
    // The face, not the whole head and neck: a sphere a little smaller than the viewer's.
    Camera camera;
    frame_shape(camera, shape, 0.3);
    const int x = (person % columns_) * tile_, y = (person / columns_) * tile_;
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, y, tile_, tile_);
    glClearColor(0.22f, 0.23f, 0.26f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    const DisplayOptions display;  // shaded, no wireframe, no landmarks
    renderer_.draw(camera, display, x, y, tile_, tile_, false);
    done_[static_cast<size_t>(person)] = 1;
}

bool PersonThumbnails::update(const std::shared_ptr<const Model>& shared, std::chrono::milliseconds budget) {
    if (!shared) return false;
    if (shared != model_) start(shared);
    if (all_made()) return false;  // no GL work this frame
    if (!ready_) {
        if (preparing_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return true;
        set_up_drawing();
    }
    const auto until = std::chrono::steady_clock::now() + budget;
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    do {
        render(next_++);
    } while (!all_made() && std::chrono::steady_clock::now() < until);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return !all_made();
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
