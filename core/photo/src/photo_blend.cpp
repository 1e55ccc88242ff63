// The re-rendered face blended into its photo: in the gradient domain (the default) or with the
// older feathered alpha mask.
#include "photo_blend.hpp"

#include "photo_view.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace apathy::photo_detail {
namespace {

// The field on a grid of step x step cells: a known cell holds the mean of its known pixels; an
// unknown cell has wanted pixels and no known one (index: its unknown's number, else -1).
struct CoarseGrid {
    int step = 1, cw = 0, ch = 0;
    Scratch<Eigen::Vector3d> value;
    Scratch<int> known_count, index;
    std::vector<size_t> unknown;
    Eigen::Vector3d known_mean = Eigen::Vector3d::Zero();

    CoarseGrid(ScratchPool& pool, int W, int H, int cell_step)
        : step(cell_step),
          cw((W + cell_step - 1) / cell_step),
          ch((H + cell_step - 1) / cell_step),
          value(pool, cells(), Eigen::Vector3d::Zero()),
          known_count(pool, cells(), 0),
          index(pool, cells(), -1) {}
    size_t cells() const { return static_cast<size_t>(cw) * static_cast<size_t>(ch); }
    bool has_value(int cx, int cy) const {
        if (cx < 0 || cy < 0 || cx >= cw || cy >= ch) return false;
        const size_t c = pixel_index(cx, cy, cw);
        return known_count[c] > 0 || index[c] >= 0;
    }
};

// The cells' known means (rows of cells in parallel; the mean of them all summed row by row, in
// order, so that any number of threads gives the same sums) over `box` of a W-wide field.
void gather(CoarseGrid& g, const std::vector<Eigen::Vector3f>& field, const std::vector<char>& known, const std::vector<char>& wanted,
            int W, const PixelWindow& box) {
    constexpr int kNeeded = -2;  // a wanted pixel lies in the cell (an unknown, unless a known one does too)
    std::vector<Eigen::Vector3d> row_sum(static_cast<size_t>(g.ch), Eigen::Vector3d::Zero());
    std::vector<long> row_count(static_cast<size_t>(g.ch), 0);
#pragma omp parallel for schedule(static)
    for (int cy = 0; cy < g.ch; ++cy)
        for (int y = cy * g.step; y < std::min(box.height(), (cy + 1) * g.step); ++y)
            for (int x = 0; x < box.width(); ++x) {
                const size_t i = pixel_index(box.x0 + x, box.y0 + y, W), cell = pixel_index(x / g.step, cy, g.cw);
                if (known[i]) {
                    g.value[cell] += field[i].cast<double>(), ++g.known_count[cell];
                    row_sum[static_cast<size_t>(cy)] += field[i].cast<double>(), ++row_count[static_cast<size_t>(cy)];
                } else if (wanted[i]) {
                    g.index[cell] = kNeeded;
                }
            }
    long everything_count = 0;
    for (int cy = 0; cy < g.ch; ++cy)
        g.known_mean += row_sum[static_cast<size_t>(cy)], everything_count += row_count[static_cast<size_t>(cy)];
    if (everything_count > 0) g.known_mean /= static_cast<double>(everything_count);
    for (size_t c = 0; c < g.cells(); ++c) {
        if (g.known_count[c] > 0) g.value[c] /= g.known_count[c];
        if (g.index[c] != kNeeded) continue;
        g.index[c] = g.known_count[c] == 0 ? static_cast<int>(g.unknown.size()) : -1;
        if (g.known_count[c] == 0) g.unknown.push_back(c);
    }
}

// The discrete Laplace equation on a cw x ch grid, the known cells its boundary: `unknown` lists
// the unknown cells (row-major indices), `neighbour(c)` says what cell c is (its unknown's number,
// or kKnown with its value, or kNothing: neither, and left out). A faint pull to `known_mean`
// keeps a patch with no known neighbour well-posed. The solution, one row per unknown.
constexpr int kKnown = -1, kNothing = -3;
template <class Neighbour>
Eigen::MatrixXd solve_laplace(const std::vector<size_t>& unknown, int cw, int ch, const Eigen::Vector3d& known_mean,
                              Neighbour&& neighbour) {
    constexpr double kPull = 1e-6;
    const auto N = static_cast<Eigen::Index>(unknown.size());
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(unknown.size() * 5);
    Eigen::MatrixXd rhs(N, 3);
    for (Eigen::Index k = 0; k < N; ++k) {
        const size_t c = unknown[static_cast<size_t>(k)];
        const int x = static_cast<int>(c % static_cast<size_t>(cw)), y = static_cast<int>(c / static_cast<size_t>(cw));
        double diagonal = kPull;
        Eigen::Vector3d right = kPull * known_mean;
        const std::array<std::array<int, 2>, 4> steps = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
        for (const auto& d : steps) {
            const int nx = x + d[0], ny = y + d[1];
            if (nx < 0 || ny < 0 || nx >= cw || ny >= ch) continue;
            Eigen::Vector3d value;
            const int index = neighbour(pixel_index(nx, ny, cw), value);
            if (index >= 0) {
                entries.emplace_back(k, index, -1.0), diagonal += 1;
            } else if (index == kKnown) {
                right += value, diagonal += 1;
            }
        }
        entries.emplace_back(k, k, diagonal);
        rhs.row(k) = right.transpose();
    }
    Eigen::SparseMatrix<double> A(N, N);
    A.setFromTriplets(entries.begin(), entries.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    // A failed factorisation leaves the unknowns at the known mean: never NaN, which the byte
    // conversion would turn into undefined behaviour.
    Eigen::MatrixXd solved = solver.info() == Eigen::Success ? Eigen::MatrixXd(solver.solve(rhs)) : known_mean.transpose().replicate(N, 1);
    for (Eigen::Index k = 0; k < N; ++k)
        if (!solved.row(k).allFinite()) solved.row(k) = known_mean.transpose();
    return solved;
}

// The unknown cells' values.
void solve_unknown_cells(CoarseGrid& g) {
    if (g.unknown.empty()) return;
    const Eigen::MatrixXd solved = solve_laplace(g.unknown, g.cw, g.ch, g.known_mean, [&](size_t c, Eigen::Vector3d& value) {
        if (g.index[c] >= 0) return g.index[c];
        if (g.known_count[c] == 0) return kNothing;
        value = g.value[c];
        return kKnown;
    });
    for (Eigen::Index k = 0; k < solved.rows(); ++k) g.value[g.unknown[static_cast<size_t>(k)]] = solved.row(k).transpose();
}

// The membrane at the pixels themselves (a grid of step 1, where only the unknowns and their
// neighbours matter): the few pixels a face uncovers along its jaw need no grid over their box.
void membrane_fill_pixels(std::vector<Eigen::Vector3f>& field, const std::vector<char>& known, const std::vector<char>& wanted, int W,
                          const PixelWindow& box) {
    const int w = box.width(), h = box.height();
    std::vector<std::vector<size_t>> row_unknown(static_cast<size_t>(h));
    std::vector<Eigen::Vector3d> row_sum(static_cast<size_t>(h), Eigen::Vector3d::Zero());
    std::vector<long> row_count(static_cast<size_t>(h), 0);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = pixel_index(box.x0 + x, box.y0 + y, W);
            if (known[i]) {
                row_sum[static_cast<size_t>(y)] += field[i].cast<double>(), ++row_count[static_cast<size_t>(y)];
            } else if (wanted[i]) {
                row_unknown[static_cast<size_t>(y)].push_back(pixel_index(x, y, w));
            }
        }
    std::vector<size_t> unknown;  // box indices, row-major: their numbers by binary search
    Eigen::Vector3d known_mean = Eigen::Vector3d::Zero();
    long known_count = 0;
    for (int y = 0; y < h; ++y) {
        unknown.insert(unknown.end(), row_unknown[static_cast<size_t>(y)].begin(), row_unknown[static_cast<size_t>(y)].end());
        known_mean += row_sum[static_cast<size_t>(y)], known_count += row_count[static_cast<size_t>(y)];
    }
    if (unknown.empty()) return;
    if (known_count > 0) known_mean /= static_cast<double>(known_count);
    auto global = [&](size_t c) {
        return pixel_index(box.x0 + static_cast<int>(c % static_cast<size_t>(w)), box.y0 + static_cast<int>(c / static_cast<size_t>(w)), W);
    };
    const Eigen::MatrixXd solved = solve_laplace(unknown, w, h, known_mean, [&](size_t c, Eigen::Vector3d& value) {
        const size_t i = global(c);
        if (known[i]) {
            value = field[i].cast<double>();
            return kKnown;
        }
        if (!wanted[i]) return kNothing;
        return static_cast<int>(std::lower_bound(unknown.begin(), unknown.end(), c) - unknown.begin());
    });
    for (size_t k = 0; k < unknown.size(); ++k)
        field[global(unknown[k])] = solved.row(static_cast<Eigen::Index>(k)).transpose().cast<float>();
}

// The membrane (Laplace) interpolation of `field` (W wide) from the pixels `known` says into those
// `wanted` says (and not known), inside `box`: solved on a grid coarsened until at most about 6,000
// cells are unknown and read back bilinearly. What it fills is smooth, so its coarse solution
// loses nothing a user sees, and one sparse factorisation of that size takes milliseconds.
void membrane_fill_grid(std::vector<Eigen::Vector3f>& field, const std::vector<char>& known, const std::vector<char>& wanted, int W,
                        const PixelWindow& box, size_t count, ScratchPool& pool) {
    const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count) / 6000.0))));
    if (step == 1) return membrane_fill_pixels(field, known, wanted, W, box);
    CoarseGrid g(pool, box.width(), box.height(), step);
    gather(g, field, known, wanted, W, box);
    solve_unknown_cells(g);
    // Read back bilinearly from the cells whose centres surround each pixel, in floats, from the
    // cells that have a value (a column's cells and their shares are the same on every row, so
    // they are found once).
    auto cell_and_share = [step](int pixel) {
        const float f = (static_cast<float>(pixel) + 0.5f) / static_cast<float>(step) - 0.5f;
        const int cell = static_cast<int>(std::floor(f));
        return std::pair{cell, f - static_cast<float>(cell)};
    };
    std::vector<std::pair<int, float>> columns(static_cast<size_t>(box.width()));
    for (int x = 0; x < box.width(); ++x) columns[static_cast<size_t>(x)] = cell_and_share(x);
    // Each cell's value and whether it has one, with a ring of empty cells round the grid so that
    // the four cells round a pixel need no bounds test.
    const int rw = g.cw + 2;
    std::vector<Eigen::Vector4f> cell(static_cast<size_t>(rw) * static_cast<size_t>(g.ch + 2), Eigen::Vector4f::Zero());
    for (int cy = 0; cy < g.ch; ++cy)
        for (int cx = 0; cx < g.cw; ++cx)
            if (g.has_value(cx, cy)) cell[pixel_index(cx + 1, cy + 1, rw)] << g.value[pixel_index(cx, cy, g.cw)].cast<float>(), 1.0f;
#pragma omp parallel for schedule(static)
    for (int y = 0; y < box.height(); ++y) {
        const auto [y0, ty] = cell_and_share(y);
        for (int x = 0; x < box.width(); ++x) {
            const size_t i = pixel_index(box.x0 + x, box.y0 + y, W);
            if (known[i] || !wanted[i]) continue;
            const auto [x0, tx] = columns[static_cast<size_t>(x)];
            // A weight (the 4th coordinate) of 1 for a cell with a value, 0 without; the 1e-9 of
            // each share keeps a pixel on a cell's centre line from dividing by zero.
            const float sx[2] = {1 - tx + 1e-9f, tx + 1e-9f}, sy[2] = {1 - ty + 1e-9f, ty + 1e-9f};
            Eigen::Vector4f total = Eigen::Vector4f::Zero();
            for (int dy = 0; dy <= 1; ++dy)
                for (int dx = 0; dx <= 1; ++dx) total += sx[dx] * sy[dy] * cell[pixel_index(x0 + dx + 1, y0 + dy + 1, rw)];
            field[i] =
                total.w() > 0 ? Eigen::Vector3f(total.head<3>() / total.w()) : g.value[pixel_index(x / step, y / step, g.cw)].cast<float>();
        }
    }
}

// membrane_fill_grid on the bounding box of the pixels to fill, grown by a ring the coarse grid
// reads its known neighbours from (the few pixels a face uncovers need not a pass over them all).
void membrane_fill(std::vector<Eigen::Vector3f>& field, const std::vector<char>& known, const std::vector<char>& wanted, int W, int H,
                   ScratchPool& pool) {
    int x0 = W, y0 = H, x1 = 0, y1 = 0;
    size_t count = 0;
#pragma omp parallel for schedule(static) reduction(min : x0, y0) reduction(max : x1, y1) reduction(+ : count)
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = pixel_index(x, y, W);
            if (!wanted[i] || known[i]) continue;
            x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1), ++count;
        }
    if (count == 0) return;
    const int ring = 2 * static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count) / 6000.0))) + 2;
    const PixelWindow box{std::max(0, x0 - ring), std::max(0, y0 - ring), std::min(W, x1 + ring), std::min(H, y1 + ring)};
    membrane_fill_grid(field, known, wanted, W, box, count, pool);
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
void gradient_blend(const PhotoRender& render, const Image& photo, ScratchPool& pool, Image& out) {
    // All of it inside the render's window (local coordinates): nothing outside it changes.
    const PixelWindow& box = render.window;
    const int W = photo.width, w = box.width(), h = box.height();
    out.width = photo.width, out.height = photo.height;
    out.rgba.resize(photo.rgba.size());  // in its own buffer, when that is large enough
#pragma omp parallel for schedule(static)
    for (int y = 0; y < photo.height; ++y)
        std::copy_n(&photo.rgba[4 * pixel_index(0, y, W)], 4 * static_cast<size_t>(W), &out.rgba[4 * pixel_index(0, y, W)]);
    if (w <= 0 || h <= 0) return;
    const size_t pixels = static_cast<size_t>(w) * static_cast<size_t>(h);
    auto global = [&](int x, int y) { return pixel_index(box.x0 + x, box.y0 + y, W); };
    auto rgb = [](const Image& image, size_t i) {
        return Eigen::Vector3f(image.rgba[4 * i], image.rgba[4 * i + 1], image.rgba[4 * i + 2]);
    };
    // What moved (the core), the re-render over the photo (the guide), and what the face uncovered.
    Scratch<char> core(pool, pixels), not_uncovered(pool, pixels), uncovered(pool, pixels);  // all written in full
    Scratch<Eigen::Vector3f> guide(pool, pixels), correction(pool, pixels);                  // both written in full below
    bool any = false;
#pragma omp parallel for schedule(static) reduction(|| : any)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = global(x, y), k = pixel_index(x, y, w);
            const bool covered = render.image.rgba[4 * i + 3] != 0;
            core[k] = (covered && render.moved[i] > 0.02f) || render.uncovered[i];
            any = any || core[k];
            guide[k] = covered ? rgb(render.image, i) : rgb(photo, i);
            uncovered[k] = render.uncovered[i], not_uncovered[k] = !render.uncovered[i];
        }
    if (!any) return;
    // The core grown by two pixels, so that the region's border lies where the re-render is the photo.
    Scratch<char> rows(pool, pixels), region(pool, pixels), outside(pool, pixels);  // written in full
    grow_mask(*core, w, h, 2, *rows, *region);
    membrane_fill(*guide, *not_uncovered, *uncovered, w, h, pool);
#pragma omp parallel for schedule(static)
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
    membrane_fill(*correction, *outside, *region, w, h, pool);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t k = pixel_index(x, y, w);
            if (!region[k]) continue;
            const Eigen::Vector3f f = (guide[k] + correction[k]) / 255.0f;
            for (int c = 0; c < 3; ++c) out.rgba[4 * global(x, y) + static_cast<size_t>(c)] = to_byte(f[c]);
        }
}

}  // namespace apathy::photo_detail
