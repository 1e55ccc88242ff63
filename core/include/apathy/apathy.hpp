#pragma once
// Everything apathy offers a program that links apathy::core, layer by layer (each layer is a
// target of its own: apathy::model, apathy::io, apathy::data, apathy::photo, apathy::report).

// apathy::model: the method: HOSVD, the star and its apathy, projection pursuit, fits, morphs
#include "apathy/dataset.hpp"
#include "apathy/emotions.hpp"
#include "apathy/error.hpp"
#include "apathy/fit.hpp"
#include "apathy/hosvd.hpp"
#include "apathy/model.hpp"
#include "apathy/morph.hpp"
#include "apathy/pursuit.hpp"
#include "apathy/random.hpp"
#include "apathy/rank_reason.hpp"
#include "apathy/reading.hpp"
#include "apathy/star.hpp"

// apathy::io: files: npz, model files, OBJ, pts, images, datasets, layouts, glTF, plots (SVG, PNG)
#include "apathy/atomic_file.hpp"
#include "apathy/dataset_io.hpp"
#include "apathy/gltf_export.hpp"
#include "apathy/image.hpp"
#include "apathy/layouts.hpp"
#include "apathy/materials.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/model_file.hpp"
#include "apathy/npz.hpp"
#include "apathy/plot.hpp"
#include "apathy/pts.hpp"

// apathy::data: cohorts: the built-in real face, the procedural face, ICT-FaceKit import
#include "apathy/cohort.hpp"
#include "apathy/face_kit.hpp"
#include "apathy/ict_import.hpp"

// apathy::photo: photos: face detection, landmark fits, the photo on the face
#include "apathy/face_detection.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/photo_camera.hpp"
#include "apathy/photo_texture.hpp"

// apathy::report: the paper's experiments, rank and lambda cross-validation, figures
#include "apathy/experiments.hpp"
#include "apathy/figures.hpp"
#include "apathy/rank_selection.hpp"
