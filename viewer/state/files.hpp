#pragma once
// The viewer's files, without GL or ImGui: numbered export names (one press, one new file, never a
// replaced one), the recent files list, and directory listings for the file browser panel.
#include "apathy/atomic_file.hpp"

#include <functional>
#include <string>
#include <vector>

namespace apathy::viewer {

/// "dir/apathy.png" -> "dir/apathy-0001.png" when no numbered file exists, else one more than the
/// highest number already there (gaps are not refilled, so the newest file sorts last).
std::string next_numbered_path(const std::string& path);

/// Writes through `write` (a writer taking a path and Existing::keep) under the next numbered
/// name, trying the next number if another process took it meanwhile; with Existing::replace,
/// writes `path` itself. Returns the path written.
std::string write_numbered(const std::string& path, Existing existing, const std::function<void(const std::string&, Existing)>& write);

/// The most recently opened files, newest first, at most `limit`, kept in a small JSON file.
class RecentFiles {
public:
    explicit RecentFiles(std::string store_path, size_t limit = 10);
    /// $XDG_CONFIG_HOME/apathy/recent.json, else ~/.config/apathy/recent.json ("" without a home).
    static std::string default_store();
    const std::vector<std::string>& paths() const { return paths_; }
    /// Moves `path` (made absolute) to the front and saves the list (atomically); a store that
    /// cannot be written is ignored: recent files are a convenience, never an error.
    void add(const std::string& path);

private:
    std::string store_;
    size_t limit_;
    std::vector<std::string> paths_;
};

struct DirectoryEntry {
    std::string name;
    bool is_directory = false;
    unsigned long long bytes = 0;
};

/// The folder's sub-folders, then the files whose names end in one of `extensions` (all files when
/// empty; ".npz", ".json", ...), each group sorted by name, hidden entries left out. InputError
/// naming the folder when it cannot be read.
std::vector<DirectoryEntry> list_directory(const std::string& folder, const std::vector<std::string>& extensions);

}  // namespace apathy::viewer
