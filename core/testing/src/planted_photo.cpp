#include "apathy/planted_photo.hpp"

#include "apathy/morph.hpp"
#include "apathy/photo_texture.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace apathy {

namespace {

uint8_t* pixel(Image& image, int x, int y) { return &image.rgba[(static_cast<size_t>(y) * image.width + static_cast<size_t>(x)) * 4]; }

}  // namespace

Image planted_photo(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, int width, int height) {
    Image photo{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height * 4, 255)};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            uint8_t* p = pixel(photo, x, y);
            p[0] = 90, p[1] = 110, p[2] = 90;
        }
    const std::map<std::string, Eigen::Vector3f> colours = {
        {"skin", {225, 180, 150}},  {"head", {225, 180, 150}},      {"lips", {190, 105, 100}},   {"mouth", {80, 30, 30}},
        {"teeth", {235, 230, 210}}, {"gums", {180, 90, 95}},        {"sclera", {235, 235, 230}}, {"iris", {90, 70, 50}},
        {"pupil", {10, 10, 10}},    {"eye_socket", {160, 100, 95}}, {"other", {150, 120, 110}}};
    Eigen::VectorXf normals;
    compute_vertex_normals(shape, model.faces, normals);
    const Raster raster = rasterize(shape, model.faces, camera, width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const int t = raster.at(x, y);
            if (t < 0) continue;
            const int v = model.faces(0, t);
            const Eigen::Vector3f n = camera.rotation.cast<float>() * normals.segment<3>(3 * v);
            const float shade = 0.45f + 0.55f * std::abs(n.z());
            const Eigen::Vector3f& c = colours.at(model.parts.names[static_cast<size_t>(model.parts.of_vertex[static_cast<size_t>(v)])]);
            const int grain = static_cast<int>((static_cast<unsigned>(x) * 2654435761u ^ static_cast<unsigned>(y) * 40503u) % 7) - 3;
            uint8_t* p = pixel(photo, x, y);
            for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(std::clamp(static_cast<int>(c[k] * shade) + grain, 0, 255));
        }
    return photo;
}

namespace {

Eigen::Vector2d landmark(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, int k) {
    return camera.project(shape.segment<3>(3 * model.landmarks.at("ibug68")[static_cast<size_t>(k)]));
}

}  // namespace

std::vector<char> draw_marks(Image& photo, const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, bool brim) {
    std::vector<char> mark(static_cast<size_t>(photo.width) * photo.height, 0);
    auto paint = [&](int x, int y, const Eigen::Vector3i& c) {
        if (x < 0 || y < 0 || x >= photo.width || y >= photo.height) return;
        uint8_t* p = pixel(photo, x, y);
        for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(c[k]);
        mark[static_cast<size_t>(y) * photo.width + x] = 1;
    };
    Eigen::Vector2d eye = Eigen::Vector2d::Zero();
    for (int k = 36; k <= 41; ++k) eye += landmark(model, shape, camera, k) / 6;
    const double eye_width = (landmark(model, shape, camera, 39) - landmark(model, shape, camera, 36)).norm();
    const double ring = 1.3 * eye_width;
    for (int y = 0; y < photo.height; ++y)
        for (int x = 0; x < photo.width; ++x) {
            const double d = (Eigen::Vector2d(x, y) - eye).norm();
            if (std::abs(d - ring) <= 1.5) paint(x, y, {230, 20, 30});
        }
    const double brow = std::min(landmark(model, shape, camera, 19).y(), landmark(model, shape, camera, 24).y());
    const double top = brow - 2.2 * eye_width, bottom = brow - 1.3 * eye_width;
    const double left = landmark(model, shape, camera, 0).x(), right = landmark(model, shape, camera, 16).x();
    for (int y = static_cast<int>(top); brim && y <= static_cast<int>(bottom); ++y)
        for (int x = static_cast<int>(left); x <= static_cast<int>(right); ++x) paint(x, y, {60, 40, 30});
    // A ring drawn tight round the right eye as a paint program draws it: two pixels wide, its
    // edges blended into the photo; it lies within the zone kept for the eye's own colours.
    Eigen::Vector2d right_eye = Eigen::Vector2d::Zero();
    for (int k = 42; k <= 47; ++k) right_eye += landmark(model, shape, camera, k) / 6;
    const double tight = 0.6 * (landmark(model, shape, camera, 45) - landmark(model, shape, camera, 42)).norm();
    draw_soft_ring(photo, mark, right_eye, tight, {40, 170, 70});
    const Eigen::Vector2d a = landmark(model, shape, camera, 13), b = landmark(model, shape, camera, 35);
    for (double s = 0.15; s <= 0.75; s += 0.002) {
        const Eigen::Vector2d p = a + s * (b - a);
        for (int dy = -1; dy <= 1; ++dy)
            paint(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())) + dy, {30, 40, 160});
    }
    return mark;
}

void draw_soft_ring(Image& photo, std::vector<char>& mark, const Eigen::Vector2d& centre, double radius, const Eigen::Vector3i& colour) {
    constexpr double kCore = 1, kEdge = 1.6;  // full colour within kCore of the radius, blended out to kEdge
    const int x0 = std::max(0, static_cast<int>(std::floor(centre.x() - radius - kEdge))),
              x1 = std::min(photo.width - 1, static_cast<int>(std::ceil(centre.x() + radius + kEdge)));
    const int y0 = std::max(0, static_cast<int>(std::floor(centre.y() - radius - kEdge))),
              y1 = std::min(photo.height - 1, static_cast<int>(std::ceil(centre.y() + radius + kEdge)));
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const double off = std::abs((Eigen::Vector2d(x, y) - centre).norm() - radius);
            if (off > kEdge) continue;
            const double ink = off <= kCore ? 1.0 : (kEdge - off) / (kEdge - kCore);
            uint8_t* p = pixel(photo, x, y);
            for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>(std::lround(ink * colour[c] + (1 - ink) * p[c]));
            mark[static_cast<size_t>(y) * static_cast<size_t>(photo.width) + static_cast<size_t>(x)] = 1;
        }
}

double mark_iou(const Image& photo, const Image& edited, const std::vector<char>& mark) {
    long same = 0, total = 0;
    for (size_t i = 0; i < mark.size(); ++i) {
        if (!mark[i]) continue;
        ++total;
        same += std::equal(&photo.rgba[4 * i], &photo.rgba[4 * i] + 3, &edited.rgba[4 * i]);
    }
    return total == 0 ? 0.0 : static_cast<double>(same) / static_cast<double>(total);
}

}  // namespace apathy
