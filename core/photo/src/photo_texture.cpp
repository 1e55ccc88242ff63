#include "apathy/photo_texture.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/materials.hpp"
#include "apathy/morph.hpp"

#include <omp.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace apathy {
namespace {

// Every vertex in the photo's pixels: x right, y down, depth towards the camera (all in pixels).
Eigen::Matrix3Xf project_vertices(const Eigen::VectorXd& shape, const OrthoCamera& camera) {
    const Eigen::Index n = shape.size() / 3;
    Eigen::Matrix3Xf out(3, n);
    const Eigen::Matrix3d R = camera.scale * camera.rotation;
    for (Eigen::Index v = 0; v < n; ++v) {
        const Eigen::Vector3d r = R * shape.segment<3>(3 * v);
        out.col(v) << static_cast<float>(r.x() + camera.translation.x()), static_cast<float>(-r.y() + camera.translation.y()),
            static_cast<float>(r.z());
    }
    return out;
}

// How steeply each vertex's surface faces the camera: |n . view axis|, 0 edge-on, 1 head-on.
std::vector<float> facing(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const OrthoCamera& camera) {
    Eigen::VectorXf normals;
    compute_vertex_normals(shape, faces, normals);
    const Eigen::Vector3f axis = camera.rotation.row(2).transpose().cast<float>();
    std::vector<float> out(static_cast<size_t>(normals.size() / 3));
    for (size_t v = 0; v < out.size(); ++v) out[v] = std::abs(axis.dot(normals.segment<3>(3 * static_cast<Eigen::Index>(v))));
    return out;
}

// Calls visit(x, y, weights) for every integer point (pixel centre) inside the 2D triangle, on
// rows [row_begin, row_end) of a width x height grid. Threads that scan disjoint rows write
// disjoint pixels, so the result is the same for any number of them.
template <class Visit>
void scan_triangle(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c, int width, int row_begin, int row_end,
                   Visit&& visit) {
    const float area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (!(std::abs(area) > 1e-12f)) return;
    const float top = std::min({a.y(), b.y(), c.y()}), bottom = std::max({a.y(), b.y(), c.y()});
    if (bottom < static_cast<float>(row_begin) || top > static_cast<float>(row_end)) return;
    // Bounds clamped as floats first: a far-out vertex must not overflow the conversion to int.
    auto clamp_to = [](float v, int hi) { return std::clamp(v, -1.0f, static_cast<float>(hi) + 1.0f); };
    const float left = std::min({a.x(), b.x(), c.x()}), right = std::max({a.x(), b.x(), c.x()});
    if (!(left <= right) || !(top <= bottom)) return;  // NaN
    const int x0 = std::max(0, static_cast<int>(std::ceil(clamp_to(left, width))));
    const int x1 = std::min(width - 1, static_cast<int>(std::floor(clamp_to(right, width))));
    const int y0 = std::max(row_begin, static_cast<int>(std::ceil(clamp_to(top, row_end))));
    const int y1 = std::min(row_end - 1, static_cast<int>(std::floor(clamp_to(bottom, row_end))));
    // The weights are affine in x: one step per pixel along a row.
    const float inverse = 1 / area;
    const float dwa = -(c.y() - b.y()) * inverse, dwb = -(a.y() - c.y()) * inverse;
    for (int y = y0; y <= y1; ++y) {
        const float px = static_cast<float>(x0), py = static_cast<float>(y);
        float wa = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) * inverse;
        float wb = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) * inverse;
        for (int x = x0; x <= x1; ++x, wa += dwa, wb += dwb) {
            const float wc = 1 - wa - wb;
            if (wa < -1e-6f || wb < -1e-6f || wc < -1e-6f) continue;
            visit(x, y, Eigen::Vector3f(wa, wb, wc));
        }
    }
}

// Runs work(row_begin, row_end) on bands of rows, one per thread.
template <class Work>
void for_row_bands(int height, Work&& work) {
    const int bands = std::max(1, std::min(omp_get_max_threads(), height));
#pragma omp parallel for schedule(static)
    for (int band = 0; band < bands; ++band) work(height * band / bands, height * (band + 1) / bands);
}

// `depth_only`: the visibility tests need the front depth alone, and the triangle and weight
// buffers (4 of every 5 bytes) would cost more in fresh pages than the scan.
Raster rasterize_projected(const Eigen::Matrix3Xf& p, const Eigen::Matrix3Xi& faces, int width, int height, bool depth_only = false) {
    Raster r;
    r.width = width, r.height = height;
    const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
    if (!depth_only) {
        r.triangle.assign(pixels, -1);
        r.weights.assign(pixels, Eigen::Vector3f::Zero());
    }
    r.depth.assign(pixels, -std::numeric_limits<float>::infinity());
    for_row_bands(height, [&](int row_begin, int row_end) {
        for (Eigen::Index t = 0; t < faces.cols(); ++t) {
            const Eigen::Vector3f a = p.col(faces(0, t)), b = p.col(faces(1, t)), c = p.col(faces(2, t));
            scan_triangle(a.head<2>(), b.head<2>(), c.head<2>(), width, row_begin, row_end, [&](int x, int y, const Eigen::Vector3f& w) {
                const size_t i = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
                const float depth = w[0] * a.z() + w[1] * b.z() + w[2] * c.z();
                if (depth <= r.depth[i]) return;
                r.depth[i] = depth;
                if (!depth_only) r.triangle[i] = static_cast<int>(t), r.weights[i] = w;
            });
        }
    });
    return r;
}

Eigen::Vector3f sample(const Image& photo, float x, float y) {  // bilinear, pixel centres at integers
    if (!std::isfinite(x) || !std::isfinite(y)) return Eigen::Vector3f::Zero();
    x = std::clamp(x, 0.0f, static_cast<float>(photo.width - 1));
    y = std::clamp(y, 0.0f, static_cast<float>(photo.height - 1));
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const int x1 = std::min(x0 + 1, photo.width - 1), y1 = std::min(y0 + 1, photo.height - 1);
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    auto pixel = [&](int px, int py) -> Eigen::Vector3f {  // a value: an Eigen expression would outlive its operand
        const uint8_t* q = &photo.rgba[(static_cast<size_t>(py) * static_cast<size_t>(photo.width) + static_cast<size_t>(px)) * 4];
        return Eigen::Vector3f(q[0], q[1], q[2]) / 255.0f;
    };
    return (1 - fy) * ((1 - fx) * pixel(x0, y0) + fx * pixel(x1, y0)) + fy * ((1 - fx) * pixel(x0, y1) + fx * pixel(x1, y1));
}

// What the photo shows of the shape, per vertex and per point on a triangle.
struct PhotoView {
    Eigen::Matrix3Xf projected;
    Raster raster;
    std::vector<float> facing;
    std::vector<char> takes_photo;  // per vertex: may take the photo's colour (the face, or all)
    float tolerance = 0, min_facing = 0;

    PhotoView(const Model& model, const Eigen::VectorXd& shape, const OrthoCamera& camera, const Image& photo, const PhotoVisibility& v)
        : projected(project_vertices(shape, camera)),
          raster(rasterize_projected(projected, model.faces, photo.width, photo.height, /*depth_only=*/true)),
          facing(apathy::facing(shape, model.faces, camera)),
          takes_photo(static_cast<size_t>(model.vertex_count()), 1),
          tolerance(static_cast<float>(v.depth_tolerance_mm * camera.scale)),
          min_facing(static_cast<float>(std::sin(v.grazing_degrees * M_PI / 180))) {
        if (v.face_only && !model.parts.empty())
            for (size_t i = 0; i < takes_photo.size(); ++i)
                takes_photo[i] = model.parts.names[static_cast<size_t>(model.parts.of_vertex[i])] != "head";
    }

    // A point at (x, y) with depth d is seen unless a surface lies in front of it at all four
    // pixel centres around it: one pixel's front alone would hide points on every silhouette,
    // where the neighbouring pixel already shows the nearer side.
    bool unoccluded(float x, float y, float depth) const {
        if (!(x >= -0.5f && y >= -0.5f && x <= raster.width - 0.5f && y <= raster.height - 0.5f)) return false;
        const int x0 = std::clamp(static_cast<int>(x), 0, raster.width - 1), y0 = std::clamp(static_cast<int>(y), 0, raster.height - 1);
        const int x1 = std::min(x0 + 1, raster.width - 1), y1 = std::min(y0 + 1, raster.height - 1);
        float front = std::numeric_limits<float>::infinity();
        for (int py : {y0, y1})
            for (int px : {x0, x1})
                front =
                    std::min(front, raster.depth[static_cast<size_t>(py) * static_cast<size_t>(raster.width) + static_cast<size_t>(px)]);
        return depth >= front - tolerance;
    }
    bool vertex_seen(Eigen::Index v) const {
        return takes_photo[static_cast<size_t>(v)] && facing[static_cast<size_t>(v)] >= min_facing &&
               unoccluded(projected(0, v), projected(1, v), projected(2, v));
    }
};

// Each vertex's material colour, scaled per channel so that the model's skin matches the skin
// the photo shows (a dim photo's teeth are dim too).
Eigen::Matrix3Xf material_colours(const Model& model, const Image& photo, const PhotoView& view) {
    const Eigen::Index n = model.vertex_count();
    Eigen::Matrix3Xf colours(3, n);
    std::vector<Eigen::Vector3f> by_part;
    for (const std::string& name : model.parts.names) {
        const Material m = material_of_part(name);
        by_part.emplace_back(m.red, m.green, m.blue);
    }
    const Material skin_material = material_of_part("skin");
    const Eigen::Vector3f skin(skin_material.red, skin_material.green, skin_material.blue);
    Eigen::Vector3f seen_skin = Eigen::Vector3f::Zero();
    int seen = 0;
    for (Eigen::Index v = 0; v < n; ++v) {
        const bool has_part = !model.parts.empty();
        const int part = has_part ? model.parts.of_vertex[static_cast<size_t>(v)] : -1;
        colours.col(v) = has_part ? by_part[static_cast<size_t>(part)] : skin;
        const bool is_skin = !has_part || model.parts.names[static_cast<size_t>(part)] == "skin";
        if (is_skin && view.vertex_seen(v)) seen_skin += sample(photo, view.projected(0, v), view.projected(1, v)), ++seen;
    }
    if (seen > 0) {
        const Eigen::Vector3f exposure = (seen_skin / static_cast<float>(seen)).cwiseQuotient(skin).cwiseMax(0.3f).cwiseMin(3.0f);
        colours = (exposure.asDiagonal() * colours).cwiseMin(1.0f);
    }
    return colours;
}

// Texels no triangle wrote take their written neighbours' mean, twice: no dark seams where
// bilinear filtering reaches across a chart's border. In place (each pass gathers its new texels,
// then writes them): copies of the atlas would cost more in fresh pages than the work itself.
void dilate(Image& atlas, std::vector<char>& written) {
    struct Texel {
        size_t index;
        uint8_t rgb[3];
    };
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<std::vector<Texel>> found(static_cast<size_t>(omp_get_max_threads()));
#pragma omp parallel for schedule(static)
        for (int y = 0; y < atlas.height; ++y)
            for (int x = 0; x < atlas.width; ++x) {
                const size_t i = static_cast<size_t>(y) * static_cast<size_t>(atlas.width) + static_cast<size_t>(x);
                if (written[i]) continue;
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

// +0.5 and truncation round the clamped, non-negative value to nearest (what the baselines hold).
uint8_t to_byte(float v) {
    return static_cast<uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);  // NOLINT(bugprone-incorrect-roundings)
}

// The atlas's charts: each triangle's UV tile (the floor of its centre's u), the eyes moved to a
// tile of their own after the others.
void paint_atlas(const Model& model, const PhotoView& view, const Image& photo, const Eigen::Matrix3Xf& materials, int tile_pixels,
                 FaceTexture& out) {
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
                const bool seen = takes_photo && face_facing >= view.min_facing && view.unoccluded(p.x(), p.y(), p.z());
                const Eigen::Vector3f colour =
                    seen ? sample(photo, p.x(), p.y())
                         : Eigen::Vector3f(w[0] * materials.col(f[0]) + w[1] * materials.col(f[1]) + w[2] * materials.col(f[2]));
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

void check_inputs(const Model& model, const Eigen::VectorXd& shape, const Image& photo, const char* what) {
    if (shape.size() != 3 * static_cast<Eigen::Index>(model.vertex_count()))
        throw Error(std::string(what) + ": shape does not match the model");
    if (photo.width <= 0 || photo.height <= 0) throw InputError(std::string(what) + ": the photo is empty");
    if (model.faces.cols() == 0) throw InputError(std::string(what) + ": the model has no triangles (a point set)");
}

}  // namespace

Raster rasterize(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const OrthoCamera& camera, int width, int height) {
    return rasterize_projected(project_vertices(shape, camera), faces, width, height);
}

int FaceTexture::seen_count() const { return static_cast<int>(std::count(seen.begin(), seen.end(), 1)); }

FaceTexture extract_texture(const Model& model, const Eigen::VectorXd& shape, const OrthoCamera& camera, const Image& photo,
                            int tile_pixels, const PhotoVisibility& visibility) {
    check_inputs(model, shape, photo, "texture");
    const PhotoView view(model, shape, camera, photo, visibility);
    const Eigen::Matrix3Xf materials = material_colours(model, photo, view);
    FaceTexture out;
    const Eigen::Index n = model.vertex_count();
    out.vertex_colours.resize(3, n);
    out.seen.assign(static_cast<size_t>(n), 0);
    for (Eigen::Index v = 0; v < n; ++v) {
        out.seen[static_cast<size_t>(v)] = view.vertex_seen(v);
        out.vertex_colours.col(v) = out.seen[static_cast<size_t>(v)] ? sample(photo, view.projected(0, v), view.projected(1, v))
                                                                     : Eigen::Vector3f(materials.col(v));
    }
    if (!model.texture.empty() && tile_pixels > 0) paint_atlas(model, view, photo, materials, tile_pixels, out);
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

PhotoRender render_with_photo(const Model& model, const Eigen::VectorXd& fitted, const Eigen::VectorXd& edited, const OrthoCamera& camera,
                              const Image& photo, const PhotoEditOptions& options) {
    check_inputs(model, fitted, photo, "photo edit");
    check_inputs(model, edited, photo, "photo edit");
    const PhotoView source(model, fitted, camera, photo, options.visibility);
    const Eigen::Matrix3Xf materials = material_colours(model, photo, source);
    const Eigen::Index n = model.vertex_count();
    // Per vertex: its material shaded for the edited pose, and how far it moved.
    std::vector<float> moved(static_cast<size_t>(n));
    const std::vector<float> edited_facing = facing(edited, model.faces, camera);
    Eigen::Matrix3Xf shaded(3, n);
    for (Eigen::Index v = 0; v < n; ++v) {
        moved[static_cast<size_t>(v)] = static_cast<float>(
            std::min(1.0, (edited.segment<3>(3 * v) - fitted.segment<3>(3 * v)).norm() / std::max(options.moved_mm, 1e-9)));
        shaded.col(v) = materials.col(v) * (0.35f + 0.65f * edited_facing[static_cast<size_t>(v)]);
    }
    const Raster target = rasterize(edited, model.faces, camera, photo.width, photo.height);
    PhotoRender out;
    out.image = photo;
    out.moved.assign(static_cast<size_t>(photo.width) * static_cast<size_t>(photo.height), 0.0f);
    for (size_t i = 0; i < target.triangle.size(); ++i) {
        const int t = target.triangle[i];
        if (t < 0) {
            out.image.rgba[4 * i + 3] = 0;
            continue;
        }
        const Eigen::Vector3f& w = target.weights[i];
        const Eigen::Vector3i f = model.faces.col(t);
        // The same surface point at the fitted pose: where the photo showed it (the projective
        // texture coordinate), and whether it was in front there, tested at that very point.
        const Eigen::Vector3f from =
            w[0] * source.projected.col(f[0]) + w[1] * source.projected.col(f[1]) + w[2] * source.projected.col(f[2]);
        const bool seen = source.takes_photo[static_cast<size_t>(f[0])] && source.unoccluded(from.x(), from.y(), from.z());
        const Eigen::Vector3f colour = seen ? sample(photo, from.x(), from.y())
                                            : Eigen::Vector3f(w[0] * shaded.col(f[0]) + w[1] * shaded.col(f[1]) + w[2] * shaded.col(f[2]));
        for (int c = 0; c < 3; ++c) out.image.rgba[4 * i + static_cast<size_t>(c)] = to_byte(colour[c]);
        out.image.rgba[4 * i + 3] = 255;
        out.moved[i] =
            w[0] * moved[static_cast<size_t>(f[0])] + w[1] * moved[static_cast<size_t>(f[1])] + w[2] * moved[static_cast<size_t>(f[2])];
    }
    return out;
}

Image edit_photo(const Model& model, const Eigen::VectorXd& fitted, const Eigen::VectorXd& edited, const OrthoCamera& camera,
                 const Image& photo, const PhotoEditOptions& options) {
    const PhotoRender render = render_with_photo(model, fitted, edited, camera, photo, options);
    // The blend mask: how much the face moved, feathered by two box blurs (separable), and zero
    // where the edited face does not cover.
    const int W = photo.width, H = photo.height, r = std::max(0, options.feather_pixels);
    std::vector<float> mask = render.moved, tmp(mask.size());
    for (int pass = 0; pass < 2 && r > 0; ++pass) {
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                float sum = 0;
                for (int k = -r; k <= r; ++k) sum += mask[static_cast<size_t>(y) * W + static_cast<size_t>(std::clamp(x + k, 0, W - 1))];
                tmp[static_cast<size_t>(y) * W + static_cast<size_t>(x)] = sum / static_cast<float>(2 * r + 1);
            }
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                float sum = 0;
                for (int k = -r; k <= r; ++k) sum += tmp[static_cast<size_t>(std::clamp(y + k, 0, H - 1)) * W + static_cast<size_t>(x)];
                mask[static_cast<size_t>(y) * W + static_cast<size_t>(x)] = sum / static_cast<float>(2 * r + 1);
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

}  // namespace apathy
