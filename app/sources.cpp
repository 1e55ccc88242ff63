#include "sources.hpp"

#include "apathy/cohort.hpp"
#include "apathy/dataset_io.hpp"
#include "apathy/error.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/layouts.hpp"
#include "apathy/model_file.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

namespace apathy {

TrainOptions builtin_train_options(TrainOptions options) {
    // Chosen once on the cohort by the default rule of `apathy train` (docs/MODEL.md), recorded
    // so that every command (and the viewer) has the same model without repeating it;
    // tests/core/report/test_rank_selection.cpp runs the search again and expects this choice.
    if (options.ranks.person_rank == 0) options.ranks.person_rank = kBuiltinPersonRank;
    if (options.ranks.expression_rank == 0) options.ranks.expression_rank = kBuiltinExpressionRank;
    return options;
}

RankReason builtin_rank_reason() {
    RankReason reason;
    reason.rule = "cv";
    reason.summary =
        "chosen by the rank rule on the built-in cohort and recorded (apathy train --data builtin --ranks cv repeats it): L2 = " +
        std::to_string(kBuiltinPersonRank) +
        ", the smallest person rank that keeps every training person to within 3% of their own expression variation; L3 = " +
        std::to_string(kBuiltinExpressionRank) +
        ", the smallest expression rank within 2% of the least star score (held-out levels predicted by the star, and "
        "apathy's spread over leave-one-person-out folds)";
    return reason;
}

bool is_builtin_data(const std::string& data) { return data == "builtin" || data == "procedural"; }

Dataset load_data(const std::string& data, const DatasetReadOptions& options, DatasetReadInfo* info) {
    if (data == "builtin") return builtin_cohort().data.dense();
    if (data == "procedural") return make_cohort().data;  // 100 x 25, 7,342 vertices
    return read_any_dataset(data, options, info);
}

Model train_on_data(const std::string& data, const TrainOptions& options, const DatasetReadOptions& read, DatasetReadInfo* info) {
    if (data == "builtin") {
        const TrainOptions recorded = builtin_train_options(options);
        Model model = train_model(builtin_cohort().data, recorded);
        if (recorded.ranks.person_rank == kBuiltinPersonRank && recorded.ranks.expression_rank == kBuiltinExpressionRank)
            model.rank_reason = builtin_rank_reason();
        return model;
    }
    return train_model(load_data(data, read, info), options);
}

Model load_source(const std::string& source, const TrainOptions& options) {
    const bool dataset = is_builtin_data(source) || std::filesystem::is_directory(source);
    return dataset ? train_on_data(source, options) : load_model(source);
}

std::string pick_source(const std::string& model_path, const std::string& data, const std::string& fallback) {
    if (!model_path.empty() && !data.empty()) throw InputError("give either --model or --data, not both");
    if (!model_path.empty()) return model_path;
    if (!data.empty()) return data;
    return fallback.empty() ? "builtin" : fallback;
}

Model load_or_train(const std::string& model_path, const std::string& data, const TrainOptions& options) {
    if (!model_path.empty() && !data.empty()) throw InputError("give either --model or --data, not both");
    if (!model_path.empty()) return load_model(model_path);
    if (!data.empty()) return train_on_data(data, options);
    throw InputError("one of --model MODEL or --data DIR|builtin is required");
}

}  // namespace apathy

namespace apathy {
namespace {

double parse_number(const std::string& text, const std::string& what) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value)) throw InputError(what + ": '" + text + "' is not a finite number");
    return value;
}

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> parts;
    std::stringstream stream(text);
    std::string part;
    while (std::getline(stream, part, separator)) parts.push_back(part);
    return parts;
}

}  // namespace

Eigen::VectorXd requested_person(const Model& model, const ShapeRequest& r, const Eigen::VectorXd& fallback) {
    if (!r.person.empty() && !r.person_weights.empty()) throw InputError("give --person or --person-weights, not both");
    if (!r.person.empty()) return model.person_coefficients(model.person_index(r.person));
    if (!r.person_weights.empty()) {
        std::vector<std::pair<std::string, double>> weights;
        for (const auto& item : split(r.person_weights, ',')) {
            const size_t eq = item.find('=');
            if (eq == std::string::npos || eq == 0) throw InputError("--person-weights: '" + item + "' is not ID=WEIGHT");
            weights.emplace_back(item.substr(0, eq), parse_number(item.substr(eq + 1), "--person-weights"));
        }
        return model.person_mix(weights);
    }
    if (fallback.size() == 0) throw InputError("needs --person ID or --person-weights ID=W,...");
    return fallback;
}

Eigen::VectorXd requested_expression(const Model& model, const ShapeRequest& r, const Eigen::VectorXd& fallback) {
    const int given = !r.expression.empty() + !r.emotion.empty() + r.apathy + !r.axes.empty();
    if (given > 1) throw InputError("give one of --expression, --emotion/--strength, --apathy, --axes");
    if (!r.expression.empty()) return model.expression_coefficients(model.expression_index(r.expression));
    if (!r.emotion.empty()) return model.emotion_coefficients(r.emotion, r.strength);
    if (r.apathy) return model.apathy_coefficients();
    if (!r.axes.empty()) {
        const auto parts = split(r.axes, ',');
        Eigen::VectorXd c(static_cast<Eigen::Index>(parts.size()));
        for (size_t i = 0; i < parts.size(); ++i) c[static_cast<Eigen::Index>(i)] = parse_number(parts[i], "--axes");
        return model.axes_to_expression(c);
    }
    if (fallback.size() == 0) throw InputError("needs --expression LABEL, --emotion NAME --strength S, --apathy or --axes");
    return fallback;
}

std::vector<std::pair<std::string, Eigen::VectorXd>> named_expressions(const Model& model, const std::string& list_text) {
    std::vector<std::pair<std::string, Eigen::VectorXd>> out;
    for (std::stringstream list(list_text); !list_text.empty() && list.good();) {
        std::string name;
        std::getline(list, name, ',');
        out.push_back({name, model.expression_coefficients(model.expression_index(name))});
    }
    return out;
}

}  // namespace apathy
