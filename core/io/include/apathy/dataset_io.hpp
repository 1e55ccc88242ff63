#pragma once
// The dataset interchange format (see docs/DATASET.md): a folder of OBJ files with a manifest,
// read with a binary cache beside it, and written atomically.
#include "apathy/atomic_file.hpp"
#include "apathy/dataset.hpp"

#include <string>
#include <utility>
#include <vector>

namespace apathy {

/// {"names": [...], "runs": [[part, first vertex, count], ...]}: compact, as parts are contiguous.
std::string parts_to_json(const VertexParts& parts);
/// The inverse; InputError naming `source` when malformed or not covering `vertex_count` vertices.
VertexParts parts_from_json(const std::string& text, int vertex_count, const std::string& source);

struct DatasetReadOptions {
    bool use_cache = true;  ///< read and write the binary cache (see docs/DATASET.md)
    bool impute = false;    ///< complete missing shapes by low-rank imputation instead of refusing
};
struct DatasetReadInfo {
    bool from_cache = false;  ///< the shapes came from a valid cache
    bool cache_written = false;
    std::string cache_note;                    ///< why an existing cache was not used, if it was not
    std::vector<std::pair<int, int>> imputed;  ///< (person, expression) completed by imputation
};

/// Reads a dataset folder: manifest.csv (header `file,person,emotion,level`) and the
/// OBJ files it names, plus an optional landmarks.json ({"ibug68": [indices...]}) and
/// parts.json (parts_to_json).
/// Every defect is an InputError naming the file and, where there is one, the line; missing
/// shapes are listed (or imputed, with options.impute). The first read writes
/// `.apathy-cache.npz` beside the manifest, reused while every source keeps its size and
/// modification time; a stale or corrupt cache is rebuilt.
Dataset read_dataset(const std::string& folder, const DatasetReadOptions& options = {}, DatasetReadInfo* info = nullptr);

/// Writes a dataset folder in the interchange format, atomically per file, manifest last. With
/// Existing::keep nothing is written when any of the files exists (FileExistsError).
void write_dataset(const Dataset& data, const std::string& folder, Existing existing = Existing::keep);
/// The same, forming one shape at a time.
void write_dataset(const FactoredDataset& data, const std::string& folder, Existing existing = Existing::keep);

/// Writes `folder`/truth: apathy_<person>.obj for each column of `apathy_shapes`, then truth.json
/// (the generators' recorded parameters). Checks for existing files first, as write_dataset.
void write_truth(const std::string& folder, const std::vector<std::string>& persons, const Eigen::MatrixXd& apathy_shapes,
                 const Eigen::Matrix3Xi& faces, const std::string& truth_json, Existing existing = Existing::keep);
/// The paths write_truth would write.
std::vector<std::string> truth_paths(const std::string& folder, const std::vector<std::string>& persons);

}  // namespace apathy
