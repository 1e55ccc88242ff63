// The file browser panel, the recent files menu and the help window.
#include "ui_parts.hpp"

#include <imgui.h>

#include <cstdio>
#include <filesystem>

namespace apathy::viewer {
namespace fs = std::filesystem;
namespace {

std::string& field_of(UiContext& ui, FileBrowser::Purpose purpose) {
    switch (purpose) {
        case FileBrowser::Purpose::open_photo:
            return ui.photo_path;
        case FileBrowser::Purpose::open_points:
            return ui.photo_points_path;
        case FileBrowser::Purpose::open_model:
            break;
    }
    return ui.paths.load;
}

/// Fills the purpose's field with `path` and runs what the field is for.
void choose(AppState& s, UiContext& ui, FileBrowser::Purpose purpose, const std::string& path) {
    field_of(ui, purpose) = path;
    switch (purpose) {
        case FileBrowser::Purpose::open_model:
            ui.requests.load = true;
            break;  // the host opens it (and remembers it)
        case FileBrowser::Purpose::open_photo:
            open_photo(s, path, ui.photo_points_path);
            if (s.error.empty() && ui.recent) ui.recent->add(path);
            break;
        case FileBrowser::Purpose::open_points:
            break;  // used by the next "open photo"
    }
}

void list_folder(FileBrowser& b) {
    b.error.clear();
    b.selected.clear();
    try {
        b.entries = list_directory(b.folder, b.extensions);
    } catch (const std::exception& e) {
        b.entries.clear();
        b.error = e.what();
    }
}

/// The desktop's own file dialog (zenity), blocking until it closes; "" when cancelled.
std::string zenity_choice(const char* title) {
    std::string command = std::string("zenity --file-selection --title='") + title + "' 2>/dev/null";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return "";
    char line[4096] = "";
    const bool got = std::fgets(line, sizeof line, pipe) != nullptr;
    pclose(pipe);
    std::string path = got ? line : "";
    while (!path.empty() && (path.back() == '\n' || path.back() == '\r')) path.pop_back();
    return path;
}

const char* title_of(FileBrowser::Purpose purpose) {
    switch (purpose) {
        case FileBrowser::Purpose::open_photo:
            return "Open a photo";
        case FileBrowser::Purpose::open_points:
            return "Open a .pts landmark file";
        case FileBrowser::Purpose::open_model:
            break;
    }
    return "Open a model, scene or dataset folder";
}

}  // namespace

void open_file_browser(UiContext& ui, FileBrowser::Purpose purpose) {
    FileBrowser& b = ui.browser;
    b.open = true;
    b.purpose = purpose;
    switch (purpose) {
        case FileBrowser::Purpose::open_model:
            b.extensions = {".npz", ".json"};
            break;
        case FileBrowser::Purpose::open_photo:
            b.extensions = {".jpg", ".jpeg", ".png", ".bmp", ".tga", ".gif", ".pnm", ".ppm"};
            break;
        case FileBrowser::Purpose::open_points:
            b.extensions = {".pts"};
            break;
    }
    std::error_code error;
    const std::string& current = field_of(ui, purpose);
    fs::path folder = current.empty() ? fs::current_path(error) : fs::absolute(current, error).parent_path();
    if (!fs::is_directory(folder, error)) folder = fs::current_path(error);
    b.folder = folder.lexically_normal().string();
    list_folder(b);
}

void browse_button(UiContext& ui, FileBrowser::Purpose purpose) {
    ImGui::PushID(static_cast<int>(purpose));
    if (ImGui::SmallButton("browse")) open_file_browser(ui, purpose);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", title_of(purpose));
    if (ui.recent && !ui.recent->paths().empty()) {
        same_line_if_fits(button_width("recent"));
        if (ImGui::SmallButton("recent")) ImGui::OpenPopup("recent files");
        if (ImGui::BeginPopup("recent files")) {
            for (const std::string& path : ui.recent->paths())
                if (ImGui::Selectable(path.c_str())) field_of(ui, purpose) = path;
            ImGui::EndPopup();
        }
    }
    ImGui::PopID();
}

void file_browser_window(AppState& s, UiContext& ui) {
    FileBrowser& b = ui.browser;
    if (!b.open) return;
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowSize(ImVec2(std::min(620.0f * ui.dpi_scale, display.x - 20), std::min(440.0f * ui.dpi_scale, display.y - 20)),
                             ImGuiCond_Appearing);
    ImGui::SetNextWindowPos(ImVec2(display.x / 2, display.y / 2), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (!ImGui::Begin(title_of(b.purpose), &b.open, ImGuiWindowFlags_NoCollapse)) {
        ImGui::End();
        return;
    }
    if (ImGui::Button("up")) {
        b.folder = fs::path(b.folder).parent_path().string();
        list_folder(b);
    }
    ImGui::SameLine();
    char folder[1024];
    std::snprintf(folder, sizeof folder, "%s", b.folder.c_str());
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputText("##folder", folder, sizeof folder, ImGuiInputTextFlags_EnterReturnsTrue)) {
        b.folder = folder;
        list_folder(b);
    }
    if (!b.error.empty()) ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", b.error.c_str());
    std::string chosen;
    const float footer = ImGui::GetFrameHeightWithSpacing() * 2;
    if (ImGui::BeginChild("entries", ImVec2(0, -footer), true)) {
        for (const DirectoryEntry& e : b.entries) {
            char label[600];
            if (e.is_directory)
                std::snprintf(label, sizeof label, "%s/", e.name.c_str());
            else
                std::snprintf(label, sizeof label, "%s  (%.1f MB)", e.name.c_str(), static_cast<double>(e.bytes) / 1e6);
            if (ImGui::Selectable(label, e.name == b.selected, ImGuiSelectableFlags_AllowDoubleClick)) {
                if (e.is_directory && (ImGui::IsMouseDoubleClicked(0) || b.purpose != FileBrowser::Purpose::open_model)) {
                    b.folder = (fs::path(b.folder) / e.name).string();
                    list_folder(b);
                    break;
                }
                b.selected = e.name;
                if (ImGui::IsMouseDoubleClicked(0)) chosen = (fs::path(b.folder) / e.name).string();
            }
        }
    }
    ImGui::EndChild();
    ImGui::TextDisabled("%s", b.purpose == FileBrowser::Purpose::open_model
                                  ? "a dataset folder: select it and press open; double-click enters it"
                                  : "double-click a file to open it");
    if (ImGui::Button("open") && !b.selected.empty()) chosen = (fs::path(b.folder) / b.selected).string();
    ImGui::SameLine();
    if (ImGui::Button("cancel")) b.open = false;
    if (ui.zenity) {
        ImGui::SameLine();
        if (ImGui::Button("desktop dialog")) chosen = zenity_choice(title_of(b.purpose));
    }
    ImGui::End();
    if (!chosen.empty()) {
        b.open = false;
        choose(s, ui, b.purpose, chosen);
    }
}

const std::vector<std::pair<std::string, std::string>>& shortcut_list() {
    static const std::vector<std::pair<std::string, std::string>> keys = {
        {"S", "screenshot (a new numbered file each press)"},
        {"F", "frame the face (the View panel's reset)"},
        {"H", "hide or show the panels"},
        {"Ctrl+Z", "undo (person, expression, model)"},
        {"Ctrl+Shift+Z, Ctrl+Y", "redo"},
        {"Ctrl+O", "open a model, scene or dataset (file browser)"},
        {"Ctrl+Q", "quit"},
        {"F1, ?", "this help"},
        {"Esc, Enter", "close a message"},
        {"left drag", "orbit the face"},
        {"right or middle drag", "pan"},
        {"wheel", "zoom"},
        {"Ctrl+click a slider", "type a value"},
        {"drag strength", "0.01 per pixel (Shift faster, Alt slower)"},
    };
    return keys;
}

void help_window(UiContext& ui) {
    if (!ui.show_help) return;
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos(ImVec2(display.x / 2, display.y / 2), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("Keys and mouse", &ui.show_help, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
        if (ImGui::BeginTable("keys", 2)) {
            for (const auto& [key, what] : shortcut_list()) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(key.c_str());
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(what.c_str());
            }
            ImGui::EndTable();
        }
        if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) ui.show_help = false;
    }
    ImGui::End();
}

}  // namespace apathy::viewer
