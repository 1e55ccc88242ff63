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
// Labels of the fold and a tensor buffer of the right size (kept from the previous fold).
void prepare_fold(const Dataset& d, int persons, int expressions, Dataset& out) {
    out.faces = d.faces;
    out.landmarks = d.landmarks;
    const Eigen::Index columns = static_cast<Eigen::Index>(persons) * expressions;
    if (out.shapes.rows() != d.shapes.rows() || out.shapes.cols() != columns) {
        out.shapes.resize(d.shapes.rows(), columns);
        advise_huge_pages(out.shapes.data(), static_cast<size_t>(out.shapes.size()) * sizeof(double));
    }
}

void fill_without_person(const Dataset& d, int removed, Dataset& out) {
    const int P = d.person_count() - 1, E = d.expression_count();
    prepare_fold(d, P, E, out);
    out.persons = d.persons;
    out.persons.erase(out.persons.begin() + removed);
    out.expressions = d.expressions;
#pragma omp parallel for schedule(static)
    for (int e = 0; e < E; ++e)
        for (int p = 0, q = 0; p < d.person_count(); ++p)
            if (p != removed) out.shapes.col(q++ + static_cast<Eigen::Index>(P) * e) = d.shape(p, e);
}

void fill_without_expression(const Dataset& d, int removed, Dataset& out) {
    const int P = d.person_count(), E = d.expression_count() - 1;
    prepare_fold(d, P, E, out);
    out.persons = d.persons;
    out.expressions = d.expressions;
    out.expressions.erase(out.expressions.begin() + removed);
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
    const Eigen::VectorXd k = core_kron(u2, u3);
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

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(at)), hi = std::min(values.size() - 1, lo + 1);
    return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

ErrorSummary summarise(std::vector<double> errors) {
    ErrorSummary s;
    s.values = errors;
    if (errors.empty()) return s;
    double sum = 0;
    for (double e : errors) sum += e;
    s.mean = sum / static_cast<double>(errors.size());
    s.median = quantile(errors, 0.5);
    s.p90 = quantile(errors, 0.9);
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
    std::string label = reading.emotion;
    const double to_line = reading.strength >= 0 ? reading.distance : reading.apathy_distance;
    const int neutral = m.neutral_index();
    if (neutral >= 0 && (u3 - m.expression_coefficients(neutral)).norm() < to_line) label = "neutral";
    return label;
}

namespace {

// The three methods' fits of one shape, sharing one pass over M.
struct MethodFits {
    FitResult fit[3];
    bool done[3] = {false, false, false};
    Eigen::VectorXd projection;
    double target_energy = 0;
};

MethodFits fit_methods(const Model& m, const Eigen::VectorXd& shape) {
    MethodFits out;
    const Eigen::VectorXd target = shape - m.hosvd.mean_shape;
    out.projection = m.hosvd.projected.transpose() * target;
    out.target_energy = target.squaredNorm();
    for (int k = 0; k < 3; ++k) {
        if (kMethods[k] == FitMethod::prop2 && m.pursuit.axes.size() == 0) continue;
        out.fit[k] = fit_projected(m, out.projection, out.target_energy, kMethods[k]);
        out.done[k] = true;
    }
    return out;
}

// Appends a fold's errors (one vector per method) to the run's, method by method.
void append(std::map<std::string, std::vector<double>>& all, const std::vector<std::vector<double>>& fold,
            const std::vector<std::vector<char>>& done) {
    for (int k = 0; k < 3; ++k)
        for (size_t i = 0; i < fold[static_cast<size_t>(k)].size(); ++i)
            if (done[static_cast<size_t>(k)][i]) all[fit_method_name(kMethods[k])].push_back(fold[static_cast<size_t>(k)][i]);
}

std::vector<double> lambda_grid() {
    std::vector<double> grid;
    for (double exponent = -6; exponent <= 1.001; exponent += 1) grid.push_back(std::pow(10.0, exponent));
    return grid;
}

// The persons held out for lambda cross-validation: `folds` of them, evenly spread.
int lambda_fold_person(int fold, int folds, int persons) { return static_cast<int>(static_cast<long>(fold) * persons / folds); }

// Mean prop1 expression-transfer error of one held-out person's shapes for each lambda of the
// grid, with `m` trained without that person.
std::vector<double> lambda_errors(Model m, const Dataset& data, int held, const std::vector<double>& grid) {
    const int E = data.expression_count();
    std::vector<Eigen::VectorXd> projections(static_cast<size_t>(E));  // the same for every lambda
    std::vector<double> energies(static_cast<size_t>(E)), errors;
#pragma omp parallel for schedule(dynamic)
    for (int e = 0; e < E; ++e) {
        const Eigen::VectorXd target = data.shape(held, e) - m.hosvd.mean_shape;
        projections[static_cast<size_t>(e)] = m.hosvd.projected.transpose() * target;
        energies[static_cast<size_t>(e)] = target.squaredNorm();
    }
    for (double lambda : grid) {
        m.lambdas.person_tikhonov = m.lambdas.expression_tikhonov = lambda;
        double sum = 0;
#pragma omp parallel for reduction(+ : sum) schedule(dynamic)
        for (int e = 0; e < E; ++e) {
            const auto& projection = projections[static_cast<size_t>(e)];
            const FitResult fit = fit_projected(m, projection, energies[static_cast<size_t>(e)], FitMethod::prop1);
            sum += relative_error(m, projection, energies[static_cast<size_t>(e)], fit.u2, m.expression_coefficients(e));
        }
        errors.push_back(sum / E);
    }
    return errors;
}

void finish_lambda_curve(LambdaCurve& curve) {
    curve.best = curve.grid[static_cast<size_t>(std::min_element(curve.error.begin(), curve.error.end()) - curve.error.begin())];
}

}  // namespace

Evaluation evaluate(const Dataset& data, const EvaluationOptions& o) {
    validate_dataset(data, "dataset");
    const int P = data.person_count(), E = data.expression_count();
    if (P < 3 || E < 3) throw InputError("evaluation needs at least 3 persons and 3 expressions");
    if (o.lambda && !o.transfer && !o.classify) {
        Evaluation out;
        out.lambda = cross_validate_lambdas(data, o.train, o.lambda_folds, o.progress, o.cancel);
        return out;
    }
    LambdaCurve curve;
    if (o.lambda) {
        curve.grid = lambda_grid();
        curve.error.assign(curve.grid.size(), 0.0);
        curve.folds = std::min(P, std::max(1, o.lambda_folds));
    }
    auto lambda_fold_of = [&](int person) {  // which lambda fold holds this person out, or -1
        for (int f = 0; f < curve.folds; ++f)
            if (lambda_fold_person(f, curve.folds, P) == person) return f;
        return -1;
    };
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
    // One experiment: `folds` retrainings, `shapes` held-out shapes each; `transfer_of` gives a
    // shape's transfer error for a method's fit, `classify` labels it (or is null).
    auto run_experiment = [&](const char* step, int folds, int shapes, auto&& make_fold, auto&& shape_of, auto&& transfer_of,
                              std::map<std::string, std::vector<double>>* transfer_errors, bool classify, bool lambda) {
        for (int f = 0; f < folds; ++f) {
            check_cancel(o);
            if (o.progress) o.progress(step, f, folds);
            make_fold(f);
            const Model m = train_model(fold, o.train);
            if (lambda && lambda_fold_of(f) >= 0) {
                const std::vector<double> errors = lambda_errors(m, data, f, curve.grid);
                for (size_t g = 0; g < errors.size(); ++g) curve.error[g] += errors[g] / curve.folds;
            }
            std::vector<std::vector<double>> fit(3, std::vector<double>(static_cast<size_t>(shapes))), transfer = fit;
            std::vector<std::vector<char>> done(3, std::vector<char>(static_cast<size_t>(shapes), 0));
            std::vector<std::vector<std::string>> predicted(4, std::vector<std::string>(static_cast<size_t>(shapes)));
#pragma omp parallel for schedule(dynamic)
            for (int i = 0; i < shapes; ++i) {
                const MethodFits fits = fit_methods(m, shape_of(f, i));
                for (int k = 0; k < 3; ++k) {
                    if (!fits.done[k]) continue;
                    done[static_cast<size_t>(k)][static_cast<size_t>(i)] = 1;
                    fit[static_cast<size_t>(k)][static_cast<size_t>(i)] = fits.fit[k].relative_error;
                    transfer[static_cast<size_t>(k)][static_cast<size_t>(i)] = transfer_of(m, fits, k, f, i);
                    if (classify) predicted[static_cast<size_t>(k)][static_cast<size_t>(i)] = classify_by_centroid(m, fits.fit[k].u3);
                }
                if (classify && m.star.available) predicted[3][static_cast<size_t>(i)] = classify_by_star(m, fits.fit[1].u3);
            }
            append(fit_errors, fit, done);
            if (transfer_errors) append(*transfer_errors, transfer, done);
            if (classify)
                for (size_t r = 0; r < rules.size(); ++r)
                    for (int i = 0; i < shapes; ++i)
                        if (!predicted[r][static_cast<size_t>(i)].empty())
                            ++classes[rules[r]].confusion[label_index(data.expressions[static_cast<size_t>(i)].emotion)]
                                                         [label_index(predicted[r][static_cast<size_t>(i)])];
        }
    };

    if (o.transfer || o.classify)  // leave one person out: expression transfer, classification
        run_experiment(
            "leave-one-person-out", P, E, [&](int p) { fill_without_person(data, p, fold); },
            [&](int p, int e) { return Eigen::VectorXd(data.shape(p, e)); },
            [&](const Model& m, const MethodFits& fits, int k, int, int e) {
                return relative_error(m, fits.projection, fits.target_energy, fits.fit[k].u2, m.expression_coefficients(e));
            },
            o.transfer ? &expression_errors : nullptr, o.classify, o.lambda);
    if (o.transfer)  // leave one expression out: person transfer
        run_experiment(
            "leave-one-expression-out", E, P, [&](int e) { fill_without_expression(data, e, fold); },
            [&](int e, int p) { return Eigen::VectorXd(data.shape(p, e)); },
            [&](const Model& m, const MethodFits& fits, int k, int, int p) {
                return relative_error(m, fits.projection, fits.target_energy, m.person_coefficients(p), fits.fit[k].u3);
            },
            &person_errors, false, false);
    if (o.progress) o.progress("done", 1, 1);
    if (!o.transfer) fit_errors.clear();

    Evaluation out;
    if (o.lambda) {
        finish_lambda_curve(curve);
        out.lambda = curve;
    }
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

namespace apathy {

LambdaCurve cross_validate_lambdas(const Dataset& data, const TrainOptions& train, int max_folds, const Progress& progress,
                                   const std::atomic<bool>* cancel) {
    validate_dataset(data, "dataset");
    const int P = data.person_count();
    if (P < 3) throw InputError("cross-validation needs at least 3 persons");
    LambdaCurve curve;
    curve.grid = lambda_grid();
    curve.error.assign(curve.grid.size(), 0.0);
    curve.folds = std::min(P, std::max(1, max_folds));
    Dataset fold;
    for (int f = 0; f < curve.folds; ++f) {
        if (cancel && cancel->load()) throw Error("cancelled");
        if (progress) progress("lambda cross-validation", f, curve.folds);
        const int held = lambda_fold_person(f, curve.folds, P);
        fill_without_person(data, held, fold);
        const std::vector<double> errors = lambda_errors(train_model(fold, train), data, held, curve.grid);
        for (size_t g = 0; g < errors.size(); ++g) curve.error[g] += errors[g] / curve.folds;
    }
    if (progress) progress("done", 1, 1);
    finish_lambda_curve(curve);
    return curve;
}

}  // namespace apathy
