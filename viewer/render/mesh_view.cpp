#include "mesh_view.hpp"

#include <algorithm>

namespace apathy::viewer {

MeshView::MeshView() = default;

void MeshView::sync(const AppState& s) {
    const Model& m = *s.model;
    bool person_changed = s.person_version != person_version_, expression_changed = s.expression_version != expression_version_;
    if (model_ != s.model) {
        model_ = s.model;
        morpher_ = std::make_unique<Morpher>(m);
        std::vector<int> landmarks;
        auto it = m.landmarks.find("ibug68");
        if (it == m.landmarks.end() && !m.landmarks.empty()) it = m.landmarks.begin();
        if (it != m.landmarks.end()) landmarks = it->second;
        renderer_.set_topology(m.faces, m.vertex_count(), landmarks);
        renderer_.set_materials(vertex_materials(m.parts, m.vertex_count()));
        texture_generation_ = 0;
        person_changed = expression_changed = true;
    }
    // The photo's colours on the mesh while textured, else the parts' materials.
    const bool textured = s.photo.textured && s.photo.fitted && s.photo.texture.cols() == m.vertex_count();
    const uint64_t wanted = textured ? s.photo.texture_generation : 0;
    if (wanted != texture_generation_) {
        if (textured)
            renderer_.set_materials(photo_materials(s.photo.texture), true);
        else
            renderer_.set_materials(vertex_materials(m.parts, m.vertex_count()));
        texture_generation_ = wanted;
    }
    if (!person_changed && !expression_changed && heat_was_on_ == s.display.heat_map) return;
    if (person_changed) {
        morpher_->set_person(s.person);
        // The heat map's reference: this person at apathy (or at the mean expression).
        const Eigen::VectorXd reference =
            m.star().available ? m.star().apathy : Eigen::VectorXd(m.hosvd().expression_basis.colwise().mean().transpose());
        morpher_->set_expression(reference);
        apathy_shape_ = morpher_->shape();
    }
    morpher_->set_expression(s.expression);
    const Eigen::VectorXf* heat = nullptr;
    if (s.display.heat_map) {
        const Eigen::VectorXd& shape = morpher_->shape();
        heat_.resize(shape.size() / 3);
        for (Eigen::Index v = 0; v < heat_.size(); ++v)
            heat_[v] = static_cast<float>((shape.segment<3>(3 * v) - apathy_shape_.segment<3>(3 * v)).norm());
        heat = &heat_;
    }
    renderer_.update_vertices(morpher_->positions(), morpher_->normals(), heat);
    heat_was_on_ = s.display.heat_map;
    person_version_ = s.person_version;
    expression_version_ = s.expression_version;
}

void MeshView::draw(const AppState& s, int x, int y, int width, int height, bool clear) {
    const bool edited = s.photo.edit && s.photo.edited.width > 0;
    if (!edited && (!s.photo.shown || s.photo.image.width == 0)) {
        renderer_.draw(s.camera, s.display, x, y, width, height, clear);
        return;
    }
    // The uploaded image is the photo or its edit: turning the edit off must bring the photo back.
    if (photo_generation_ != s.photo.generation || photo_is_edited_ != edited) {
        renderer_.set_photo(edited ? s.photo.edited : s.photo.image);
        photo_generation_ = s.photo.generation;
        photo_is_edited_ = edited;
    }
    if (edited) {  // the photo itself, edited: no mesh over it
        if (clear) renderer_.clear();
        int px, py, pw, ph;
        photo_viewport(s, x, y, width, height, px, py, pw, ph);
        renderer_.draw_photo(px, py, pw, ph);
        return;
    }
    int px, py, pw, ph;
    photo_viewport(s, x, y, width, height, px, py, pw, ph);
    glm::mat4 view, projection;
    photo_view(s.photo.camera, s.photo.image.width, s.photo.image.height, s.camera.scene_radius, view, projection);
    renderer_.draw_photo(px, py, pw, ph);
    renderer_.draw(view, projection, s.display, px, py, pw, ph, false, 0.6f);
}

void photo_viewport(const AppState& s, int x, int y, int width, int height, int& px, int& py, int& pw, int& ph) {
    const double scale = std::min(static_cast<double>(width) / s.photo.image.width, static_cast<double>(height) / s.photo.image.height);
    pw = std::max(1, static_cast<int>(s.photo.image.width * scale));
    ph = std::max(1, static_cast<int>(s.photo.image.height * scale));
    px = x + (width - pw) / 2;
    py = y + (height - ph) / 2;
}

}  // namespace apathy::viewer
