#include "apathy/planted.hpp"

#include "apathy/emotions.hpp"

#include "apathy/error.hpp"
#include "apathy/random.hpp"

#include <cmath>
#include <cstdio>

namespace apathy {
namespace {

// A smooth random displacement field on the grid: low-frequency cosines per axis.
Eigen::VectorXd smooth_field(int grid, double amplitude, Random& random) {
    Eigen::VectorXd field(3 * grid * grid);
    double c[3][3][3];
    for (auto& axis : c)
        for (auto& row : axis)
            for (double& v : row) v = random.normal() * amplitude / 3;
    const double pi = 3.141592653589793;
    for (int iy = 0; iy < grid; ++iy)
        for (int ix = 0; ix < grid; ++ix) {
            const double u = grid > 1 ? static_cast<double>(ix) / (grid - 1) : 0;
            const double v = grid > 1 ? static_cast<double>(iy) / (grid - 1) : 0;
            for (int axis = 0; axis < 3; ++axis) {
                double sum = 0;
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) sum += c[axis][i][j] * std::cos(i * pi * u) * std::cos(j * pi * v);
                field[3 * (iy * grid + ix) + axis] = sum;
            }
        }
    return field;
}

}  // namespace

const char* emotion_name(int index) { return kBu3dfeEmotions[index]; }

Eigen::VectorXd PlantedDataset::shape(const Eigen::VectorXd& x, const Eigen::VectorXd& y) const {
    const Eigen::Index R2 = x.size(), R3 = y.size();
    Eigen::VectorXd k(R2 * R3);
    for (Eigen::Index b = 0; b < R3; ++b) k.segment(b * R2, R2) = x * y[b];
    return core * k;
}

Eigen::VectorXd PlantedDataset::shape_at(int person, const Eigen::VectorXd& eta) const {
    Eigen::VectorXd y(eta.size() + 1);
    y << 1, eta;
    return shape(person_factors.row(person).transpose(), y);
}

PlantedDataset make_planted_dataset(const PlantedSpec& spec) {
    if (spec.emotions < 1 || spec.emotions > 6 || spec.levels < 1 || spec.persons < 1 || spec.grid < 2 || spec.person_dims < 0)
        throw InputError("planted dataset: unsupported size");
    Random random(spec.seed);
    const int K = spec.emotions, R2 = 1 + spec.person_dims, R3 = 1 + K, g = spec.grid;
    PlantedDataset out;

    // Core fields: a dome for the constant term, then person, expression and interaction fields.
    out.core.resize(3 * g * g, R2 * R3);
    for (int b = 0; b < R3; ++b)
        for (int a = 0; a < R2; ++a) {
            const double amplitude = (a == 0 && b == 0) ? 0 : (b == 0 ? 6.0 : (a == 0 ? 3.0 : 0.8));
            out.core.col(a + R2 * b) = smooth_field(g, amplitude, random);
        }
    for (int iy = 0; iy < g; ++iy)
        for (int ix = 0; ix < g; ++ix) {
            const double u = 2.0 * ix / (g - 1) - 1, v = 2.0 * iy / (g - 1) - 1;
            const int i = 3 * (iy * g + ix);
            out.core(i + 0, 0) += 70 * u;
            out.core(i + 1, 0) += 90 * v;
            out.core(i + 2, 0) += 40 * (1 - 0.5 * (u * u + v * v));
        }

    out.apathy.resize(K);
    for (int k = 0; k < K; ++k) out.apathy[k] = random.normal(0, 0.5);
    out.directions = Eigen::MatrixXd::Identity(K, K);
    for (int c = 0; c < K; ++c) {
        for (int r = 0; r < K; ++r) out.directions(r, c) += 0.3 * random.normal();
        out.directions.col(c).normalize();
    }
    out.person_factors.resize(spec.persons, R2);
    for (int p = 0; p < spec.persons; ++p) {
        out.person_factors(p, 0) = 1;
        for (int a = 1; a < R2; ++a) out.person_factors(p, a) = random.normal();
    }

    Dataset& data = out.data;
    for (int p = 0; p < spec.persons; ++p) {
        char id[16];
        std::snprintf(id, sizeof id, "p%03d", p);
        data.persons.emplace_back(id);
    }
    data.expressions.push_back({"neutral", 0});
    for (int k = 0; k < K; ++k)
        for (int l = 1; l <= spec.levels; ++l) data.expressions.push_back({kBu3dfeEmotions[k], l});
    const int E = static_cast<int>(data.expressions.size());

    out.expression_factors.resize(E, R3);
    Eigen::VectorXd neutral = out.apathy;
    for (int k = 0; k < K; ++k) neutral += spec.neutral_mix * random.uniform(0.3, 1.0) * out.directions.col(k);
    for (int e = 0; e < E; ++e) {
        Eigen::VectorXd eta = out.apathy;
        if (e == 0)
            eta = neutral;
        else
            eta += data.expressions[static_cast<size_t>(e)].level * out.directions.col((e - 1) / spec.levels);
        out.expression_factors(e, 0) = 1;
        out.expression_factors.row(e).tail(K) = eta.transpose();
    }

    data.shapes.resize(3 * g * g, static_cast<Eigen::Index>(spec.persons) * E);
    for (int e = 0; e < E; ++e)
        for (int p = 0; p < spec.persons; ++p) {
            Eigen::VectorXd w = out.shape(out.person_factors.row(p).transpose(), out.expression_factors.row(e).transpose());
            if (spec.noise > 0)
                for (Eigen::Index i = 0; i < w.size(); ++i) w[i] += random.normal(0, spec.noise);
            data.shapes.col(data.column(p, e)) = w;
        }
    data.faces.resize(3, 2 * (g - 1) * (g - 1));
    int f = 0;
    for (int iy = 0; iy + 1 < g; ++iy)
        for (int ix = 0; ix + 1 < g; ++ix) {
            const int v00 = iy * g + ix, v10 = v00 + 1, v01 = v00 + g, v11 = v01 + 1;
            data.faces.col(f++) << v00, v10, v11;
            data.faces.col(f++) << v00, v11, v01;
        }
    return out;
}

}  // namespace apathy
