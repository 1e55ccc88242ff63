#pragma once
// A learned map from a detector's 68 points to where the model's own landmark vertices lie, for
// the photo benchmark (docs/PHOTO_BENCHMARK.md, "A learned correction of dlib's points"): each
// face's points are similarity-aligned to a template, and in that frame the offsets (model's -
// detector's) are a ridge regression on the aligned detector points. Learned on renders whose
// truth is known; tried, not part of the fit (it does not carry over to real photos).
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace apathy::benchmark {

// x -> [a -b; b a] x + t.
struct Similarity2 {
    double a = 1, b = 0;
    Eigen::Vector2d t = Eigen::Vector2d::Zero();
    Eigen::Matrix2d matrix() const { return (Eigen::Matrix2d() << a, -b, b, a).finished(); }
    Eigen::Matrix2Xd apply(const Eigen::Matrix2Xd& p) const { return (matrix() * p).colwise() + t; }
    Eigen::Matrix2Xd invert(const Eigen::Matrix2Xd& q) const { return matrix().inverse() * (q.colwise() - t); }
};

// The least-squares similarity taking `from` onto `to`.
inline Similarity2 align_to(const Eigen::Matrix2Xd& from, const Eigen::Matrix2Xd& to) {
    const Eigen::Vector2d mf = from.rowwise().mean(), mt = to.rowwise().mean();
    const Eigen::Matrix2Xd f = from.colwise() - mf, g = to.colwise() - mt;
    const double n = f.squaredNorm();
    Similarity2 s;
    s.a = (f.array() * g.array()).sum() / n;
    s.b = (f.row(0).array() * g.row(1).array() - f.row(1).array() * g.row(0).array()).sum() / n;
    s.t = mt - s.matrix() * mf;
    return s;
}

struct DetectorCorrection {
    Eigen::Matrix2Xd shape_template;  // centred, unit RMS
    Eigen::VectorXd mean, offset;     // of the aligned points, of the aligned offsets (2 x 68, column-major)
    Eigen::MatrixXd W;                // offsets = offset + W (points - mean)
    bool empty() const { return W.size() == 0; }
    Eigen::Matrix2Xd apply(const Eigen::Matrix2Xd& points) const {
        const Similarity2 s = align_to(points, shape_template);
        const Eigen::Matrix2Xd p = s.apply(points);
        const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(p.data(), p.size());
        const Eigen::VectorXd q = x + offset + W * (x - mean);
        return s.invert(Eigen::Map<const Eigen::Matrix2Xd>(q.data(), 2, p.cols()));
    }
};

struct CorrectionSample {
    Eigen::Matrix2Xd detected, truth;  // the detector's points, the model's landmark vertices projected
    int person = 0;
};

// Learned on the samples of persons not in `held_out`; the held-out persons' RMS offset before and
// after the correction (template units) go to *before and *after.
inline DetectorCorrection learn_correction(const std::vector<CorrectionSample>& samples, double ridge, const std::vector<int>& held_out,
                                           double* before = nullptr, double* after = nullptr) {
    DetectorCorrection c;
    const Eigen::Index n = samples.front().detected.cols(), dims = 2 * n;
    c.shape_template = samples.front().detected.colwise() - samples.front().detected.rowwise().mean();
    for (int iteration = 0; iteration < 4; ++iteration) {  // generalised Procrustes
        if (iteration) {
            Eigen::Matrix2Xd sum = Eigen::Matrix2Xd::Zero(2, n);
            for (const CorrectionSample& s : samples) sum += align_to(s.detected, c.shape_template).apply(s.detected);
            c.shape_template = sum.colwise() - sum.rowwise().mean();
        }
        c.shape_template /= std::sqrt(c.shape_template.squaredNorm() / static_cast<double>(n));
    }
    std::vector<Eigen::VectorXd> xs, ds;
    std::vector<bool> held;
    for (const CorrectionSample& s : samples) {
        const Similarity2 t = align_to(s.detected, c.shape_template);
        const Eigen::Matrix2Xd p = t.apply(s.detected), d = t.apply(s.truth) - p;
        xs.emplace_back(Eigen::Map<const Eigen::VectorXd>(p.data(), dims));
        ds.emplace_back(Eigen::Map<const Eigen::VectorXd>(d.data(), dims));
        held.push_back(std::find(held_out.begin(), held_out.end(), s.person) != held_out.end());
    }
    c.mean = c.offset = Eigen::VectorXd::Zero(dims);
    int learned = 0;
    for (size_t i = 0; i < xs.size(); ++i)
        if (!held[i]) c.mean += xs[i], c.offset += ds[i], ++learned;
    c.mean /= learned, c.offset /= learned;
    Eigen::MatrixXd XtX = Eigen::MatrixXd::Zero(dims, dims), DtX = Eigen::MatrixXd::Zero(dims, dims);
    for (size_t i = 0; i < xs.size(); ++i)
        if (!held[i]) XtX += (xs[i] - c.mean) * (xs[i] - c.mean).transpose(), DtX += (ds[i] - c.offset) * (xs[i] - c.mean).transpose();
    const double scale = XtX.trace() / static_cast<double>(dims);  // the ridge relative to the points' own variance
    c.W = (XtX + ridge * scale * Eigen::MatrixXd::Identity(dims, dims)).ldlt().solve(DtX.transpose()).transpose();
    double sum_before = 0, sum_after = 0;
    int tested = 0;
    for (size_t i = 0; i < xs.size(); ++i)
        if (held[i]) sum_before += ds[i].squaredNorm(), sum_after += (ds[i] - c.offset - c.W * (xs[i] - c.mean)).squaredNorm(), ++tested;
    if (before && after && tested)
        *before = std::sqrt(sum_before / tested / static_cast<double>(n)), *after = std::sqrt(sum_after / tested / static_cast<double>(n));
    return c;
}

}  // namespace apathy::benchmark
