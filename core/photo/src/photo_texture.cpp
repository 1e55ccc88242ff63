#include "apathy/photo_texture.hpp"
#include "photo_fill.hpp"
#include "photo_view.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/morph.hpp"

#include <omp.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace apathy {
using namespace photo_detail;
namespace {
// Texels no triangle wrote take their written neighbours' mean, twice: no dark seams where
// bilinear filtering reaches across a chart's border. In place (each pass gathers its new texels,
// then writes them): copies of the atlas would cost more in fresh pages than the work itself.
// Most of the atlas lies far from every chart, so each pass first marks the texels with a written
// one in their 3 x 3 (a maximum over rows, then over columns) and averages only those.
void dilate(Image& atlas, std::vector<char>& written) {
    struct Texel {
        size_t index;
        uint8_t rgb[3];
    };
    const size_t W = static_cast<size_t>(atlas.width);
    std::vector<char> in_row(written.size()), near_written(written.size());
    for (int pass = 0; pass < 2; ++pass) {
        const int H = atlas.height;
#pragma omp parallel for schedule(static)
        for (int y = 0; y < H; ++y) {
            const char* from = &written[static_cast<size_t>(y) * W];
            char* to = &in_row[static_cast<size_t>(y) * W];
            for (size_t x = 0; x < W; ++x) to[x] = static_cast<char>(from[x] | (x > 0 && from[x - 1]) | (x + 1 < W && from[x + 1]));
        }
#pragma omp parallel for schedule(static)
        for (int y = 0; y < H; ++y) {
            const size_t row = static_cast<size_t>(y) * W;
            for (size_t x = 0; x < W; ++x)
                near_written[row + x] =
                    static_cast<char>(in_row[row + x] | (y > 0 && in_row[row + x - W]) | (y + 1 < H && in_row[row + x + W]));
        }
        std::vector<std::vector<Texel>> found(static_cast<size_t>(omp_get_max_threads()));
#pragma omp parallel for schedule(static)
        for (int y = 0; y < atlas.height; ++y)
            for (int x = 0; x < atlas.width; ++x) {
                const size_t i = static_cast<size_t>(y) * W + static_cast<size_t>(x);
                if (written[i] || !near_written[i]) continue;
                int sum[3] = {0, 0, 0}, count = 0;
                for (int ny = std::max(0, y - 1); ny <= std::min(atlas.height - 1, y + 1); ++ny)
                    for (int nx = std::max(0, x - 1); nx <= std::min(atlas.width - 1, x + 1); ++nx) {
                        const size_t j = static_cast<size_t>(ny) * static_cast<size_t>(atlas.width) + static_cast<size_t>(nx);
                        if (!written[j]) continue;
                        for (int c = 0; c < 3; ++c) sum[c] += atlas.rgba[4 * j + static_cast<size_t>(c)];
                        ++count;
                    }
                if (count == 0) continue;
                found[static_cast<size_t>(omp_get_thread_num())].push_back(
                    {i,
                     {static_cast<uint8_t>(sum[0] / count), static_cast<uint8_t>(sum[1] / count), static_cast<uint8_t>(sum[2] / count)}});
            }
        for (const auto& list : found)
            for (const Texel& t : list) {
                std::copy_n(t.rgb, 3, &atlas.rgba[4 * t.index]);
                written[t.index] = 1;
            }
    }
}

// The atlas's charts: each triangle's UV tile (the floor of its centre's u), the eyes moved to a
// tile of their own after the others.
// Texels the photo shows take its pixel, the rest the filled colours (`fallback`, per vertex).
void paint_atlas(const Model& model, const PhotoView& view, const Image& photo, const std::vector<char>& occluder,
                 const Eigen::Matrix3Xf& fallback, int tile_pixels, FaceTexture& out) {
    const TextureLayout& layout = model.texture;
    const Eigen::Index T = model.faces.cols();
    auto is_eye = [&](Eigen::Index t) {
        if (model.parts.empty()) return false;
        const std::string& part = model.parts.names[static_cast<size_t>(model.parts.of_vertex[static_cast<size_t>(model.faces(0, t))])];
        return part == "sclera" || part == "iris" || part == "pupil";
    };
    std::vector<int> tile(static_cast<size_t>(T));
    int regular_tiles = 1;
    bool eyes = false;
    for (Eigen::Index t = 0; t < T; ++t) {
        const double u = (layout.uv(0, layout.face_uv(0, t)) + layout.uv(0, layout.face_uv(1, t)) + layout.uv(0, layout.face_uv(2, t))) / 3;
        tile[static_cast<size_t>(t)] = std::max(0, static_cast<int>(std::floor(u)));
        if (is_eye(t))
            eyes = true;
        else
            regular_tiles = std::max(regular_tiles, tile[static_cast<size_t>(t)] + 1);
    }
    const int tiles = regular_tiles + (eyes ? 1 : 0);
    out.atlas =
        Image{tiles * tile_pixels, tile_pixels, std::vector<uint8_t>(static_cast<size_t>(tiles) * tile_pixels * tile_pixels * 4, 0)};
    for (size_t i = 3; i < out.atlas.rgba.size(); i += 4) out.atlas.rgba[i] = 255;
    std::vector<char> written(static_cast<size_t>(tiles) * tile_pixels * tile_pixels, 0);
    std::vector<int> atlas_index(static_cast<size_t>(layout.uv.cols()) * static_cast<size_t>(tiles), -1);  // (model uv, tile) -> atlas uv
    std::vector<Eigen::Vector2d> atlas_uv;
    out.atlas_face_uv.resize(3, T);
    std::vector<std::array<Eigen::Vector2f, 3>> corners(static_cast<size_t>(T));
    for (Eigen::Index t = 0; t < T; ++t) {
        const int chart = is_eye(t) ? regular_tiles : tile[static_cast<size_t>(t)];
        const double tile_u = is_eye(t) ? std::floor(layout.uv(0, layout.face_uv(0, t))) : tile[static_cast<size_t>(t)];
        for (int k = 0; k < 3; ++k) {
            const int uv = layout.face_uv(k, t);
            const Eigen::Vector2d a((chart + layout.uv(0, uv) - tile_u) / tiles, layout.uv(1, uv));
            int& index = atlas_index[static_cast<size_t>(uv) * static_cast<size_t>(tiles) + static_cast<size_t>(chart)];
            if (index < 0) {
                index = static_cast<int>(atlas_uv.size());
                atlas_uv.push_back(a);
            }
            out.atlas_face_uv(k, t) = index;
            corners[static_cast<size_t>(t)][static_cast<size_t>(k)] = Eigen::Vector2f(
                static_cast<float>(a.x() * out.atlas.width - 0.5), static_cast<float>((1 - a.y()) * out.atlas.height - 0.5));
        }
    }
    for_row_bands(out.atlas.height, [&](int row_begin, int row_end) {
        for (Eigen::Index t = 0; t < T; ++t) {
            const Eigen::Vector3i f = model.faces.col(t);
            const float face_facing = std::min(
                {view.facing[static_cast<size_t>(f[0])], view.facing[static_cast<size_t>(f[1])], view.facing[static_cast<size_t>(f[2])]});
            const bool takes_photo = view.takes_photo[static_cast<size_t>(f[0])] && view.takes_photo[static_cast<size_t>(f[1])] &&
                                     view.takes_photo[static_cast<size_t>(f[2])];
            const auto& c = corners[static_cast<size_t>(t)];
            scan_triangle(c[0], c[1], c[2], out.atlas.width, row_begin, row_end, [&](int x, int y, const Eigen::Vector3f& w) {
                const Eigen::Vector3f p =
                    w[0] * view.projected.col(f[0]) + w[1] * view.projected.col(f[1]) + w[2] * view.projected.col(f[2]);
                const bool seen = takes_photo && face_facing >= view.min_facing && view.unoccluded(p.x(), p.y(), p.z()) &&
                                  !occluded_at(occluder, photo, p.x(), p.y());
                const Eigen::Vector3f colour =
                    seen ? sample(photo, p.x(), p.y())
                         : Eigen::Vector3f(w[0] * fallback.col(f[0]) + w[1] * fallback.col(f[1]) + w[2] * fallback.col(f[2]));
                const size_t i = static_cast<size_t>(y) * static_cast<size_t>(out.atlas.width) + static_cast<size_t>(x);
                for (int ch = 0; ch < 3; ++ch) out.atlas.rgba[4 * i + static_cast<size_t>(ch)] = to_byte(colour[ch]);
                written[i] = 1;
            });
        }
    });
    dilate(out.atlas, written);
    out.atlas_uv.resize(2, static_cast<Eigen::Index>(atlas_uv.size()));
    for (size_t i = 0; i < atlas_uv.size(); ++i) out.atlas_uv.col(static_cast<Eigen::Index>(i)) = atlas_uv[i];
}

}  // namespace

Raster rasterize(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const PhotoCamera& camera, int width, int height) {
    return rasterize_projected(project_vertices(shape, camera), faces, width, height);
}

int FaceTexture::seen_count() const { return static_cast<int>(std::count(seen.begin(), seen.end(), 1)); }

FaceTexture extract_texture(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, const Image& photo,
                            int tile_pixels, const PhotoVisibility& visibility) {
    check_inputs(model, shape, photo, "texture");
    const PhotoView view(model, shape, camera, photo, visibility, /*with_triangles=*/true);
    // Hair, a hat or a hand in front of the face is not the face's colour; nor is a shadowed or
    // odd pixel of the skin, which the fill replaces with its surroundings' colour.
    const std::vector<char> occluder = find_occluders_in(model, view, photo, 4.0, 0.5);
    FaceTexture out;
    const Eigen::Index n = model.vertex_count();
    out.seen.assign(static_cast<size_t>(n), 0);
    for (Eigen::Index v = 0; v < n; ++v)
        out.seen[static_cast<size_t>(v)] = view.vertex_seen(v) && !occluded_at(occluder, photo, view.projected(0, v), view.projected(1, v));
    const Eigen::Matrix3Xf normals = camera_normals(shape, model.faces, camera);
    const FilledColours filled = fill_colours(model, view, photo, out.seen, normals);
    out.vertex_colours.resize(3, n);
    for (Eigen::Index v = 0; v < n; ++v) out.vertex_colours.col(v) = filled.at(v, normals.col(v));
    out.source = filled.source;
    if (!model.texture.empty() && tile_pixels > 0) paint_atlas(model, view, photo, occluder, out.vertex_colours, tile_pixels, out);
    return out;
}

std::vector<std::string> textured_obj_paths(const std::string& path, bool atlas) {
    const std::filesystem::path p(path);
    std::vector<std::string> out = {path, p.parent_path() / (p.stem().string() + ".mtl")};
    if (atlas) out.push_back(p.parent_path() / (p.stem().string() + ".png"));
    return out;
}

void write_textured_obj(const std::string& path, const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const FaceTexture& texture,
                        Existing existing) {
    const bool atlas = texture.atlas.width > 0;
    const std::vector<std::string> paths = textured_obj_paths(path, atlas);
    refuse_existing(paths, existing);
    const std::string stem = std::filesystem::path(path).stem().string();
    std::string obj = "# apathy: the fitted face textured from its photo\nmtllib " + stem + ".mtl\n";
    char line[160];
    for (Eigen::Index v = 0; v < shape.size() / 3; ++v) {
        if (atlas)
            std::snprintf(line, sizeof line, "v %.6g %.6g %.6g\n", shape[3 * v], shape[3 * v + 1], shape[3 * v + 2]);
        else  // per-vertex colours, the extension MeshLab and Blender read
            std::snprintf(line, sizeof line, "v %.6g %.6g %.6g %.4f %.4f %.4f\n", shape[3 * v], shape[3 * v + 1], shape[3 * v + 2],
                          texture.vertex_colours(0, v), texture.vertex_colours(1, v), texture.vertex_colours(2, v));
        obj += line;
    }
    if (atlas)
        for (Eigen::Index i = 0; i < texture.atlas_uv.cols(); ++i) {
            std::snprintf(line, sizeof line, "vt %.6f %.6f\n", texture.atlas_uv(0, i), texture.atlas_uv(1, i));
            obj += line;
        }
    obj += "usemtl face\n";
    for (Eigen::Index t = 0; t < faces.cols(); ++t) {
        if (atlas)
            std::snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d\n", faces(0, t) + 1, texture.atlas_face_uv(0, t) + 1, faces(1, t) + 1,
                          texture.atlas_face_uv(1, t) + 1, faces(2, t) + 1, texture.atlas_face_uv(2, t) + 1);
        else
            std::snprintf(line, sizeof line, "f %d %d %d\n", faces(0, t) + 1, faces(1, t) + 1, faces(2, t) + 1);
        obj += line;
    }
    std::string mtl = "newmtl face\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\n";
    if (atlas) {
        mtl += "map_Kd " + stem + ".png\n";
        write_png(texture.atlas, paths[2], existing);
    }
    write_file_atomically(paths[1], mtl, existing);
    write_file_atomically(paths[0], obj, existing);  // last: the OBJ names the others
}

}  // namespace apathy
