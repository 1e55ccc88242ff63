#include "apathy/figures.hpp"

#include "apathy/emotions.hpp"
#include "apathy/rank_selection.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace apathy {
namespace {

const Colour kInk{40, 40, 40};
const Colour kWhite{255, 255, 255};

std::string format(const char* pattern, double value) {
    char s[64];
    std::snprintf(s, sizeof s, pattern, value);
    return s;
}

Colour model_colour(const std::string& model) {
    if (model == "baseline") return {120, 120, 120};
    if (model == "prop1") return {31, 119, 180};
    if (model == "prop2") return {230, 120, 20};
    return {148, 103, 189};
}

// Screen positions of expression points under a linear 2D projection, fitted into a panel
// with equal scales on both axes.
struct Panel {
    double left, top, size;
    double cx = 0, cy = 0, scale = 1;
    void fit(const std::vector<Eigen::Vector2d>& points) {
        Eigen::Vector2d lo = points.front(), hi = points.front();
        for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
        cx = (lo.x() + hi.x()) / 2, cy = (lo.y() + hi.y()) / 2;
        const double extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-12});
        scale = size * 0.9 / extent;
    }
    double sx(const Eigen::Vector2d& p) const { return left + size / 2 + (p.x() - cx) * scale; }
    double sy(const Eigen::Vector2d& p) const { return top + size / 2 - (p.y() - cy) * scale; }
};

// Draws the star (lines, points, apathy) under `project` into `panel`.
template <class Project>
void draw_star(Figure& f, const Model& m, Panel panel, Project project, const std::string& title) {
    std::vector<Eigen::Vector2d> points;
    for (int j = 0; j < m.expression_count(); ++j) points.push_back(project(m.expression_coefficients(j)));
    const StarStructure& star = m.star();
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> solid, dashed;  // segments
    if (star.available) {
        points.push_back(project(star.apathy));
        for (size_t k = 0; k < star.lines.size(); ++k) {
            const double last = star.lines[k].positions.empty() ? 1 : star.lines[k].positions.back();
            const Eigen::VectorXd& a = star.apathy;
            const Eigen::VectorXd& d = star.lines[k].direction;
            solid.push_back({project(a), project(a + last * d)});
            dashed.push_back({project(a + last * d), project(a + 1.25 * last * d)});
            dashed.push_back({project(a), project(a - 0.3 * last * d)});
            points.push_back(dashed.back().second);
            points.push_back(dashed[dashed.size() - 2].second);
        }
    }
    panel.fit(points);
    f.frame(panel.left, panel.top, panel.size, panel.size, {200, 200, 200});
    f.text(panel.left + panel.size / 2, panel.top - 10, title, kInk, 10, Anchor::middle);
    for (size_t k = 0; k < star.lines.size() && star.available; ++k) {
        const Colour c = emotion_colour(star.lines[k].emotion);
        const auto& s = solid[k];
        f.line(panel.sx(s.first), panel.sy(s.first), panel.sx(s.second), panel.sy(s.second), c, 2);
        for (int i = 0; i < 2; ++i) {
            const auto& d = dashed[2 * k + static_cast<size_t>(i)];
            f.line(panel.sx(d.first), panel.sy(d.first), panel.sx(d.second), panel.sy(d.second), c, 1.5, true);
        }
    }
    for (int j = 0; j < m.expression_count(); ++j) {
        const Eigen::Vector2d& p = points[static_cast<size_t>(j)];
        f.circle(panel.sx(p), panel.sy(p), 5, kWhite);
        f.circle(panel.sx(p), panel.sy(p), 4, emotion_colour(m.expressions[static_cast<size_t>(j)].emotion));
    }
    if (star.available) {
        const Eigen::Vector2d a = project(star.apathy);
        f.circle(panel.sx(a), panel.sy(a), 7, kWhite);
        f.circle(panel.sx(a), panel.sy(a), 6, apathy_colour());
    }
}

// Empirical cumulative distribution of `values` as a polyline in `axes`.
void draw_cdf(Figure& f, const Axes& axes, std::vector<double> values, Colour colour) {
    if (values.empty()) return;
    std::sort(values.begin(), values.end());
    std::vector<double> xs{axes.px(axes.xmin)}, ys{axes.py(0)};
    const double n = static_cast<double>(values.size());
    for (size_t i = 0; i < values.size(); ++i) {
        const double x = axes.px(std::min(values[i], axes.xmax));
        xs.push_back(x), ys.push_back(axes.py(i / n));
        xs.push_back(x), ys.push_back(axes.py((i + 1) / n));
    }
    xs.push_back(axes.px(axes.xmax)), ys.push_back(axes.py(1));
    f.polyline(xs, ys, colour, 2);
}

}  // namespace

Colour apathy_colour() { return {215, 25, 28}; }

StarPlane star_plane(const Model& m) {
    const int L3 = m.expression_rank();
    StarPlane plane;
    plane.origin = m.star().available ? m.star().apathy : Eigen::VectorXd(Eigen::VectorXd::Zero(L3));
    Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(L3, L3);
    for (int j = 0; j < m.expression_count(); ++j) {
        const Eigen::VectorXd d = m.expression_coefficients(j) - plane.origin;
        scatter += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(scatter);
    plane.axes = Eigen::MatrixXd::Zero(L3, 2);
    for (int i = 0; i < std::min(2, L3); ++i) {
        Eigen::VectorXd axis = solver.eigenvectors().col(L3 - 1 - i);
        Eigen::Index arg;
        axis.cwiseAbs().maxCoeff(&arg);
        plane.axes.col(i) = axis[arg] < 0 ? Eigen::VectorXd(-axis) : axis;  // fixed sign, as the HOSVD bases
    }
    return plane;
}

Figure expression_space_figure(const Model& m) {
    Figure f(980, 560);
    f.text(490, 24, "Expression space: training expressions, emotion lines and the point of apathy", kInk, 11, Anchor::middle);
    // Oblique view of the first three coordinates (zero-padded when the rank is lower).
    const double azimuth = -0.6, elevation = 0.45;
    auto oblique = [&](const Eigen::VectorXd& u3) {
        const double x = u3.size() > 0 ? u3[0] : 0, y = u3.size() > 1 ? u3[1] : 0, z = u3.size() > 2 ? u3[2] : 0;
        const double across = std::cos(azimuth) * x + std::sin(azimuth) * y, depth = -std::sin(azimuth) * x + std::cos(azimuth) * y;
        return Eigen::Vector2d(across, std::cos(elevation) * z - std::sin(elevation) * depth);
    };
    draw_star(f, m, Panel{40, 70, 400}, oblique, "first three coordinates of U3 (as Fig. 1)");
    const StarPlane plane = star_plane(m);
    auto in_plane = [&](const Eigen::VectorXd& u3) { return Eigen::Vector2d(plane.axes.transpose() * (u3 - plane.origin)); };
    draw_star(f, m, Panel{470, 70, 400}, in_plane, "plane of best fit through apathy");
    // Legend: the emotions in training order, then apathy.
    std::vector<std::string> emotions;
    for (const auto& e : m.expressions)
        if (std::find(emotions.begin(), emotions.end(), e.emotion) == emotions.end()) emotions.push_back(e.emotion);
    double y = 90;
    for (const auto& e : emotions) {
        f.circle(892, y - 4, 5, emotion_colour(e));
        f.text(903, y, e, kInk, 8);
        y += 20;
    }
    if (m.star().available) {
        f.circle(892, y - 4, 6, apathy_colour());
        f.text(903, y, "apathy", kInk, 8);
        f.text(40, 505,
               "Solid: apathy to the last training level; dashed: beyond it and the conjugate side. RMS distance of the points" +
                   format(" from their lines %.3g.", m.star().residual),
               kInk, 8);
    } else {
        f.text(40, 505, "No emotion has two or more levels: the star (lines and apathy) is unavailable.", kInk, 8);
    }
    return f;
}

Figure mode_spectra_figure(const Model& m) {
    Figure f(900, 400);
    const struct {
        const Eigen::VectorXd& spectrum;
        int rank;
        const char *title, *symbol;
    } modes[] = {{m.hosvd().person_spectrum, m.person_rank(), "mode 2 (persons)", "L2"},
                 {m.hosvd().expression_spectrum, m.expression_rank(), "mode 3 (expressions)", "L3"}};
    for (int k = 0; k < 2; ++k) {
        const auto& mode = modes[k];
        const double total = std::max(mode.spectrum.sum(), 1e-300);
        double smallest = 1;
        for (Eigen::Index i = 0; i < mode.spectrum.size(); ++i)
            if (mode.spectrum[i] > 0) smallest = std::min(smallest, mode.spectrum[i] / total);
        smallest = std::max(smallest, 1e-12);
        Axes axes{80.0 + 440 * k, 50, 340, 260, 0.5, mode.spectrum.size() + 0.5, std::pow(10.0, std::floor(std::log10(smallest))), 1};
        axes.log_y = true;
        axes.draw(f, mode.title, "index", "eigenvalue / energy");
        double kept = 0;
        for (Eigen::Index i = 0; i < mode.spectrum.size(); ++i) {
            const double v = std::max(mode.spectrum[i] / total, axes.ymin);
            const bool is_kept = i < mode.rank;
            if (is_kept) kept += mode.spectrum[i] / total;
            f.circle(axes.px(i + 1.0), axes.py(v), 3.5, is_kept ? model_colour("prop1") : Colour{190, 190, 190});
        }
        const double x = axes.px(mode.rank + 0.5);
        f.line(x, axes.top, x, axes.top + axes.height, apathy_colour(), 1.5, true);
        f.text(x + 5, axes.top + 14, std::string(mode.symbol) + " = " + std::to_string(mode.rank) + format(" (%.2f%% energy)", 100 * kept),
               apathy_colour(), 8);
    }
    return f;
}

Figure error_distributions_figure(const std::map<std::string, TransferErrors>& transfer) {
    Figure f(900, 720);
    f.text(450, 22, "Fig. 5: Eq. 7 errors as cumulative distributions (fraction of shapes with error <= x)", kInk, 11, Anchor::middle);
    const char* titles[] = {"(a) fit", "(b) person transfer", "(c) expression transfer", "(d) expression transfer, proposed models"};
    for (int panel = 0; panel < 4; ++panel) {
        auto values_of = [&](const TransferErrors& t) -> const std::vector<double>& {
            return panel == 0 ? t.fit.values : panel == 1 ? t.person_transfer.values : t.expression_transfer.values;
        };
        double xmax = 0;
        for (const auto& [model, t] : transfer)
            if (panel < 3 || model != "baseline") xmax = std::max(xmax, quantile(values_of(t), 0.99));
        Axes axes{80.0 + 440 * (panel % 2), 70.0 + 330 * (panel / 2), 340, 220, 0, xmax > 0 ? xmax * 1.05 : 1, 0, 1};
        axes.draw(f, titles[panel], "relative error (Eq. 7)", "fraction of shapes");
        double y = axes.top + axes.height - 60;
        for (const auto& [model, t] : transfer) {
            if (panel == 3 && model == "baseline") continue;
            draw_cdf(f, axes, values_of(t), model_colour(model));
            const auto& s = panel == 0 ? t.fit : panel == 1 ? t.person_transfer : t.expression_transfer;
            f.line(axes.left + axes.width - 150, y - 4, axes.left + axes.width - 132, y - 4, model_colour(model), 3);
            f.text(axes.left + axes.width - 126, y, model + format("  median %.3f", s.median), kInk, 8);
            y += 16;
        }
    }
    return f;
}

Figure confusion_figure(const std::map<std::string, Classification>& classification) {
    const int count = static_cast<int>(classification.size());
    const int columns = std::min(2, std::max(1, count)), rows = (count + 1) / 2;
    Figure f(900, std::max(1, rows) * 420 + 50);
    int index = 0;
    for (const auto& [rule, c] : classification) {
        const double left = 110.0 + 450 * (index % columns), top = 90.0 + 420 * (index / columns);
        const size_t n = c.labels.size();
        const double cell = 300.0 / std::max<size_t>(1, n);
        f.text(left + 150, top - 48, rule + format(": accuracy %.3f", c.accuracy), kInk, 10, Anchor::middle);
        for (size_t i = 0; i < n; ++i) {
            int row_total = 0;
            for (int v : c.confusion[i]) row_total += v;
            const std::string short_label = c.labels[i].substr(0, 4);
            f.text(left - 6, top + (i + 0.5) * cell + 4, short_label, kInk, 8, Anchor::end);
            f.text(left + (i + 0.5) * cell + 4, top - 6, short_label, kInk, 8, Anchor::start, true);
            for (size_t j = 0; j < n; ++j) {
                const double share = row_total ? static_cast<double>(c.confusion[i][j]) / row_total : 0;
                const Colour shade{static_cast<uint8_t>(255 - 220 * share), static_cast<uint8_t>(255 - 160 * share), 255};
                f.rectangle(left + j * cell, top + i * cell, cell, cell, shade);
                f.text(left + (j + 0.5) * cell, top + (i + 0.5) * cell + 4, std::to_string(c.confusion[i][j]), share > 0.6 ? kWhite : kInk,
                       8, Anchor::middle);
            }
        }
        f.frame(left, top, cell * static_cast<double>(n), cell * static_cast<double>(n), kInk);
        f.text(left + 150, top + 322, "predicted", kInk, 9, Anchor::middle);
        f.text(left - 52, top + 150, "true", kInk, 9, Anchor::middle, true);
        ++index;
    }
    return f;
}

Figure lambda_curve_figure(const LambdaCurve& curve) {
    Figure f(600, 400);
    if (curve.grid.empty()) return f;
    double lo = *std::min_element(curve.error.begin(), curve.error.end()), hi = *std::max_element(curve.error.begin(), curve.error.end());
    const double pad = std::max((hi - lo) * 0.1, 1e-6);
    Axes axes{90, 50, 460, 260, curve.grid.front() / 2, curve.grid.back() * 2, std::max(0.0, lo - pad), hi + pad};
    axes.log_x = true;
    axes.draw(f, "Lambda by leave-one-person-out cross-validation (" + std::to_string(curve.folds) + " folds)",
              "relative Tikhonov weight lambda_1 = lambda_3", "expression-transfer error");
    std::vector<double> xs, ys;
    for (size_t g = 0; g < curve.grid.size(); ++g) xs.push_back(axes.px(curve.grid[g])), ys.push_back(axes.py(curve.error[g]));
    f.polyline(xs, ys, model_colour("prop1"), 2);
    for (size_t g = 0; g < xs.size(); ++g) f.circle(xs[g], ys[g], 3.5, model_colour("prop1"));
    const double x = axes.px(curve.best);
    f.line(x, axes.top, x, axes.top + axes.height, apathy_colour(), 1.5, true);
    f.text(x + 5, axes.top + 14, format("chosen %g", curve.best), apathy_colour(), 8);
    return f;
}

Figure rank_curves_figure(const RankSelection& ranks) {
    Figure f(1100, 430);
    struct Curve {
        const char* name;
        double RankScore::*value;
        Colour colour;
    };
    // Left: the worst training person's reproduction along L2 (the entries without a star score).
    // Right: the star score and its two terms along L3.
    const std::vector<Curve> person_curves = {{"worst person's residual", &RankScore::person_residual, apathy_colour()}};
    const std::vector<Curve> star_curves = {{"score", &RankScore::score, apathy_colour()},
                                            {"(s) held-out levels by the star", &RankScore::star_transfer, model_colour("prop1")},
                                            {"apathy's spread over folds", &RankScore::apathy_spread, model_colour("prop2")}};
    for (int panel = 0; panel < 2; ++panel) {
        const bool along_person = panel == 0;
        const std::vector<Curve>& curves = along_person ? person_curves : star_curves;
        std::vector<const RankScore*> points;
        for (const RankScore& s : ranks.reason.scores)
            if ((s.score == 0) == along_person) points.push_back(&s);
        if (points.empty()) continue;
        auto rank_of = [&](const RankScore* s) { return static_cast<double>(along_person ? s->person_rank : s->expression_rank); };
        std::sort(points.begin(), points.end(), [&](const RankScore* a, const RankScore* b) { return rank_of(a) < rank_of(b); });
        double hi = 0;
        for (const RankScore* s : points)
            for (const Curve& c : curves) hi = std::max(hi, s->*c.value);
        const Axes axes{70.0 + panel * 540,      50, 440, 300, rank_of(points.front()) - 0.5, rank_of(points.back()) + 0.5, 0,
                        std::min(hi, 1.0) * 1.05};
        axes.draw(f,
                  along_person ? format("Person rank L2 (every training person kept to %g%%)", 100 * RankSearch{}.person_tolerance)
                               : format("Expression rank L3 (L2 = %g)", ranks.person_rank),
                  along_person ? "L2" : "L3", along_person ? "worst residual / own variation" : "share of the levels' distance");
        for (size_t c = 0; c < curves.size(); ++c) {
            std::vector<double> xs, ys;
            for (const RankScore* s : points)
                xs.push_back(axes.px(rank_of(s))), ys.push_back(axes.py(std::min(s->*curves[c].value, axes.ymax)));
            f.polyline(xs, ys, curves[c].colour, c == 0 ? 2.5 : 1.5);
            for (size_t i = 0; i < xs.size(); ++i) f.circle(xs[i], ys[i], c == 0 ? 3.5 : 2.5, curves[c].colour);
            f.text(axes.left + axes.width * 0.4, axes.top + 16 + 14 * static_cast<double>(c), curves[c].name, curves[c].colour, 9);
        }
        const double x = axes.px(along_person ? ranks.person_rank : ranks.expression_rank);
        f.line(x, axes.top, x, axes.top + axes.height, apathy_colour(), 1.5, true);
        f.text(x + 5, axes.top + axes.height - 8, "chosen", apathy_colour(), 9);
    }
    return f;
}

}  // namespace apathy
