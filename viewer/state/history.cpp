#include "history.hpp"

namespace apathy::viewer {
namespace {

bool same(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return a.size() == b.size() && a == b; }

}  // namespace

bool FaceState::operator==(const FaceState& o) const {
    return model == o.model && model_source == o.model_source && same(person, o.person) && same(person_weights, o.person_weights) &&
           morph_a == o.morph_a && morph_b == o.morph_b && morph_t == o.morph_t && same(expression, o.expression) && emotion == o.emotion &&
           strength == o.strength;
}

FaceState face_of(const AppState& s) {
    return FaceState{s.model,   s.model_source, s.person,     s.person_weights, s.morph_a,
                     s.morph_b, s.morph_t,      s.expression, s.emotion,        s.strength};
}

void restore_face(AppState& s, const FaceState& f) {
    if (s.model != f.model) {
        // Another model: a fresh state for it (camera framed, photo closed), then the face.
        s = make_state(f.model, f.model_source);
    }
    s.person = f.person;
    s.person_weights = f.person_weights;
    s.morph_a = f.morph_a, s.morph_b = f.morph_b, s.morph_t = f.morph_t;
    s.expression = f.expression;
    s.emotion = f.emotion, s.strength = f.strength;
    ++s.person_version, ++s.expression_version;
}

void History::commit(const AppState& state) {
    FaceState now = face_of(state);
    if (!done_.empty() && done_.back() == now) return;
    done_.push_back(std::move(now));
    undone_.clear();
    while (done_.size() > limit_) done_.pop_front();
}

bool History::undo(AppState& state) {
    commit(state);  // an edit not yet recorded is the step undone
    if (done_.size() < 2) return false;
    undone_.push_back(std::move(done_.back()));
    done_.pop_back();
    restore_face(state, done_.back());
    return true;
}

bool History::redo(AppState& state) {
    if (!(done_.empty() || done_.back() == face_of(state))) return false;  // edited since the undo: nothing to redo
    if (undone_.empty()) return false;
    done_.push_back(std::move(undone_.back()));
    undone_.pop_back();
    restore_face(state, done_.back());
    return true;
}

}  // namespace apathy::viewer
