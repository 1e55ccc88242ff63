#include "reproduction.hpp"

#include "apathy/landmark_fit.hpp"
#include "apathy/random.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

namespace apathy::cli {
namespace {

std::string format(const char* pattern, double a, double b = 0, double c = 0, double d = 0) {
    char text[512];
    std::snprintf(text, sizeof text, pattern, a, b, c, d);
    return text;
}

// Fig. 1: how straight the lines are against their length, and how far neutral is from apathy
// against level 1.
Claim lines_claim(const Model& m) {
    Claim c{"Fig. 1, Sec. III-A: lines and apathy",
            "each emotion's levels lie approximately on a line; the six lines meet in one point, apathy, which is not the "
            "neutral face (pictures, no figure)",
            "", "", ""};
    if (!m.star().available) {
        c.ours = "no emotion has two levels";
        c.holds = "not measured";
        return c;
    }
    // In U3's coordinates (where the star is fitted and Fig. 1 is drawn) every direction counts
    // alike; in the shape each counts by its energy (the mode-3 Gram's eigenvalue).
    const Eigen::VectorXd energy = m.hosvd().expression_spectrum.head(m.expression_rank()).cwiseMax(0);
    double length = 0, level_one = 0, shape_length = 0, shape_off = 0;
    int points = 0;
    for (const EmotionLine& line : m.star().lines) {
        const Eigen::VectorXd last = m.expression_coefficients(line.expressions.back()) - m.star().apathy;
        length += std::abs(line.positions.back());
        shape_length += std::sqrt(energy.dot(last.cwiseAbs2()));
        level_one += (m.expression_coefficients(line.expressions.front()) - m.star().apathy).norm();
        for (size_t i = 0; i < line.expressions.size(); ++i) {
            const Eigen::VectorXd r = m.expression_coefficients(line.expressions[i]) - m.star().apathy - line.positions[i] * line.direction;
            shape_off += energy.dot(r.cwiseAbs2()), ++points;
        }
    }
    const double lines = static_cast<double>(m.star().lines.size());
    length /= lines, level_one /= lines, shape_length /= lines;
    const double straightness = m.star().residual / length, shape_straightness = std::sqrt(shape_off / points) / shape_length;
    const double neutral = m.neutral_index() >= 0 ? (m.expression_coefficients(m.neutral_index()) - m.star().apathy).norm() / level_one : 0;
    c.ours = format(
        "RMS distance off the lines %.3f of their length to the last level in U3's coordinates, %.3f in the shape (each "
        "direction by its energy); neutral %.2f of level 1's distance from apathy",
        straightness, shape_straightness, neutral);
    const bool straight = straightness <= 0.1, apart = m.neutral_index() < 0 || neutral >= 0.25;
    c.holds = straight && apart ? "yes" : "no";
    c.holds += " (rule: off the lines <= 0.1 of their length, neutral >= 0.25 of level 1's distance)";
    c.why = !straight ? (shape_straightness <= 0.1 ? "in U3's coordinates the low-energy directions (each person's own style, the "
                                                     "neutral's small activations) count as much as the lines' own; in the shape the "
                                                     "lines are straight"
                                                   : "the levels bend away from one line (each person's own strength curve and style)")
            : !apart  ? "the neutral face lies close to apathy here: the cohort's neutral has little expression of its own"
                      : "the cohort's expressions are made along lines of action-unit strength, so the star is there by construction "
                        "in its noise-free part";
    return c;
}

// Fig. 3-4: synthesis along the lines and beyond them: the star of levels 1-3 predicts level 4.
Claim synthesis_claim(const Model& m) {
    Claim c{"Fig. 3-4: synthesis along and beyond the lines",
            "new expressions along each line, beyond the training levels and on the conjugate side, look natural (pictures, no figure)", "",
            "", ""};
    if (!m.star().available) {
        c.ours = "no emotion has two levels";
        c.holds = "not measured";
        return c;
    }
    std::vector<ExpressionLabel> labels;
    std::vector<int> rows;
    for (int j = 0; j < m.expression_count(); ++j)
        if (m.expressions[static_cast<size_t>(j)].level <= 3) labels.push_back(m.expressions[static_cast<size_t>(j)]), rows.push_back(j);
    Eigen::MatrixXd x(static_cast<Eigen::Index>(rows.size()), m.expression_rank());
    for (size_t i = 0; i < rows.size(); ++i) x.row(static_cast<Eigen::Index>(i)) = m.expression_coefficients(rows[i]).transpose();
    const StarStructure lower = fit_pencil_of_lines(x, labels);
    std::vector<double> errors;
    for (const EmotionLine& line : m.star().lines) {
        const int k = lower.line_of(line.emotion);
        if (k < 0 || line.levels.back() != 4) continue;
        const EmotionLine& l = lower.lines[static_cast<size_t>(k)];
        if (l.levels.size() < 2) continue;
        // Position against level on levels 1-3 by least squares, extrapolated to level 4.
        Eigen::MatrixXd a(static_cast<Eigen::Index>(l.levels.size()), 2);
        Eigen::VectorXd t(a.rows());
        for (Eigen::Index i = 0; i < a.rows(); ++i)
            a(i, 0) = 1, a(i, 1) = l.levels[static_cast<size_t>(i)], t[i] = l.positions[static_cast<size_t>(i)];
        const Eigen::Vector2d fit = a.colPivHouseholderQr().solve(t);
        const Eigen::VectorXd predicted = lower.apathy + (fit[0] + 4 * fit[1]) * l.direction;
        const Eigen::VectorXd truth = m.expression_coefficients(line.expressions.back());
        errors.push_back((predicted - truth).norm() / (truth - m.star().apathy).norm());
    }
    if (errors.empty()) {
        c.ours = "no emotion has levels 1-4";
        c.holds = "not measured";
        return c;
    }
    const double error = quantile(errors, 0.5);
    c.ours = format(
        "level 4 predicted by the star of levels 1-3 (extrapolated along each line): off by %.3f of its distance from "
        "apathy (median of the emotions; worst %.3f)",
        error, *std::max_element(errors.begin(), errors.end()));
    c.holds = std::string(error <= 0.2 ? "yes" : "no") + " (rule: median <= 0.2); the conjugate side has no data to check";
    c.why = error <= 0.2 ? "the levels' spacing along each line is regular enough to extrapolate"
                         : "each person's own level spacing and styles make level 4 leave the line the lower levels set";
    return c;
}

void transfer_claims(const Evaluation& ev, std::vector<Claim>& claims) {
    const char* names[4] = {"Fig. 5(a): fit error", "Fig. 5(b): person transfer", "Fig. 5(c): expression transfer",
                            "Fig. 5(d): prop1 against prop2"};
    const char* paper[4] = {"all models fit about equally well (box plots, no numbers)",
                            "the baseline's error is slightly larger than prop1's and prop2's",
                            "the baseline performs much worse than either proposed model", "prop1 and prop2 perform equally"};
    if (!ev.transfer.count("baseline") || !ev.transfer.count("prop1") || !ev.transfer.count("prop2")) {
        for (int i = 0; i < 4; ++i) claims.push_back({names[i], paper[i], "transfer not run", "not measured", ""});
        return;
    }
    const TransferErrors &b = ev.transfer.at("baseline"), &p1 = ev.transfer.at("prop1"), &p2 = ev.transfer.at("prop2");
    const double worst_fit = std::max({b.fit.mean, p1.fit.mean, p2.fit.mean});
    claims.push_back({names[0], paper[0],
                      format("mean relative error: baseline %.4f, prop1 %.4f, prop2 %.4f", b.fit.mean, p1.fit.mean, p2.fit.mean),
                      std::string(worst_fit <= 0.05 ? "yes" : "no") + " (rule: every mean <= 0.05)",
                      b.fit.mean < p1.fit.mean ? "the unregularised baseline fits closest: the priors cost prop1 and prop2 a little fit"
                                               : "the priors cost the proposed models no fit here"});
    const double person_ratio = b.person_transfer.median / std::max(p1.person_transfer.median, 1e-300);
    claims.push_back({names[1], paper[1],
                      format("median: baseline %.4f, prop1 %.4f, prop2 %.4f (baseline / prop1 = %.3g)", b.person_transfer.median,
                             p1.person_transfer.median, p2.person_transfer.median, person_ratio),
                      std::string(person_ratio > 1 ? "yes" : "no") + " (rule: baseline / prop1 > 1)",
                      person_ratio > 10 ? "far more than slightly: the baseline's expression coefficients take whatever scale its person "
                                          "coefficients leave, and swapping in the true person exposes it"
                                        : "as the paper says, the person space is well modelled by every method"});
    const double expression_ratio = b.expression_transfer.median / std::max(p1.expression_transfer.median, 1e-300);
    claims.push_back({names[2], paper[2],
                      format("median: baseline %.4f, prop1 %.4f, prop2 %.4f (baseline / prop1 = %.3g)", b.expression_transfer.median,
                             p1.expression_transfer.median, p2.expression_transfer.median, expression_ratio),
                      std::string(expression_ratio >= 2 ? "yes" : "no") + " (rule: baseline / prop1 >= 2)",
                      expression_ratio >= 2 ? "the unregularised fit leaves the training expressions' plane; the priors keep prop1 on it"
                                            : "the baseline stays near the training expressions here, so the priors add little"});
    const double pair_ratio = p2.expression_transfer.median / std::max(p1.expression_transfer.median, 1e-300);
    claims.push_back({names[3], paper[3], format("expression-transfer median: prop2 / prop1 = %.3g", pair_ratio),
                      std::string(pair_ratio >= 0.5 && pair_ratio <= 2 ? "yes" : "no") + " (rule: the ratio within 0.5..2)",
                      pair_ratio > 2 ? "prop2's prior pulls towards apathy, which is farther from the held-out expressions than prop1's "
                                       "mean expression"
                                     : "both priors keep the expression near the training plane"});
}

Claim classification_claim(const Evaluation& ev) {
    Claim c{"Sec. VII: expression classification",
            "nearest centroid of the 7 classes on held-out persons: baseline 15% (chance 1/7), "
            "the proposed model about 60%",
            "", "", ""};
    if (!ev.classification.count("baseline") || !ev.classification.count("prop2")) {
        c.ours = "classification not run";
        c.holds = "not measured";
        return c;
    }
    const double b = ev.classification.at("baseline").accuracy, p2 = ev.classification.at("prop2").accuracy,
                 p1 = ev.classification.count("prop1") ? ev.classification.at("prop1").accuracy : std::nan("");
    c.ours = format("baseline %.1f%%, prop1 %.1f%%, prop2 %.1f%%", 100 * b, 100 * p1, 100 * p2);
    if (ev.classification.count("apathy_angular"))
        c.ours += format("; the star rule %.1f%%", 100 * ev.classification.at("apathy_angular").accuracy);
    const bool gap = p2 - b >= 0.2;
    c.holds = std::string(gap ? "yes" : "no") + " (rule: prop2 at least 20 points above the baseline)";
    c.why = gap ? (p2 > 0.8 ? "the gap holds, and the proposed model reads far more than the paper's 60% (see docs/REPRODUCTION.md for "
                              "what this data lacks of BU-3DFE's)"
                            : "the gap holds")
                : "the baseline does not overfit here: its expression coefficients stay near the training expressions, so the "
                  "nearest centroid reads them as well as the proposed models'";
    return c;
}

double aligned_error(const Eigen::VectorXd& fitted, const Eigen::VectorXd& truth) {
    const Eigen::Index n = fitted.size() / 3;
    // Dynamic sizes: GCC 12 misreads Umeyama's fixed 3-vector means under AVX-512 (-Warray-bounds).
    const Eigen::MatrixXd a = Eigen::Map<const Eigen::MatrixXd>(fitted.data(), 3, n),
                          b = Eigen::Map<const Eigen::MatrixXd>(truth.data(), 3, n);
    const Eigen::MatrixXd T = Eigen::umeyama(a, b, true);
    const Eigen::MatrixXd moved = (T.topLeftCorner(3, 3) * a).colwise() + T.topRightCorner(3, 1).col(0);
    return (moved - b).colwise().norm().mean();
}

// Figs. 6-7: every fifth person's shapes seen through the 68 landmark vertices from the front
// (1 px noise, the face about 200 px wide), fitted, read, and morphed to each emotion's level 4.
Claim landmark_claim(const Model& m, const ShapeOf& shape_of) {
    Claim c{"Figs. 6-7: landmark fit and morph",
            "a dense face from sparse 2D points of a photo, morphed towards each emotion's level 4 "
            "without strong deformation (pictures of one photo, no figure)",
            "", "", ""};
    const auto set = m.landmarks.find("ibug68");
    if (set == m.landmarks.end() || !shape_of) {
        c.ours = "the data has no ibug68 landmarks";
        c.holds = "not measured";
        return c;
    }
    const std::vector<int>& vertices = set->second;
    std::vector<int> persons;
    for (int p = 0; p < m.person_count(); p += 5) persons.push_back(p);
    const int P = static_cast<int>(persons.size());
    std::vector<int> read(static_cast<size_t>(P), 0), strong(static_cast<size_t>(P), 0);
    std::vector<std::vector<double>> fit_error(static_cast<size_t>(P)), morph_error(static_cast<size_t>(P));
    // Persons in parallel (each shape of the built-in head is a product with its 73,773-row basis).
#pragma omp parallel for schedule(dynamic)
    for (int i = 0; i < P; ++i) {
        const int p = persons[static_cast<size_t>(i)];
        Random noise(7 + static_cast<uint64_t>(p));
        std::vector<Eigen::VectorXd> truth(static_cast<size_t>(m.expression_count()));
        for (int e = 0; e < m.expression_count(); ++e)
            if (m.expressions[static_cast<size_t>(e)].is_neutral() || m.expressions[static_cast<size_t>(e)].level >= 3)
                truth[static_cast<size_t>(e)] = shape_of(p, e);
        for (int e = 0; e < m.expression_count(); ++e) {
            const ExpressionLabel& label = m.expressions[static_cast<size_t>(e)];
            if (!label.is_neutral() && label.level < 3) continue;
            const Eigen::VectorXd& shape = truth[static_cast<size_t>(e)];
            Eigen::Matrix3Xd points3d(3, static_cast<Eigen::Index>(vertices.size()));
            for (size_t v = 0; v < vertices.size(); ++v) points3d.col(static_cast<Eigen::Index>(v)) = shape.segment<3>(3 * vertices[v]);
            const double width = points3d.row(0).maxCoeff() - points3d.row(0).minCoeff();
            const PhotoCamera camera = PhotoCamera::from_angles(0, 0, 0, 200 / std::max(width, 1e-9), Eigen::Vector2d(320, 240));
            Eigen::Matrix2Xd points(2, points3d.cols());
            for (Eigen::Index v = 0; v < points.cols(); ++v)
                points.col(v) = camera.project(points3d.col(v)) + Eigen::Vector2d(noise.normal(), noise.normal());
            LandmarkFitOptions options = exact_point_options();
            options.camera = CameraModel::orthographic;  // the paper's camera, which drew these points
            const LandmarkFit fit = fit_landmarks(m, points, options);
            fit_error[static_cast<size_t>(i)].push_back(aligned_error(m.synthesize(fit.shape.u2, fit.shape.u3), shape));
            if (label.is_neutral()) {
                // The morph from the neutral's fit to each emotion's level 4 against the person's own.
                for (int k = 0; k < m.expression_count(); ++k)
                    if (m.expressions[static_cast<size_t>(k)].level == 4)
                        morph_error[static_cast<size_t>(i)].push_back(
                            aligned_error(m.synthesize(fit.shape.u2, m.expression_coefficients(k)), truth[static_cast<size_t>(k)]));
                continue;
            }
            ++strong[static_cast<size_t>(i)];
            read[static_cast<size_t>(i)] += fit.shape.reading.emotion == label.emotion;
        }
    }
    std::vector<double> fit_errors, morph_errors;
    for (int i = 0; i < P; ++i) {
        fit_errors.insert(fit_errors.end(), fit_error[static_cast<size_t>(i)].begin(), fit_error[static_cast<size_t>(i)].end());
        morph_errors.insert(morph_errors.end(), morph_error[static_cast<size_t>(i)].begin(), morph_error[static_cast<size_t>(i)].end());
    }
    const int read_right = std::accumulate(read.begin(), read.end(), 0), read_all = std::accumulate(strong.begin(), strong.end(), 0);
    if (read_all == 0) {
        c.ours = "no levels 3-4";
        c.holds = "not measured";
        return c;
    }
    c.ours = format(
        "levels 3-4 read right %.1f%%; fitted face %.2f mm from the truth (median mean over vertices, after a similarity); "
        "the neutral's fit morphed to level 4: %.2f mm from the person's own",
        100.0 * read_right / read_all, quantile(fit_errors, 0.5), quantile(morph_errors, 0.5));
    c.holds =
        "not a measured claim in the paper; ours on the training persons' own 68 vertices, not a detector's (docs/PHOTO_BENCHMARK.md)";
    c.why = "the paper shows one photo; real detector points are 2.5-7 mm off the model's vertices, which this row leaves out";
    return c;
}

std::string escape_cell(std::string text) {
    for (size_t i = 0; (i = text.find('|', i)) != std::string::npos; i += 2) text.replace(i, 1, "\\|");
    return text;
}

}  // namespace

std::vector<Claim> reproduction_claims(const Evaluation& ev, const Model& full, const ShapeOf& shape_of) {
    std::vector<Claim> claims = {lines_claim(full), synthesis_claim(full)};
    transfer_claims(ev, claims);
    claims.push_back(classification_claim(ev));
    claims.push_back(landmark_claim(full, shape_of));
    return claims;
}

std::string reproduction_markdown(const std::vector<Claim>& claims) {
    std::ostringstream md;
    md << "## Reproduction: the paper's claims on this data\n\n"
          "Each claim with the paper's figure, ours, whether it holds by the rule beside it, and why they differ. The paper's "
          "data is BU-3DFE (100 persons, 25 expressions, 83 landmarks); see docs/REPRODUCTION.md for every cohort.\n\n"
          "| claim | paper | ours | holds | why |\n| --- | --- | --- | --- | --- |\n";
    for (const Claim& c : claims)
        md << "| " << escape_cell(c.name) << " | " << escape_cell(c.paper) << " | " << escape_cell(c.ours) << " | " << escape_cell(c.holds)
           << " | " << escape_cell(c.why) << " |\n";
    md << "\n";
    return md.str();
}

nlohmann::json reproduction_json(const std::vector<Claim>& claims) {
    nlohmann::json out = nlohmann::json::array();
    for (const Claim& c : claims)
        out.push_back({{"claim", c.name}, {"paper", c.paper}, {"ours", c.ours}, {"holds", c.holds}, {"why", c.why}});
    return out;
}

}  // namespace apathy::cli
