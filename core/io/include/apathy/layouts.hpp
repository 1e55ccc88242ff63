#pragma once
// Datasets in the folder layouts of public databases, read as they come:
//  - BU-3DFE: one folder per person (F0001 .., M0001 ..), its 83 feature points per scan in
//    F0001_AN01WH_F3D.bnd (expression codes NE, AN, DI, FE, HA, SA, SU; levels 00 for neutral,
//    01-04 otherwise; a two-letter ethnicity code). A points-only dataset (no faces).
//  - FaceWarehouse: Tester_<n>/Blendshape/shape_<k>.obj, k = 0 the neutral; the other shapes
//    are labelled blendshape_<k> with no emotion levels, so the star is unavailable.
// read_any_dataset picks the layout by what the folder holds. See docs/DATASET.md.
#include "apathy/dataset.hpp"
#include "apathy/dataset_io.hpp"

#include <string>

namespace apathy {

enum class DatasetLayout { apathy, bu3dfe, facewarehouse };
/// The layout of a folder: manifest.csv, F0001/... .bnd files, or Tester_*/Blendshape/.
/// InputError naming the folder when it is none of them.
DatasetLayout detect_layout(const std::string& folder);

Dataset read_bu3dfe(const std::string& folder, const DatasetReadOptions& options = {});
Dataset read_facewarehouse(const std::string& folder, const DatasetReadOptions& options = {});
/// Any of the three, by detect_layout.
Dataset read_any_dataset(const std::string& folder, const DatasetReadOptions& options = {}, DatasetReadInfo* info = nullptr);

/// One BU-3DFE .bnd file: 83 lines of "x y z" or "index x y z"; InputError naming file and line.
Eigen::VectorXd read_bnd(const std::string& path);

}  // namespace apathy
