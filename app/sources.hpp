#pragma once
// Where the CLI and the viewer get data and models from: a dataset folder, the built-in cohort,
// a model file.
#include "apathy/dataset_io.hpp"
#include "apathy/model.hpp"

#include <string>
#include <utility>
#include <vector>

namespace apathy {

/// Whether a --data value names a built-in cohort (made in memory) rather than a folder:
/// `builtin` (the real face: 100 persons drawn from the built-in ICT-FaceKit derivative) or
/// `procedural` (the procedural face of cohort.hpp).
bool is_builtin_data(const std::string& data);
/// A dataset with its shapes formed: a built-in cohort or a folder. (The built-in real face is
/// 100 x 25 x 24,591 vertices, 1.5 GB dense: train_on_data trains on it without forming it.)
Dataset load_data(const std::string& data, const DatasetReadOptions& options = {}, DatasetReadInfo* info = nullptr);
/// The built-in real face's ranks as `apathy train --ranks cv` chooses them on it (recorded).
constexpr int kBuiltinPersonRank = 38, kBuiltinExpressionRank = 9;
/// The built-in real face's training options: the recorded ranks, each unless given.
TrainOptions builtin_train_options(TrainOptions options);
/// Why the built-in model has those ranks (rule "cv", recorded).
RankReason builtin_rank_reason();
/// Trains on a dataset named as load_data's; the built-in real face trains in factored form,
/// with builtin_train_options.
Model train_on_data(const std::string& data, const TrainOptions& options = {}, const DatasetReadOptions& read = {},
                    DatasetReadInfo* info = nullptr);
/// A model file, or (when `data` is set instead) a model trained in memory on that data.
Model load_or_train(const std::string& model_path, const std::string& data, const TrainOptions& options = {});
/// One string for either: a built-in cohort or a folder is a dataset to train on, anything else a model file.
Model load_source(const std::string& source, const TrainOptions& options = {});
/// The source named by --model or --data (InputError for both), else `fallback` (e.g. a scene's
/// model), else `builtin`.
std::string pick_source(const std::string& model_path, const std::string& data, const std::string& fallback = "");

/// Training expressions named in a comma-separated list ("happiness_4,sadness_4"), with their
/// u3, in the list's order: the targets of a morph (Fig. 7). Empty text gives none; an
/// unknown name is an InputError listing the valid ones.
std::vector<std::pair<std::string, Eigen::VectorXd>> named_expressions(const Model& model, const std::string& list);

}  // namespace apathy

namespace apathy {

/// The person and expression options of `apathy synth` and `apathy-render`, as given.
struct ShapeRequest {
    std::string person;          ///< --person ID
    std::string person_weights;  ///< --person-weights ID=W,ID=W
    std::string expression;      ///< --expression LABEL
    std::string emotion;         ///< --emotion NAME (with strength)
    double strength = 0;
    bool apathy = false;  ///< --apathy
    std::string axes;     ///< --axes c1,c2,...
};

/// u2 for the request, or `fallback` when it names no person (empty fallback: InputError).
Eigen::VectorXd requested_person(const Model& model, const ShapeRequest& request, const Eigen::VectorXd& fallback = {});
/// u3 for the request, or `fallback` when it names no expression (empty fallback: InputError).
Eigen::VectorXd requested_expression(const Model& model, const ShapeRequest& request, const Eigen::VectorXd& fallback = {});

}  // namespace apathy
