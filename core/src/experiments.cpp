#include "apathy/experiments.hpp"

#include "apathy/error.hpp"
#include "apathy/memory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apathy {
namespace {

const FitMethod kMethods[] = {FitMethod::baseline, FitMethod::prop1, FitMethod::prop2};

// Fold datasets reuse one buffer: allocating (and faulting in) a fresh 440 MB tensor per fold
// cost more than training on it.
void fill_without_person(const Dataset& d, int removed, Dataset& out) {
    const int P = d.person_count() - 1, E = d.expression_count();
    out.persons = d.persons;
    out.persons.erase(out.persons.begin() + removed);
    out.expressions = d.expressions;
    out.faces = d.faces;
    out.landmarks = d.landmarks;
    if (out.shapes.rows() != d.shapes.rows() || out.shapes.cols() != static_cast<Eigen::Index>(P) * E) {
        out.shapes.resize(d.shapes.rows(), static_cast<Eigen::Index>(P) * E);
        advise_huge_pages(out.shapes.data(), static_cast<size_t>(out.shapes.size()) * sizeof(double));
    }
#pragma omp parallel for schedule(static)
    for (int e = 0; e < E; ++e)
        for (int p = 0, q = 0; p < d.person_count(); ++p)
            if (p != removed) out.shapes.col(q++ + static_cast<Eigen::Index>(P) * e) = d.shape(p, e);
}

void fill_without_expression(const Dataset& d, int removed, Dataset& out) {
    const int P = d.person_count(), E = d.expression_count() - 1;
    out.persons = d.persons;
    out.expressions = d.expressions;
    out.expressions.erase(out.expressions.begin() + removed);
    out.faces = d.faces;
    out.landmarks = d.landmarks;
    if (out.shapes.rows() != d.shapes.rows() || out.shapes.cols() != static_cast<Eigen::Index>(P) * E) {
        out.shapes.resize(d.shapes.rows(), static_cast<Eigen::Index>(P) * E);
        advise_huge_pages(out.shapes.data(), static_cast<size_t>(out.shapes.size()) * sizeof(double));
    }
#pragma omp parallel for schedule(static)
    for (int e = 0; e < d.expression_count(); ++e)
        if (e != removed)
            out.shapes.middleCols(static_cast<Eigen::Index>(P) * (e < removed ? e : e - 1), P) =
                d.shapes.middleCols(static_cast<Eigen::Index>(P) * e, P);
}

// Eq. 7 for the shape W0 + M (u3 (x) u2) against w, from the fit's own projection g = M^T (w - W0):
// ||M k - (w - W0)||^2 = k^T H k - 2 g^T k + |w - W0|^2, with no pass over M.
double relative_error(const Model& m, const Eigen::VectorXd& projection, double target_energy, const Eigen::VectorXd& u2,
                      const Eigen::VectorXd& u3) {
    if (target_energy <= 0) return 0;
    Eigen::VectorXd k(u2.size() * u3.size());
    for (Eigen::Index a = 0; a < u3.size(); ++a) k.segment(a * u2.size(), u2.size()) = u2 * u3[a];
    const double error = k.dot(m.core_gram * k) - 2 * projection.dot(k) + target_energy;
    return std::sqrt(std::max(0.0, error) / target_energy);
}

void check_cancel(const EvaluationOptions& o) {
    if (o.cancel && o.cancel->load()) throw Error("cancelled");
}

std::vector<std::string> class_labels(const std::vector<ExpressionLabel>& expressions) {
    std::vector<std::string> labels;
    for (const auto& e : expressions)
        if (std::find(labels.begin(), labels.end(), e.emotion) == labels.end()) labels.push_back(e.emotion);
    return labels;  // expressions are ordered neutral first
}

}  // namespace

ErrorSummary summarise(std::vector<double> errors) {
    ErrorSummary s;
    s.values = errors;
    if (errors.empty()) return s;
    std::sort(errors.begin(), errors.end());
    double sum = 0;
    for (double e : errors) sum += e;
    s.mean = sum / static_cast<double>(errors.size());
    auto quantile = [&](double q) {
        const double at = q * static_cast<double>(errors.size() - 1);
        const size_t lo = static_cast<size_t>(std::floor(at)), hi = std::min(errors.size() - 1, lo + 1);
        return errors[lo] + (at - static_cast<double>(lo)) * (errors[hi] - errors[lo]);
    };
    s.median = quantile(0.5);
    s.p90 = quantile(0.9);
    return s;
}

std::string classify_by_centroid(const Model& m, const Eigen::VectorXd& u3) {
    std::string best;
    double best_distance = std::numeric_limits<double>::infinity();
    for (const std::string& label : class_labels(m.expressions)) {
        Eigen::VectorXd centroid = Eigen::VectorXd::Zero(m.expression_rank());
        int count = 0;
        for (int j = 0; j < m.expression_count(); ++j)
            if (m.expressions[static_cast<size_t>(j)].emotion == label) centroid += m.expression_coefficients(j), ++count;
        centroid /= count;
        const double d = (u3 - centroid).norm();
        if (d < best_distance) best_distance = d, best = label;
    }
    return best;
}

std::string classify_by_star(const Model& m, const Eigen::VectorXd& u3) {
    if (!m.star.available) throw InputError("the star rule needs emotion levels");
    const StarReading reading = read_star(m.star, u3);
    std::string label = m.star.lines[static_cast<size_t>(reading.line)].emotion;
    const double to_line = reading.strength >= 0 ? reading.distance : reading.apathy_distance;
    const int neutral = m.neutral_index();
    if (neutral >= 0 && (u3 - m.expression_coefficients(neutral)).norm() < to_line) label = "neutral";
    return label;
}

Evaluation evaluate(const Dataset& data, const EvaluationOptions& o) {
    validate_dataset(data, "dataset");
    const int P = data.person_count(), E = data.expression_count();
    if (P < 3 || E < 3) throw InputError("evaluation needs at least 3 persons and 3 expressions");
    std::map<std::string, std::vector<double>> fit_errors, person_errors, expression_errors;
    const std::vector<std::string> labels = class_labels(data.expressions);
    std::map<std::string, Classification> classes;
    const std::vector<std::string> rules = {"baseline", "prop1", "prop2", "apathy_angular"};
    for (const auto& rule : rules) {
        classes[rule].labels = labels;
        classes[rule].confusion.assign(labels.size(), std::vector<int>(labels.size(), 0));
    }
    auto label_index = [&](const std::string& l) {
        return static_cast<size_t>(std::find(labels.begin(), labels.end(), l) - labels.begin());
    };

    Dataset fold;
    if (o.transfer || o.classify) {
        for (int p = 0; p < P; ++p) {  // leave one person out
            check_cancel(o);
            if (o.progress) o.progress("leave-one-person-out", p, P);
            fill_without_person(data, p, fold);
            const Model m = train_model(fold, o.train);
            const bool star = m.pursuit.axes.size() > 0;
            std::vector<std::vector<double>> fit(3, std::vector<double>(static_cast<size_t>(E))), transfer = fit;
            std::vector<std::vector<std::string>> predicted(4, std::vector<std::string>(static_cast<size_t>(E)));
#pragma omp parallel for schedule(dynamic)
            for (int e = 0; e < E; ++e) {
                const Eigen::VectorXd shape = data.shape(p, e);
                // One pass over M per shape, shared by the three methods.
                const Eigen::VectorXd target = shape - m.hosvd.mean_shape;
                const Eigen::VectorXd projection = m.hosvd.projected.transpose() * target;
                for (int k = 0; k < 3; ++k) {
                    if (kMethods[k] == FitMethod::prop2 && !star) continue;
                    const FitResult f = fit_projected(m, projection, target.squaredNorm(), kMethods[k]);
                    fit[static_cast<size_t>(k)][static_cast<size_t>(e)] = f.relative_error;
                    transfer[static_cast<size_t>(k)][static_cast<size_t>(e)] =
                        relative_error(m, projection, target.squaredNorm(), f.u2, m.expression_coefficients(e));
                    predicted[static_cast<size_t>(k)][static_cast<size_t>(e)] = classify_by_centroid(m, f.u3);
                    if (kMethods[k] == FitMethod::prop1 && m.star.available)
                        predicted[3][static_cast<size_t>(e)] = classify_by_star(m, f.u3);
                }
            }
            for (int k = 0; k < 3; ++k) {
                if (kMethods[k] == FitMethod::prop2 && !star) continue;
                const std::string name = fit_method_name(kMethods[k]);
                auto& a = fit_errors[name];
                a.insert(a.end(), fit[static_cast<size_t>(k)].begin(), fit[static_cast<size_t>(k)].end());
                auto& c = expression_errors[name];
                c.insert(c.end(), transfer[static_cast<size_t>(k)].begin(), transfer[static_cast<size_t>(k)].end());
            }
            for (size_t r = 0; r < rules.size(); ++r)
                for (int e = 0; e < E; ++e)
                    if (!predicted[r][static_cast<size_t>(e)].empty())
                        ++classes[rules[r]].confusion[label_index(data.expressions[static_cast<size_t>(e)].emotion)]
                                                     [label_index(predicted[r][static_cast<size_t>(e)])];
        }
    }
    if (o.transfer) {
        for (int e = 0; e < E; ++e) {  // leave one expression out
            check_cancel(o);
            if (o.progress) o.progress("leave-one-expression-out", e, E);
            fill_without_expression(data, e, fold);
            const Model m = train_model(fold, o.train);
            const bool star = m.pursuit.axes.size() > 0;
            std::vector<std::vector<double>> fit(3, std::vector<double>(static_cast<size_t>(P))), transfer = fit;
#pragma omp parallel for schedule(dynamic)
            for (int p = 0; p < P; ++p) {
                const Eigen::VectorXd shape = data.shape(p, e);
                // One pass over M per shape, shared by the three methods.
                const Eigen::VectorXd target = shape - m.hosvd.mean_shape;
                const Eigen::VectorXd projection = m.hosvd.projected.transpose() * target;
                for (int k = 0; k < 3; ++k) {
                    if (kMethods[k] == FitMethod::prop2 && !star) continue;
                    const FitResult f = fit_projected(m, projection, target.squaredNorm(), kMethods[k]);
                    fit[static_cast<size_t>(k)][static_cast<size_t>(p)] = f.relative_error;
                    transfer[static_cast<size_t>(k)][static_cast<size_t>(p)] =
                        relative_error(m, projection, target.squaredNorm(), m.person_coefficients(p), f.u3);
                }
            }
            for (int k = 0; k < 3; ++k) {
                if (kMethods[k] == FitMethod::prop2 && !star) continue;
                const std::string name = fit_method_name(kMethods[k]);
                auto& a = fit_errors[name];
                a.insert(a.end(), fit[static_cast<size_t>(k)].begin(), fit[static_cast<size_t>(k)].end());
                auto& b = person_errors[name];
                b.insert(b.end(), transfer[static_cast<size_t>(k)].begin(), transfer[static_cast<size_t>(k)].end());
            }
        }
    }
    if (o.progress) o.progress("done", 1, 1);

    Evaluation out;
    if (o.transfer)
        for (const auto& [name, errors] : fit_errors)
            out.transfer[name] = {summarise(errors), summarise(person_errors[name]), summarise(expression_errors[name])};
    if (o.classify)
        for (auto& [rule, c] : classes) {
            int correct = 0, total = 0;
            for (size_t i = 0; i < c.confusion.size(); ++i)
                for (size_t j = 0; j < c.confusion.size(); ++j) total += c.confusion[i][j], correct += i == j ? c.confusion[i][j] : 0;
            if (total == 0) continue;
            c.accuracy = static_cast<double>(correct) / total;
            out.classification[rule] = c;
        }
    return out;
}

}  // namespace apathy
