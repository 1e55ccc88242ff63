// The re-rendered face blended into its photo: in the gradient domain (the default) or with the
// older feathered alpha mask.
#include "photo_blend.hpp"

#include "photo_view.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>

namespace apathy::photo_detail {
namespace {

// The field on a grid of step x step cells: a known cell holds the mean of its known pixels; an
// unknown cell has wanted pixels and no known one (index: its unknown's number, else -1).
struct CoarseGrid {
    int step = 1, cw = 0, ch = 0;
    std::vector<Eigen::Vector3d> value;
    std::vector<int> known_count, index;
    std::vector<size_t> unknown;
    Eigen::Vector3d known_mean = Eigen::Vector3d::Zero();
    bool has_value(int cx, int cy) const {
        if (cx < 0 || cy < 0 || cx >= cw || cy >= ch) return false;
        const size_t c = pixel_index(cx, cy, cw);
        return known_count[c] > 0 || index[c] >= 0;
    }
};

CoarseGrid coarse_grid(const std::vector<Eigen::Vector3f>& field, const std::vector<char>& known, const std::vector<char>& wanted, int W,
                       int H, int step) {
    CoarseGrid g;
    g.step = step, g.cw = (W + step - 1) / step, g.ch = (H + step - 1) / step;
    const size_t cells = static_cast<size_t>(g.cw) * static_cast<size_t>(g.ch);
    std::vector<Eigen::Vector3d> sum(cells, Eigen::Vector3d::Zero());
    g.known_count.assign(cells, 0);
    std::vector<char> needed(cells, 0);
    long everything_count = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = pixel_index(x, y, W), cell = pixel_index(x / step, y / step, g.cw);
            if (known[i]) {
                sum[cell] += field[i].cast<double>(), ++g.known_count[cell];
                g.known_mean += field[i].cast<double>(), ++everything_count;
            } else if (wanted[i]) {
                needed[cell] = 1;
            }
        }
    if (everything_count > 0) g.known_mean /= static_cast<double>(everything_count);
    g.index.assign(cells, -1);
    for (size_t c = 0; c < cells; ++c)
        if (needed[c] && g.known_count[c] == 0) g.index[c] = static_cast<int>(g.unknown.size()), g.unknown.push_back(c);
    g.value.assign(cells, Eigen::Vector3d::Zero());
    for (size_t c = 0; c < cells; ++c)
        if (g.known_count[c] > 0) g.value[c] = sum[c] / g.known_count[c];
    return g;
}

// The unknown cells' values: the discrete Laplace equation with the known cells as boundary.
void solve_unknown_cells(CoarseGrid& g) {
    if (g.unknown.empty()) return;
    // A faint pull to the known mean keeps a patch with no known neighbour well-posed.
    constexpr double kPull = 1e-6;
    const auto N = static_cast<Eigen::Index>(g.unknown.size());
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(g.unknown.size() * 5);
    Eigen::MatrixXd rhs(N, 3);
    for (Eigen::Index k = 0; k < N; ++k) {
        const size_t c = g.unknown[static_cast<size_t>(k)];
        const int x = static_cast<int>(c % static_cast<size_t>(g.cw)), y = static_cast<int>(c / static_cast<size_t>(g.cw));
        double diagonal = kPull;
        Eigen::Vector3d right = kPull * g.known_mean;
        const std::array<std::array<int, 2>, 4> steps = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
        for (const auto& d : steps) {
            const int nx = x + d[0], ny = y + d[1];
            if (nx < 0 || ny < 0 || nx >= g.cw || ny >= g.ch) continue;
            const size_t n = pixel_index(nx, ny, g.cw);
            if (g.index[n] >= 0) {
                entries.emplace_back(k, g.index[n], -1.0), diagonal += 1;
            } else if (g.known_count[n] > 0) {
                right += g.value[n], diagonal += 1;
            }
        }
        entries.emplace_back(k, k, diagonal);
        rhs.row(k) = right.transpose();
    }
    Eigen::SparseMatrix<double> A(N, N);
    A.setFromTriplets(entries.begin(), entries.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    // A failed factorisation leaves the unknown cells at the known mean: never NaN, which
    // the byte conversion would turn into undefined behaviour.
    const Eigen::MatrixXd solved =
        solver.info() == Eigen::Success ? Eigen::MatrixXd(solver.solve(rhs)) : g.known_mean.transpose().replicate(N, 1);
    for (Eigen::Index k = 0; k < N; ++k)
        g.value[g.unknown[static_cast<size_t>(k)]] = solved.row(k).allFinite() ? Eigen::Vector3d(solved.row(k).transpose()) : g.known_mean;
}

// The membrane (Laplace) interpolation of `field` from the pixels `known` says into those `wanted`
// says (and not known), solved on a grid coarsened until at most about 6,000 cells are unknown
// and read back bilinearly: what it fills is smooth, so its coarse solution loses nothing a user
// sees, and one sparse factorisation of that size takes milliseconds.
void membrane_fill_grid(std::vector<Eigen::Vector3f>& field, const std::vector<char>& known, const std::vector<char>& wanted, int W,
                        int H) {
    size_t count = 0;
    for (size_t i = 0; i < field.size(); ++i) count += wanted[i] && !known[i];
    if (count == 0) return;
    const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count) / 6000.0))));
    CoarseGrid g = coarse_grid(field, known, wanted, W, H, step);
    solve_unknown_cells(g);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = pixel_index(x, y, W);
            if (known[i] || !wanted[i]) continue;
            const double fx = (x + 0.5) / step - 0.5, fy = (y + 0.5) / step - 0.5;
            const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
            Eigen::Vector3d total = Eigen::Vector3d::Zero();
            double weight = 0;
            for (int dy = 0; dy <= 1; ++dy)
                for (int dx = 0; dx <= 1; ++dx) {
                    if (!g.has_value(x0 + dx, y0 + dy)) continue;
                    const double w = (dx ? fx - x0 : 1 - (fx - x0)) * (dy ? fy - y0 : 1 - (fy - y0)) + 1e-9;
                    total += w * g.value[pixel_index(x0 + dx, y0 + dy, g.cw)], weight += w;
                }
            field[i] =
                weight > 0 ? Eigen::Vector3f((total / weight).cast<float>()) : g.value[pixel_index(x / step, y / step, g.cw)].cast<float>();
        }
}

// membrane_fill_grid on the bounding box of the pixels to fill, grown by a ring the coarse grid
// reads its known neighbours from (the few pixels a face uncovers need not a pass over them all).
void membrane_fill(std::vector<Eigen::Vector3f>& field, const std::vector<char>& known, const std::vector<char>& wanted, int W, int H) {
    int x0 = W, y0 = H, x1 = 0, y1 = 0;
    size_t count = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = pixel_index(x, y, W);
            if (!wanted[i] || known[i]) continue;
            x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1), ++count;
        }
    if (count == 0) return;
    const int ring = 2 * static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count) / 6000.0))) + 2;
    x0 = std::max(0, x0 - ring), y0 = std::max(0, y0 - ring), x1 = std::min(W, x1 + ring), y1 = std::min(H, y1 + ring);
    const int w = x1 - x0, h = y1 - y0;
    if (w == W && h == H) return membrane_fill_grid(field, known, wanted, W, H);
    std::vector<Eigen::Vector3f> part(static_cast<size_t>(w) * static_cast<size_t>(h));
    std::vector<char> part_known(part.size()), part_wanted(part.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = pixel_index(x0 + x, y0 + y, W), k = pixel_index(x, y, w);
            part[k] = field[i], part_known[k] = known[i], part_wanted[k] = wanted[i];
        }
    membrane_fill_grid(part, part_known, part_wanted, w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = pixel_index(x0 + x, y0 + y, W);
            if (wanted[i] && !known[i]) field[i] = part[pixel_index(x, y, w)];
        }
}

constexpr float kMostExposureDifference = 24;  // levels of 255

}  // namespace

// The old feathered alpha blend: how much the face moved, feathered by two box blurs (separable),
// zero where the edited face does not cover.
Image alpha_blend(const PhotoRender& render, const Image& photo, int feather) {
    const int W = photo.width, H = photo.height, r = std::max(0, feather);
    std::vector<float> mask = render.moved, tmp(mask.size());
    for (int pass = 0; pass < 2 && r > 0; ++pass) {
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                float sum = 0;
                for (int k = -r; k <= r; ++k) sum += mask[pixel_index(std::clamp(x + k, 0, W - 1), y, W)];
                tmp[pixel_index(x, y, W)] = sum / static_cast<float>(2 * r + 1);
            }
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                float sum = 0;
                for (int k = -r; k <= r; ++k) sum += tmp[pixel_index(x, std::clamp(y + k, 0, H - 1), W)];
                mask[pixel_index(x, y, W)] = sum / static_cast<float>(2 * r + 1);
            }
    }
    Image out = photo;
    for (size_t i = 0; i < mask.size(); ++i) {
        const float a = render.image.rgba[4 * i + 3] ? std::min(1.0f, mask[i]) : 0.0f;
        if (a <= 0) continue;
        for (int c = 0; c < 3; ++c) {
            const size_t j = 4 * i + static_cast<size_t>(c);
            out.rgba[j] = static_cast<uint8_t>(std::lround(a * render.image.rgba[j] + (1 - a) * photo.rgba[j]));
        }
    }
    return out;
}

// Poisson blending: inside the region, the image whose gradients are the re-render's and whose
// border is the photo, found as the re-render plus the membrane of the border's differences.
// Pixels the face uncovered take the membrane of the re-render around them first (no gradients
// of their own), so they fill smoothly. Occluders hold the re-render (the face behind them) with
// no correction, and go back on top afterwards exactly as they were.
Image gradient_blend(const PhotoRender& render, const Image& photo) {
    // All of it inside the render's window (local coordinates): nothing outside it changes.
    const PixelWindow& box = render.window;
    const int W = photo.width, w = box.width(), h = box.height();
    Image out = photo;
    if (w <= 0 || h <= 0) return out;
    const size_t pixels = static_cast<size_t>(w) * static_cast<size_t>(h);
    auto global = [&](int x, int y) { return pixel_index(box.x0 + x, box.y0 + y, W); };
    std::vector<char> core(pixels, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = global(x, y);
            core[pixel_index(x, y, w)] = (render.image.rgba[4 * i + 3] && render.moved[i] > 0.02f) || render.uncovered[i];
        }
    // Grown by two pixels (a row pass, then a column pass), so that the region's border lies where
    // the re-render is the photo.
    std::vector<char> rows(pixels, 0), region(pixels, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int d = -2; d <= 2 && !rows[pixel_index(x, y, w)]; ++d)
                rows[pixel_index(x, y, w)] = x + d >= 0 && x + d < w && core[pixel_index(x + d, y, w)];
    bool any = false;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            bool near = false;
            for (int d = -2; d <= 2 && !near; ++d) near = y + d >= 0 && y + d < h && rows[pixel_index(x, y + d, w)];
            region[pixel_index(x, y, w)] = near;
            any = any || near;
        }
    if (!any) return out;
    auto rgb = [](const Image& image, size_t i) {
        return Eigen::Vector3f(image.rgba[4 * i], image.rgba[4 * i + 1], image.rgba[4 * i + 2]);
    };
    std::vector<Eigen::Vector3f> guide(pixels), correction(pixels);
    std::vector<char> not_uncovered(pixels), uncovered(pixels), outside(pixels);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = global(x, y), k = pixel_index(x, y, w);
            guide[k] = render.image.rgba[4 * i + 3] ? rgb(render.image, i) : rgb(photo, i);
            uncovered[k] = render.uncovered[i], not_uncovered[k] = !render.uncovered[i];
        }
    membrane_fill(guide, not_uncovered, uncovered, w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t k = pixel_index(x, y, w);
            // An occluder says nothing of the face's colour where it is: known, without a correction
            // (a fixed occluder's colour would bleed into the skin around it).
            const size_t i = global(x, y);
            const bool occluder = !render.occluder.empty() && render.occluder[i];
            outside[k] = !region[k] || occluder;
            // Beyond the region the face did not move, so the re-render is the photo there but
            // for its exposure, which the correction carries inwards; where they differ by more,
            // the re-render is not the photo's (a filled pixel at a silhouette) and says nothing.
            const Eigen::Vector3f difference = rgb(photo, i) - guide[k];
            correction[k] = !region[k] && !occluder && difference.cwiseAbs().maxCoeff() <= kMostExposureDifference
                                ? difference
                                : Eigen::Vector3f::Zero();
        }
    membrane_fill(correction, outside, region, w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t k = pixel_index(x, y, w);
            if (!region[k]) continue;
            const Eigen::Vector3f f = (guide[k] + correction[k]) / 255.0f;
            for (int c = 0; c < 3; ++c) out.rgba[4 * global(x, y) + static_cast<size_t>(c)] = to_byte(f[c]);
        }
    return out;
}

}  // namespace apathy::photo_detail
