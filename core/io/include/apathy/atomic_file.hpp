#pragma once
#include "apathy/error.hpp"

#include <string>
#include <vector>

namespace apathy {

/// What a writer does when its target already exists. Every writer takes one and defaults to
/// `keep`: replacing a user's file takes an explicit --force (or the viewer's "replace" box).
enum class Existing { keep, replace };

/// A write refused because the target exists and Existing::keep was asked for. Front ends add
/// their own remedy (the CLI's --force, the viewer's checkbox).
class FileExistsError : public InputError {
public:
    explicit FileExistsError(const std::string& path) : InputError(path, "already exists, not replaced") {}
};

/// Writes `bytes` to `path` so that no reader, and no interrupted run, ever leaves a half-written
/// file: the data go to an unnamed temporary file in the target's folder (O_TMPFILE), are
/// flushed, and only then get the target's name. A process killed before that leaves nothing.
/// With Existing::keep an existing target is never touched (FileExistsError), also when another
/// process creates it meanwhile. Devices and pipes are written in place. InputError naming
/// `path` when the folder is not writable.
void write_file_atomically(const std::string& path, const std::string& bytes, Existing existing = Existing::keep);

/// For writers of several files: throws FileExistsError for the first of `paths` that exists
/// (with Existing::keep), before anything is written.
void refuse_existing(const std::vector<std::string>& paths, Existing existing);

/// Reads a whole file; throws InputError naming `path` when it cannot be opened.
std::string read_file(const std::string& path);

}  // namespace apathy
