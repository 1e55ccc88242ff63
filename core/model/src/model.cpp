#include "apathy/model.hpp"
#include "apathy/model_kernels.hpp"

#include "apathy/error.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace apathy {

double Model::shape_scale() const {
    const double count = static_cast<double>(std::max(1, person_count() * expression_count()));
    return std::max(hosvd_.total_energy / count, 1e-300);
}

int Model::person_index(const std::string& id) const {
    auto it = std::find(persons.begin(), persons.end(), id);
    if (it == persons.end()) {
        std::string hint = persons.empty() ? "" : " (persons are " + persons.front() + ".." + persons.back() + ")";
        throw InputError("unknown person '" + id + "'" + hint);
    }
    return static_cast<int>(it - persons.begin());
}

int Model::expression_index(const std::string& label) const {
    for (size_t j = 0; j < expressions.size(); ++j)
        if (expressions[j].name() == label) return static_cast<int>(j);
    std::string hint = expressions.empty() ? "" : " (e.g. " + expressions.back().name() + ")";
    throw InputError("unknown expression '" + label + "'" + hint);
}

int Model::neutral_index() const {
    for (size_t j = 0; j < expressions.size(); ++j)
        if (expressions[j].is_neutral()) return static_cast<int>(j);
    return -1;
}

Eigen::VectorXd Model::person_coefficients(int person) const { return hosvd_.person_basis.row(person).transpose(); }

Eigen::VectorXd Model::expression_coefficients(int expression) const { return hosvd_.expression_basis.row(expression).transpose(); }

Eigen::VectorXd Model::person_mix(const std::vector<std::pair<std::string, double>>& weights) const {
    if (weights.empty()) throw InputError("person mix needs at least one ID=WEIGHT");
    Eigen::VectorXd u2 = Eigen::VectorXd::Zero(person_rank());
    for (const auto& [id, weight] : weights) {
        if (!std::isfinite(weight)) throw InputError("weight of person '" + id + "' is not a finite number");
        u2 += weight * person_coefficients(person_index(id));
    }
    return u2;
}

Eigen::VectorXd Model::emotion_coefficients(const std::string& emotion, double strength) const {
    if (!star_.available) throw InputError("this model has no emotion levels, so no emotion lines");
    if (!std::isfinite(strength)) throw InputError("strength is not a finite number");
    const int line = star_.line_of(emotion);
    if (line < 0) {
        std::string names;
        for (const auto& l : star_.lines) names += (names.empty() ? "" : ", ") + l.emotion;
        throw InputError("unknown emotion '" + emotion + "' (the model has " + names + ")");
    }
    return star_.point(line, strength);
}

Eigen::VectorXd Model::apathy_coefficients() const {
    if (!star_.available) throw InputError("this model has no emotion levels, so no point of apathy");
    return star_.apathy;
}

Eigen::VectorXd Model::axes_to_expression(const Eigen::VectorXd& c) const {
    if (pursuit_.axes.size() == 0) throw InputError("this model has no apathy-centred axes");
    if (c.size() != pursuit_.axes.cols()) throw InputError("expected " + std::to_string(pursuit_.axes.cols()) + " axis coordinates");
    return star_.apathy + pursuit_.axes * c;
}

Eigen::VectorXd Model::expression_to_axes(const Eigen::VectorXd& u3) const {
    if (pursuit_.axes.size() == 0) throw InputError("this model has no apathy-centred axes");
    return pursuit_.to_axes * (u3 - star_.apathy);
}

Eigen::VectorXd Model::synthesize(const Eigen::VectorXd& u2, const Eigen::VectorXd& u3) const {
    if (u2.size() != person_rank() || u3.size() != expression_rank()) throw InputError("coefficient sizes do not match the model's ranks");
    Eigen::VectorXd shape = hosvd_.mean_shape + contract(hosvd_.projected, u2, u3);
    // Far-out coefficients (a strength of 1e300, say) would give a shape no reader accepts.
    if (!shape.allFinite() || shape.cwiseAbs().maxCoeff() > kMaxCoordinate)
        throw InputError("the shape is out of range (|x| <= 1e7 mm): the coefficients are too large");
    return shape;
}

void Model::set_star(StarStructure star, PursuitBasis pursuit) {
    const Eigen::Index L3 = hosvd_.expression_basis.cols();
    if (star.available) {
        if (star.apathy.size() != L3) throw Error("model: the point of apathy does not match the expression rank");
        for (const EmotionLine& line : star.lines) {
            if (line.direction.size() != L3) throw Error("model: emotion line '" + line.emotion + "' does not match the expression rank");
            for (const int j : line.expressions)
                if (j < 0 || j >= expression_count()) throw Error("model: emotion line '" + line.emotion + "' names a missing expression");
        }
    }
    if (pursuit.axes.size() > 0 && (pursuit.axes.rows() != L3 || pursuit.axes.cols() != L3 || pursuit.to_axes.rows() != L3 ||
                                    pursuit.to_axes.cols() != L3 || !star.available))
        throw Error("model: the apathy-centred axes do not match the expression rank and the star");
    star_ = std::move(star);
    pursuit_ = std::move(pursuit);
}

void Model::set_hosvd(Hosvd hosvd, Eigen::MatrixXd core_gram) {
    // r = L2 L3 (a fold's HOSVD has no projected core M: it never forms it).
    const Eigen::Index r = hosvd.person_basis.cols() * hosvd.expression_basis.cols();
    if (core_gram.size() > 0 && (core_gram.rows() != r || core_gram.cols() != r))
        throw Error("model: the core Gram matrix does not match the HOSVD's ranks");
    hosvd_ = std::move(hosvd);
    if (core_gram.size() > 0) {
        core_gram_ = std::move(core_gram);
        return;
    }
    core_gram_.resize(hosvd_.projected.cols(), hosvd_.projected.cols());
    core_gram_.setZero();
    core_gram_.selfadjointView<Eigen::Lower>().rankUpdate(hosvd_.projected.transpose());
    core_gram_ = core_gram_.selfadjointView<Eigen::Lower>();
}

RankChoice training_ranks(const std::vector<ExpressionLabel>& expressions, const RankChoice& requested) {
    RankChoice ranks = requested;
    std::set<std::string> emotions;
    for (const auto& e : expressions)
        if (!e.is_neutral()) emotions.insert(e.emotion);
    if (ranks.expression_rank_cap == 0 && !emotions.empty()) ranks.expression_rank_cap = static_cast<int>(emotions.size()) + 1;
    return ranks;
}

RankReason training_rank_reason(const Hosvd& hosvd, const RankChoice& ranks) {
    RankReason reason;
    reason.rule = ranks.person_rank > 0 && ranks.expression_rank > 0 ? "given" : "energy";
    reason.summary = describe_rank_choice(hosvd, ranks);
    return reason;
}

Model model_from_hosvd(const Dataset& labels, Hosvd hosvd, const Lambdas& lambdas, Eigen::MatrixXd core_gram, PursuitAxes axes_wanted) {
    Model model;
    model.persons = labels.persons;
    model.expressions = labels.expressions;
    model.faces = labels.faces;
    model.landmarks = labels.landmarks;
    model.parts = labels.parts;
    model.texture = labels.texture;
    model.lambdas = lambdas;
    model.set_hosvd(std::move(hosvd), std::move(core_gram));
    StarStructure star = fit_pencil_of_lines(model.hosvd().expression_basis, model.expressions);
    PursuitBasis axes;
    if (axes_wanted == PursuitAxes::compute && star.available && model.expression_count() >= 2)
        axes = projection_pursuit(model.hosvd().expression_basis, star.apathy);
    model.set_star(std::move(star), std::move(axes));
    return model;
}

Model train_model(const Dataset& data, const TrainOptions& options) {
    validate_dataset(data, "dataset");
    const RankChoice ranks = training_ranks(data.expressions, options.ranks);
    Model model = model_from_hosvd(data, compute_hosvd(data.shapes, data.person_count(), data.expression_count(), ranks), options.lambdas);
    model.rank_reason = training_rank_reason(model.hosvd(), ranks);
    model.set_neutral_threshold(options.neutral_threshold);
    return model;
}

Model train_model(const FactoredDataset& data, const TrainOptions& options) {
    validate_dataset(data, "dataset");
    const RankChoice ranks = training_ranks(data.labels.expressions, options.ranks);
    Eigen::MatrixXd core_gram;
    Hosvd hosvd =
        compute_hosvd_factored(data.offset, data.basis, data.coefficients, data.person_count(), data.expression_count(), ranks, &core_gram);
    Model model = model_from_hosvd(data.labels, std::move(hosvd), options.lambdas, std::move(core_gram));
    model.rank_reason = training_rank_reason(model.hosvd(), ranks);
    model.set_neutral_threshold(options.neutral_threshold);
    return model;
}

}  // namespace apathy
