#include "summary.hpp"
#include "apathy/values.hpp"

#include <cstdio>
#include <sstream>

namespace apathy::cli {
using nlohmann::json;

json to_json(const Eigen::VectorXd& v) { return values_of(v); }

namespace {
double kept_fraction(const Eigen::VectorXd& spectrum, int rank) {
    const double total = spectrum.sum();
    return total > 0 ? spectrum.head(rank).sum() / total : 1.0;
}
double neutral_distance(const Model& m) {
    const int n = m.neutral_index();
    if (n < 0 || !m.star().available) return -1;
    return (m.expression_coefficients(n) - m.star().apathy).norm();
}
}  // namespace

json model_summary(const Model& m) {
    json s;
    s["persons"] = m.persons;
    json expressions = json::array();
    for (const auto& e : m.expressions) expressions.push_back(e.name());
    s["expressions"] = expressions;
    s["vertex_count"] = m.vertex_count();
    s["triangle_count"] = m.faces.cols();
    s["ranks"] = {{"person", m.person_rank()},
                  {"expression", m.expression_rank()},
                  {"person_energy_kept", kept_fraction(m.hosvd().person_spectrum, m.person_rank())},
                  {"expression_energy_kept", kept_fraction(m.hosvd().expression_spectrum, m.expression_rank())},
                  {"rule", m.rank_reason.rule},
                  {"why", m.rank_reason.summary}};
    s["person_spectrum"] = to_json(m.hosvd().person_spectrum);
    s["expression_spectrum"] = to_json(m.hosvd().expression_spectrum);
    s["star_available"] = m.star().available;
    if (m.star().available) {
        s["apathy"] = to_json(m.star().apathy);
        json lines = json::array();
        for (size_t k = 0; k < m.star().lines.size(); ++k) {
            const auto& line = m.star().lines[k];
            lines.push_back({{"emotion", line.emotion},
                             {"direction", to_json(line.direction)},
                             {"levels", line.levels},
                             {"positions", line.positions},
                             {"residual", line.residual}});
        }
        s["lines"] = lines;
        s["line_residual"] = m.star().residual;
        s["neutral_distance_to_apathy"] = neutral_distance(m);
        s["neutral_threshold_levels"] = m.star().neutral_threshold;
        if (m.pursuit().axes.size() > 0) s["axes_kurtosis"] = to_json(m.pursuit().kurtosis);
    } else {
        s["apathy"] = nullptr;
        s["lines"] = json::array();
    }
    json landmarks = json::object();
    for (const auto& [name, indices] : m.landmarks) landmarks[name] = indices;
    s["landmarks"] = landmarks;
    s["lambdas"] = {{"person_tikhonov", m.lambdas.person_tikhonov},
                    {"person_sum", m.lambdas.person_sum},
                    {"expression_tikhonov", m.lambdas.expression_tikhonov},
                    {"expression_sum", m.lambdas.expression_sum}};
    return s;
}

std::string model_summary_text(const Model& m) {
    std::ostringstream out;
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, "%d persons x %d expressions, %d vertices, %ld triangles\n", m.person_count(),
                  m.expression_count(), m.vertex_count(), static_cast<long>(m.faces.cols()));
    out << buffer;
    std::snprintf(buffer, sizeof buffer, "ranks: person L2 = %d (%.2f%% of mode-2 energy), expression L3 = %d (%.2f%%)\n", m.person_rank(),
                  100 * kept_fraction(m.hosvd().person_spectrum, m.person_rank()), m.expression_rank(),
                  100 * kept_fraction(m.hosvd().expression_spectrum, m.expression_rank()));
    out << buffer << "ranks chosen by " << m.rank_reason.rule << ": " << m.rank_reason.summary << "\n";
    if (!m.star().available) {
        out << "star: unavailable (no emotion has two or more levels)\n";
        return out.str();
    }
    out << "point of apathy:";
    for (Eigen::Index i = 0; i < m.star().apathy.size(); ++i) {
        std::snprintf(buffer, sizeof buffer, " %.4f", m.star().apathy[i]);
        out << buffer;
    }
    std::snprintf(buffer, sizeof buffer,
                  "\nneutral's distance to apathy: %.4f; RMS line residual: %.5f; a face within %.2f levels of apathy reads as neutral\n",
                  neutral_distance(m), m.star().residual, m.star().neutral_threshold);
    out << buffer;
    out << "emotion lines (position of each level along the line, residual):\n";
    for (const auto& line : m.star().lines) {
        std::snprintf(buffer, sizeof buffer, "  %-10s", line.emotion.c_str());
        out << buffer;
        for (size_t i = 0; i < line.levels.size(); ++i) {
            std::snprintf(buffer, sizeof buffer, " %d:%.4f", line.levels[i], line.positions[i]);
            out << buffer;
        }
        std::snprintf(buffer, sizeof buffer, "  residual %.5f\n", line.residual);
        out << buffer;
    }
    if (m.pursuit().axes.size() > 0) {
        out << "apathy-centred axes (fourth-order moment):";
        for (Eigen::Index i = 0; i < m.pursuit().kurtosis.size(); ++i) {
            std::snprintf(buffer, sizeof buffer, " %.3f", m.pursuit().kurtosis[i]);
            out << buffer;
        }
        out << "\n";
    }
    out << "landmarks:";
    if (m.landmarks.empty()) out << " none";
    for (const auto& [name, indices] : m.landmarks) out << " " << name << " (" << indices.size() << ")";
    out << "\n";
    return out.str();
}

}  // namespace apathy::cli
