#pragma once
// Internal to the dataset readers: the binary cache of a dataset folder (see dataset_cache.cpp)
// and the error they share for missing shapes.
#include "apathy/dataset.hpp"
#include "apathy/error.hpp"

#include <optional>
#include <string>
#include <vector>

namespace apathy {

std::string cache_path(const std::string& folder);
/// The files' names, sizes and modification times, as the JSON the cache records.
std::string source_signature(const std::string& folder, const std::vector<std::string>& files);
/// The cached dataset when the cache exists, is intact and matches `signature`; else nullopt
/// with `note` saying why (empty when there was no cache).
std::optional<Dataset> read_dataset_cache(const std::string& folder, const std::string& signature, std::string& note);
/// Whether `text` is valid UTF-8. Labels, IDs and file names go into JSON (cache, model header,
/// reports), which must be UTF-8, so the readers refuse anything else where they meet it.
bool is_valid_utf8(const std::string& text);

/// The error for a dataset with missing shapes: how many, the first twelve, and what to do.
InputError missing_shapes_error(const std::string& source, const std::vector<std::string>& missing, int total);

/// Writes the cache atomically; false (and nothing written) when the folder is not writable.
bool write_dataset_cache(const std::string& folder, const Dataset& data, const std::string& signature);

}  // namespace apathy
