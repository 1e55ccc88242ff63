#include "files.hpp"

#include "apathy/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace apathy::viewer {

namespace fs = std::filesystem;

std::string next_numbered_path(const std::string& path) {
    const fs::path p(path);
    const std::string stem = p.stem().string(), extension = p.extension().string();
    const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    int highest = 0;
    std::error_code error;
    for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
        const std::string name = it->path().filename().string();
        // stem-NNNN.ext: four or more digits between the stem's dash and the extension.
        if (name.size() < stem.size() + 1 + 4 + extension.size() || name.compare(0, stem.size() + 1, stem + "-") != 0 ||
            name.compare(name.size() - extension.size(), extension.size(), extension) != 0)
            continue;
        const std::string digits = name.substr(stem.size() + 1, name.size() - stem.size() - 1 - extension.size());
        if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
        highest = std::max(highest, std::stoi(digits));
    }
    char number[16];
    std::snprintf(number, sizeof number, "-%04d", highest + 1);
    return (p.parent_path() / (stem + number + extension)).string();
}

std::string write_numbered(const std::string& path, Existing existing, const std::function<void(const std::string&, Existing)>& write) {
    if (existing == Existing::replace) {
        write(path, Existing::replace);
        return path;
    }
    for (int attempt = 0;; ++attempt) {
        const std::string candidate = next_numbered_path(path);
        try {
            write(candidate, Existing::keep);
            return candidate;
        } catch (const FileExistsError&) {
            if (attempt >= 20) throw;  // another writer keeps taking the names: say so
        }
    }
}

RecentFiles::RecentFiles(std::string store_path, size_t limit) : store_(std::move(store_path)), limit_(limit) {
    if (store_.empty()) return;
    try {
        const auto list = nlohmann::json::parse(read_file(store_));
        for (const auto& item : list.at("recent"))
            if (item.is_string() && paths_.size() < limit_) paths_.push_back(item.get<std::string>());
    } catch (const std::exception&) {
        paths_.clear();  // no store yet, or an unreadable one: start empty
    }
}

std::string RecentFiles::default_store() {
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) return (fs::path(xdg) / "apathy" / "recent.json").string();
    if (const char* home = std::getenv("HOME"); home && *home) return (fs::path(home) / ".config" / "apathy" / "recent.json").string();
    return "";
}

void RecentFiles::add(const std::string& path) {
    std::error_code error;
    const fs::path absolute = fs::absolute(path, error);
    const std::string entry = error ? path : absolute.lexically_normal().string();
    paths_.erase(std::remove(paths_.begin(), paths_.end(), entry), paths_.end());
    paths_.insert(paths_.begin(), entry);
    if (paths_.size() > limit_) paths_.resize(limit_);
    if (store_.empty()) return;
    try {
        fs::create_directories(fs::path(store_).parent_path(), error);
        write_file_atomically(store_, nlohmann::json{{"recent", paths_}}.dump(2) + "\n", Existing::replace);
    } catch (const std::exception&) {
        // A read-only home keeps the list for this session only.
    }
}

std::vector<DirectoryEntry> list_directory(const std::string& folder, const std::vector<std::string>& extensions) {
    std::error_code error;
    fs::directory_iterator it(folder.empty() ? "." : folder, error);
    if (error) throw InputError(folder, "cannot be listed (" + error.message() + ")");
    std::vector<DirectoryEntry> folders, files;
    for (fs::directory_iterator end; it != end; it.increment(error)) {
        if (error) throw InputError(folder, "cannot be listed (" + error.message() + ")");
        const std::string name = it->path().filename().string();
        if (name.empty() || name[0] == '.') continue;
        std::error_code kind_error;
        if (it->is_directory(kind_error)) {
            folders.push_back({name, true, 0});
            continue;
        }
        const bool wanted = extensions.empty() || std::any_of(extensions.begin(), extensions.end(), [&](const std::string& ext) {
                                return name.size() >= ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0;
                            });
        if (wanted) files.push_back({name, false, static_cast<unsigned long long>(it->file_size(kind_error))});
    }
    auto by_name = [](const DirectoryEntry& a, const DirectoryEntry& b) { return a.name < b.name; };
    std::sort(folders.begin(), folders.end(), by_name);
    std::sort(files.begin(), files.end(), by_name);
    folders.insert(folders.end(), files.begin(), files.end());
    return folders;
}

}  // namespace apathy::viewer
