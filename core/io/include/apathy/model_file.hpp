#pragma once
// The model file: a NumPy .npz archive (uncompressed ZIP of .npy arrays) with a JSON header
// entry. Documented in docs/MODEL_FORMAT.md; readable with numpy alone.
#include "apathy/atomic_file.hpp"
#include "apathy/model.hpp"

#include <string>

namespace apathy {

constexpr int kModelFormatVersion = 1;

/// Serialises a model to bytes. The same model gives the same bytes.
std::string model_bytes(const Model& model);
/// Parses model bytes; InputError naming `source` for a foreign, truncated, corrupt or
/// wrong-version file, or arrays whose shapes disagree.
Model model_from_bytes(const std::string& bytes, const std::string& source);

/// Writes atomically (temporary file, then rename).
void save_model(const Model& model, const std::string& path, Existing existing = Existing::keep);
Model load_model(const std::string& path);

}  // namespace apathy
