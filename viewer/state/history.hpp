#pragma once
// Undo and redo over the viewer's state (Ctrl+Z, Ctrl+Shift+Z). The state is plain data, so the
// history keeps copies of what a user changes: the model, the person and the expression. The
// camera, the display options and the photo are views of the face, not edits of it, and are left
// alone (as Blender leaves the view out of its undo history).
#include "app_state.hpp"

#include <deque>

namespace apathy::viewer {

/// What the person and expression actions change: a step of the undo history, and what a refused
/// action puts back (a copy of this, not of the whole state with its photos).
struct FaceState {
    std::shared_ptr<const Model> model;
    std::string model_source;
    Eigen::VectorXd person, person_weights;
    int morph_a = 0, morph_b = 1;
    float morph_t = 0;
    Eigen::VectorXd expression;
    int emotion = 0;
    float strength = 0;
    bool operator==(const FaceState& o) const;
};
FaceState face_of(const AppState& s);
/// Puts a face back; another model than the state's gives a fresh state for it (camera framed,
/// photo closed) first.
void restore_face(AppState& s, const FaceState& face);

class History {
public:
    explicit History(size_t limit = 200) : limit_(limit) {}
    /// Records the state when its face differs from the last recorded one (the viewer calls this
    /// whenever no mouse button is held, so a whole slider drag is one step). Clears the redo list.
    void commit(const AppState& state);
    /// Steps back / forward; false (and the state untouched) when there is nothing to undo / redo.
    bool undo(AppState& state);
    bool redo(AppState& state);
    size_t undo_steps() const { return done_.empty() ? 0 : done_.size() - 1; }
    size_t redo_steps() const { return undone_.size(); }

private:
    std::deque<FaceState> done_;    // back() is the current face
    std::deque<FaceState> undone_;  // back() is the next redo
    size_t limit_;
};

}  // namespace apathy::viewer
