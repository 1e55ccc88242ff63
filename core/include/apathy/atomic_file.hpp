#pragma once
#include <string>

namespace apathy {

/// Writes `bytes` to `path` so that a reader never sees a half-written file: the data go to
/// a temporary file in the same folder, are flushed, and the temporary is renamed over `path`.
/// Throws InputError naming `path` when the folder is not writable.
void write_file_atomically(const std::string& path, const std::string& bytes);

/// Reads a whole file; throws InputError naming `path` when it cannot be opened.
std::string read_file(const std::string& path);

}  // namespace apathy
