#pragma once
// What the viewer's panel files (ui.cpp, ui_plot.cpp, ui_files.cpp) share.
#include "history.hpp"
#include "ui.hpp"

#include <exception>

namespace apathy::viewer {

/// Runs a person or expression action; a failure becomes the window's error message and the face
/// stays as it was. Only the face is kept aside (every slider event comes through here: a copy of
/// the whole state would copy the photo and its edit each time).
template <typename F>
void guarded(AppState& s, F&& action) {
    const FaceState before = face_of(s);
    const bool textured = s.photo.textured;
    try {
        action();
    } catch (const std::exception& e) {
        restore_face(s, before);
        s.photo.textured = textured;
        s.error = e.what();
    }
}

/// A grey explanatory line, wrapped to the panel's width (never cut off).
void caption(const char* text);
/// The width a button (or a SmallButton: it drops only the vertical padding) or a checkbox with
/// this label takes.
float button_width(const char* label);
float checkbox_width(const char* label);
/// SameLine when an item `width` wide still fits before the panel's right edge, else the next item
/// starts a line of its own: a fixed SameLine cut "3/4" to "3/" and "heat map" off at 800 x 600.
void same_line_if_fits(float width);

void plot_panel(AppState& s, UiContext& ui);
/// The file browser window, when open; a chosen file fills its field and runs its action.
void file_browser_window(AppState& s, UiContext& ui);
/// A "..." button that opens the browser for `purpose` (and a "recent" menu where there are some).
void browse_button(UiContext& ui, FileBrowser::Purpose purpose);
/// The F1 window: every key and mouse action.
void help_window(UiContext& ui);

}  // namespace apathy::viewer
