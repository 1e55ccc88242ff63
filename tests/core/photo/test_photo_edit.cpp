// The photo edit and the filled texture on planted photos whose answers are known: the built-in
// face rendered through a known camera with plain part colours, marks drawn over it (a ring
// round an eye, a hat's brim, a stroke across the cheek), a head turned so that one cheek is hidden.
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/morph.hpp"
#include "apathy/photo_texture.hpp"
#include "apathy/planted_photo.hpp"
#include "fixtures.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

using namespace apathy;
using apathy::testing::builtin_model;

namespace {

uint8_t* pixel(Image& image, int x, int y) { return &image.rgba[(static_cast<size_t>(y) * image.width + static_cast<size_t>(x)) * 4]; }

long changed_pixels(const Image& a, const Image& b) {
    long n = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4) n += !std::equal(&a.rgba[i], &a.rgba[i] + 3, &b.rgba[i]);
    return n;
}

// A training person at apathy, planted in a photo through a camera of that yaw, pitch and scale.
// (Not bound with auto [...]: clang's lambdas, CAPTURE's too, cannot take a structured binding.)
struct PlantedFace {
    Eigen::VectorXd u2, fitted;
    PhotoCamera camera;
    Image photo;
};
PlantedFace planted_face(const Model& model, int person, double yaw, double pitch, double scale, Eigen::Vector2d centre, int width,
                         int height) {
    PlantedFace p;
    p.u2 = model.person_coefficients(person);
    p.fitted = model.synthesize(p.u2, model.apathy_coefficients());
    p.camera = PhotoCamera::from_angles(yaw, pitch, 0, scale, std::move(centre));
    p.photo = planted_photo(model, p.fitted, p.camera, width, height);
    return p;
}

}  // namespace

TEST_CASE("photo edit: marks drawn over a planted face keep every pixel, the face moves, and the edit has no holes") {
    const Model& model = builtin_model();
    PlantedFace planted = planted_face(model, 7, 10, 0, 2.2, {256, 300}, 512, 600);
    const Eigen::VectorXd &u2 = planted.u2, &fitted = planted.fitted;
    const PhotoCamera& camera = planted.camera;
    Image& photo = planted.photo;
    const std::vector<char> mark = draw_marks(photo, model, fitted, camera);
    // The marks lying on the face's skin are what find_occluders must find.
    const Raster raster = rasterize(fitted, model.faces, camera, photo.width, photo.height);
    const std::vector<char> occluders = find_occluders(model, fitted, camera, photo);
    long on_skin = 0, found = 0;
    for (size_t i = 0; i < mark.size(); ++i) {
        const int t = raster.triangle[i];
        if (!mark[i] || t < 0 ||
            model.parts.names[static_cast<size_t>(model.parts.of_vertex[static_cast<size_t>(model.faces(0, t))])] != "skin")
            continue;
        ++on_skin;
        found += occluders[i] != 0;
    }
    MESSAGE(found << " of the " << on_skin << " mark pixels on the skin found as occluders");
    CHECK(on_skin > 500);
    CHECK(found >= 0.95 * static_cast<double>(on_skin));
    const PhotoEditor editor(model, fitted, camera, photo);
    for (const std::string emotion : {"surprise", "happiness", "sadness"}) {
        CAPTURE(emotion);
        const Eigen::VectorXd edited = model.synthesize(u2, model.emotion_coefficients(emotion, 4));
        const Image out = editor.edit(edited);
        const double iou = mark_iou(photo, out, mark);
        const double specks = speckle_fraction(photo, out, mouth_pixels(model, edited, camera, photo.width, photo.height));
        const long changed = changed_pixels(photo, out);
        // Every pixel found in front of the face's skin is exactly where it was; of all the marks'
        // pixels (some cross the brows and an eye's corner, which move) nearly all.
        long found_moved = 0;
        for (size_t i = 0; i < occluders.size(); ++i)
            found_moved += occluders[i] == kInFrontOfFace && !std::equal(&photo.rgba[4 * i], &photo.rgba[4 * i] + 3, &out.rgba[4 * i]);
        MESSAGE(emotion << " 4: marks in place " << iou << ", " << found_moved << " occluder pixels moved, " << changed
                        << " pixels changed, specks " << 100 * specks << "%");
        CHECK(found_moved == 0);
        CHECK(iou >= 0.97);
        CHECK(changed > 3000);
        CHECK(specks <= 0.001);
        // The editor is the function: the same bytes.
        CHECK(out.rgba == edit_photo(model, fitted, edited, camera, photo).rgba);
    }
    // Without keeping occluders the marks move with the face: the measure can fail.
    PhotoEditOptions bend;
    bend.keep_occluders = false;
    const Image bent = edit_photo(model, fitted, model.synthesize(u2, model.emotion_coefficients("surprise", 4)), camera, photo, bend);
    MESSAGE("occluders not kept: marks in place " << mark_iou(photo, bent, mark));
    CHECK(mark_iou(photo, bent, mark) < 0.93);
    // The round trip is the photo, byte for byte.
    CHECK(editor.edit(fitted).rgba == photo.rgba);
}

// A collar across the jaw's outline: the face moved by a fraction of a pixel reaches pixels of
// the collar beyond its fitted outline, from points the photo showed behind the collar. They
// keep the collar (a filled skin colour there drew a dashed line of skin along the outline).
TEST_CASE("photo edit: an outline moved by a fraction of a pixel over a collar leaves the collar white") {
    const Model& model = builtin_model();
    PlantedFace planted = planted_face(model, 2, 0, 0, 2.2, {256, 300}, 512, 600);
    const Eigen::VectorXd& fitted = planted.fitted;
    const PhotoCamera& camera = planted.camera;
    Image& photo = planted.photo;
    const Raster raster = rasterize(fitted, model.faces, camera, photo.width, photo.height);
    auto covered = [&](int x, int y) { return x >= 0 && y >= 0 && x < photo.width && y < photo.height && raster.at(x, y) >= 0; };
    // The band: within 3 pixels of the outline, on the rows of the jaw (the face's lowest third).
    int top = photo.height, bottom = 0;
    for (int y = 0; y < photo.height; ++y)
        for (int x = 0; x < photo.width; ++x)
            if (covered(x, y)) top = std::min(top, y), bottom = std::max(bottom, y);
    std::vector<char> band(static_cast<size_t>(photo.width) * static_cast<size_t>(photo.height), 0);
    for (int y = bottom - (bottom - top) / 3; y < bottom; ++y)
        for (int x = 0; x < photo.width; ++x) {
            bool edge = false;
            for (int d = -3; d <= 3 && !edge; ++d) edge = covered(x + d, y) != covered(x, y);
            if (!edge) continue;
            band[static_cast<size_t>(y) * static_cast<size_t>(photo.width) + static_cast<size_t>(x)] = 1;
            std::fill_n(pixel(photo, x, y), 3, 250);
        }
    const PhotoEditor editor(model, fitted, camera, photo);
    for (const double shift_px : {0.3, -0.3, 0.6}) {
        CAPTURE(shift_px);
        // Every vertex a fraction of a pixel along the photo's x axis.
        const Eigen::Vector3d step = camera.rotation.row(0).transpose() * (shift_px / camera.scale);
        Eigen::VectorXd edited = fitted;
        for (Eigen::Index v = 0; v < model.vertex_count(); ++v) edited.segment<3>(3 * v) += step;
        const Image out = editor.edit(edited);
        long outside = 0, darkened = 0;
        for (int y = 0; y < photo.height; ++y)
            for (int x = 0; x < photo.width; ++x) {
                const size_t i = static_cast<size_t>(y) * static_cast<size_t>(photo.width) + static_cast<size_t>(x);
                if (!band[i] || covered(x, y)) continue;
                ++outside;
                const uint8_t* p = &out.rgba[4 * i];
                darkened += *std::min_element(p, p + 3) < 230;
            }
        MESSAGE("shift " << shift_px << " px: " << darkened << " of the collar's " << outside << " pixels beyond the outline darkened");
        CHECK(outside > 100);
        CHECK(darkened == 0);
    }
}

namespace {

std::string part_at(const Model& model, const Raster& raster, size_t i) {
    const int t = raster.triangle[i];
    return t < 0 ? "" : model.parts.names[static_cast<size_t>(model.parts.of_vertex[static_cast<size_t>(model.faces(0, t))])];
}

Eigen::Vector2d ibug_point(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, int k) {
    return camera.project(shape.segment<3>(3 * model.landmarks.at("ibug68")[static_cast<size_t>(k)]));
}

// A training person at apathy facing the camera in a 512 x 600 photo, and where its parts lie.
struct FrontFace : PlantedFace {
    Raster raster;
    Eigen::Vector2d point(const Model& model, int k) const { return ibug_point(model, fitted, camera, k); }
};
FrontFace front_face(const Model& model, int person) {
    FrontFace face;
    static_cast<PlantedFace&>(face) = planted_face(model, person, 0, 0, 2.2, {256, 300}, 512, 600);
    face.raster = rasterize(face.fitted, model.faces, face.camera, face.photo.width, face.photo.height);
    return face;
}

// Paints a line `thickness` pixels thick from a to b, marking its pixels.
void paint_line(Image& photo, std::vector<char>& mark, Eigen::Vector2d a, Eigen::Vector2d b, int thickness, const Eigen::Vector3i& colour) {
    const int steps = static_cast<int>(std::ceil(4 * (b - a).norm()));
    for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
        for (int dy = -thickness / 2; dy <= thickness / 2; ++dy) {
            const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y())) + dy;
            if (x < 0 || y < 0 || x >= photo.width || y >= photo.height) continue;
            for (int c = 0; c < 3; ++c) pixel(photo, x, y)[c] = static_cast<uint8_t>(colour[c]);
            mark[static_cast<size_t>(y) * static_cast<size_t>(photo.width) + static_cast<size_t>(x)] = 1;
        }
    }
}

// Gives the marked pixels the planted photo's grain (planted_photo.cpp), so that what they stand
// for is photographed (hair, a hat), not painted: paint is one exact colour, and is an occluder
// whatever its colour.
void add_grain(Image& photo, const std::vector<char>& mark) {
    for (size_t i = 0; i < mark.size(); ++i) {
        if (!mark[i]) continue;
        const auto x = static_cast<unsigned>(i % static_cast<size_t>(photo.width)),
                   y = static_cast<unsigned>(i / static_cast<size_t>(photo.width));
        const int grain = static_cast<int>((x * 2654435761u ^ y * 40503u) % 7) - 3;
        for (int c = 0; c < 3; ++c)
            photo.rgba[4 * i + static_cast<size_t>(c)] =
                static_cast<uint8_t>(std::clamp(photo.rgba[4 * i + static_cast<size_t>(c)] + grain, 0, 255));
    }
}

}  // namespace

// A dark red line across the face through the nose's zone and one along the brows: the face's
// features are neither skin nor occluders, but a line found on the skin that runs on into them in
// a colour no skin has is an occluder all the way; lips as red as the line, touching nothing
// found, stay the face's and move, and so does a fold's warm shadow; small dark blue patches are
// found.
TEST_CASE(
    "occluders: a drawn line that runs on through the nose's and the brows' zones is found all the way, red lips and a fold are not") {
    const Model& model = builtin_model();
    FrontFace planted = front_face(model, 3);
    Image& photo = planted.photo;
    const Raster& raster = planted.raster;
    for (size_t i = 0; i < raster.triangle.size(); ++i)
        if (part_at(model, raster, i) == "lips") std::copy_n(std::array<uint8_t, 3>{200, 30, 50}.begin(), 3, &photo.rgba[4 * i]);
    std::vector<char> mark(raster.triangle.size(), 0);
    auto point = [&](int k) { return planted.point(model, k); };
    const Eigen::Vector3i dark_red(170, 10, 20);                               // luminance 0.26: darker than half the skin's
    paint_line(photo, mark, point(2), 2 * point(30) - point(2), 3, dark_red);  // through the nose's tip
    const double brow_y = (point(19).y() + point(24).y()) / 2;
    paint_line(photo, mark, {point(17).x() - 10, brow_y}, {point(26).x() + 10, brow_y}, 3, dark_red);
    // A smile fold's shadow on the right cheek, warmer than the lit skin (as shadows on skin are)
    // and under half its brightness: the face's own.
    std::vector<char> fold(mark.size(), 0);
    const Eigen::Vector2d outward(0.25 * (point(54) - point(48)).norm(), 0);
    paint_line(photo, fold, point(35) + outward, point(54) + outward, 3, {92, 38, 18});
    // Small patches of a dark blue suit over the jaw, under a 500th of the skin each: cooler than
    // any skin, so found however dark (a collar's bits must not be painted onto the neck).
    std::vector<char> suit(mark.size(), 0);
    for (const int k : {4, 6, 10, 12})
        for (int dy = -2; dy <= 2; ++dy) {
            const Eigen::Vector2d p = point(k) + (point(33) - point(k)) * 0.15 + Eigen::Vector2d(0, dy);
            paint_line(photo, suit, p - Eigen::Vector2d(2, 0), p + Eigen::Vector2d(2, 0), 1, {30, 30, 55});
        }
    const std::vector<char> occluders = find_occluders(model, planted.fitted, planted.camera, photo);
    long suit_pixels = 0, suit_found = 0;
    for (size_t i = 0; i < suit.size(); ++i)
        if (suit[i] && part_at(model, raster, i) == "skin") ++suit_pixels, suit_found += occluders[i] != 0;
    MESSAGE(suit_found << " of the suit patches' " << suit_pixels << " pixels found");
    CHECK(suit_pixels >= 80);
    CHECK(suit_found == suit_pixels);
    long fold_pixels = 0, fold_found = 0;
    for (size_t i = 0; i < fold.size(); ++i)
        if (fold[i] && !mark[i] && raster.triangle[i] >= 0) ++fold_pixels, fold_found += occluders[i] != 0;
    MESSAGE(fold_found << " of the fold's " << fold_pixels << " pixels found");
    CHECK(fold_pixels > 50);
    CHECK(fold_found == 0);
    long on_face = 0, found = 0, lips = 0, lips_found = 0;
    for (size_t i = 0; i < mark.size(); ++i) {
        if (raster.triangle[i] < 0) continue;
        if (mark[i]) ++on_face, found += occluders[i] != 0;
        if (!mark[i] && part_at(model, raster, i) == "lips") ++lips, lips_found += occluders[i] != 0;
    }
    MESSAGE(found << " of the lines' " << on_face << " pixels on the face found; " << lips_found << " of " << lips << " lip pixels");
    CHECK(on_face > 400);
    CHECK(found == on_face);
    CHECK(lips > 500);
    CHECK(lips_found == 0);
    const Eigen::VectorXd surprised = model.synthesize(planted.u2, model.emotion_coefficients("surprise", 4));
    const Image out = PhotoEditor(model, planted.fitted, planted.camera, photo).edit(surprised);
    long lips_moved = 0;
    for (size_t i = 0; i < mark.size(); ++i)
        lips_moved += part_at(model, raster, i) == "lips" && !std::equal(&photo.rgba[4 * i], &photo.rgba[4 * i] + 3, &out.rgba[4 * i]);
    MESSAGE("surprise 4: lines in place " << mark_iou(photo, out, mark) << ", " << lips_moved << " lip pixels changed");
    CHECK(mark_iou(photo, out, mark) == 1.0);
    CHECK(lips_moved > lips / 4);
}

// A hat's brim in the skin's own hue, at 0.4 of a darker skin's brightness: above the eyes (where
// hats and hair are) anything under half the skin's brightness is in front of the face; below
// them a shadow that dark would be the face's own.
TEST_CASE("occluders: a dark brim in the skin's hue over the forehead of a darker face stays where it was") {
    const Model& model = builtin_model();
    FrontFace planted = front_face(model, 5);
    Image& photo = planted.photo;
    const Raster& raster = planted.raster;
    for (size_t i = 0; i < raster.triangle.size(); ++i)
        if (raster.triangle[i] >= 0)
            for (int c = 0; c < 3; ++c)
                photo.rgba[4 * i + static_cast<size_t>(c)] = static_cast<uint8_t>(photo.rgba[4 * i + static_cast<size_t>(c)] * 0.55);
    std::vector<char> mark(raster.triangle.size(), 0);
    auto point = [&](int k) { return planted.point(model, k); };
    const double eye_width = (point(39) - point(36)).norm(), brow = std::min(point(19).y(), point(24).y());
    const Eigen::Vector3i brim(45, 36, 30);  // the planted skin's hue (warmth 0.135) at a fifth of its brightness
    for (double y = brow - 2.2 * eye_width; y <= brow - 1.3 * eye_width; y += 1)
        paint_line(photo, mark, {point(0).x(), y}, {point(16).x(), y}, 1, brim);
    add_grain(photo, mark);  // a photographed brim: only its darkness tells it from the skin
    const std::vector<char> occluders = find_occluders(model, planted.fitted, planted.camera, photo);
    long on_skin = 0, found = 0;
    std::vector<char> on_skin_mark(mark.size(), 0);
    for (size_t i = 0; i < mark.size(); ++i)
        if (mark[i] && part_at(model, raster, i) == "skin") ++on_skin, found += occluders[i] != 0, on_skin_mark[i] = 1;
    MESSAGE(found << " of the brim's " << on_skin << " pixels on the skin found");
    CHECK(on_skin > 1000);
    CHECK(found == on_skin);
    const Image out = PhotoEditor(model, planted.fitted, planted.camera, photo)
                          .edit(model.synthesize(planted.u2, model.emotion_coefficients("surprise", 4)));
    MESSAGE("surprise 4: brim in place " << mark_iou(photo, out, mark) << ", on the skin " << mark_iou(photo, out, on_skin_mark));
    CHECK(mark_iou(photo, out, on_skin_mark) == 1.0);
    CHECK(mark_iou(photo, out, mark) >= 0.999);
}

TEST_CASE("photo edit into an image: a live edit's steps give a fresh edit's bytes in the image's own pixels") {
    const Model& model = builtin_model();
    PlantedFace planted = planted_face(model, 4, -15, 5, 2.0, {240, 280}, 480, 560);
    const Eigen::VectorXd &u2 = planted.u2, &fitted = planted.fitted;
    const PhotoCamera& camera = planted.camera;
    Image& photo = planted.photo;
    draw_marks(photo, model, fitted, camera);
    const PhotoEditor editor(model, fitted, camera, photo);
    // A drag: surprise rising, then happiness, then back to the fitted face, into one image; each
    // step is what an editor made afresh gives (its buffers were another edit's), and the image
    // keeps its pixels' memory.
    Image live;
    const uint8_t* pixels = nullptr;
    const std::vector<std::pair<std::string, double>> drag = {
        {"surprise", 1}, {"surprise", 2.5}, {"surprise", 4}, {"happiness", 4}, {"happiness", 2}};
    for (const auto& step : drag) {
        // Named, not bound (clang's CAPTURE cannot take a structured binding).
        const std::string& emotion = step.first;
        const double strength = step.second;
        CAPTURE(emotion);
        CAPTURE(strength);
        const Eigen::VectorXd edited = model.synthesize(u2, model.emotion_coefficients(emotion, strength));
        editor.edit(edited, live);
        CHECK(live.width == photo.width);
        CHECK(live.height == photo.height);
        CHECK(live.rgba == PhotoEditor(model, fitted, camera, photo).edit(edited).rgba);
        CHECK(changed_pixels(photo, live) > 1000);
        if (pixels) CHECK(live.rgba.data() == pixels);
        pixels = live.rgba.data();
    }
    editor.edit(fitted, live);
    CHECK(live.rgba == photo.rgba);
    // A shape of another model is refused and leaves the image as it was.
    const Image before = live;
    CHECK_THROWS_AS(editor.edit(Eigen::VectorXd::Zero(30), live), Error);
    CHECK(live.rgba == before.rgba);
}

TEST_CASE("texture of a turned head: the hidden cheek from its mirror, the rest filled from the seen skin, never a dark default") {
    const Model& model = builtin_model();
    const Eigen::VectorXd shape = model.synthesize(model.person_coefficients(3), model.apathy_coefficients());
    const PhotoCamera camera = PhotoCamera::from_angles(40, 0, 0, 2.0, {256, 280});
    const Image photo = planted_photo(model, shape, camera, 512, 560);
    const FaceTexture texture = extract_texture(model, shape, camera, photo, 0);
    REQUIRE(texture.source.size() == static_cast<size_t>(model.vertex_count()));
    std::map<TextureSource, int> count;
    for (TextureSource s : texture.source) ++count[s];
    MESSAGE("photo " << count[TextureSource::photo] << ", mirror " << count[TextureSource::mirror] << ", fill "
                     << count[TextureSource::fill] << ", material " << count[TextureSource::material]);
    CHECK(count[TextureSource::mirror] > 300);
    CHECK(count[TextureSource::fill] > 300);
    auto part = [&](Eigen::Index v) { return model.parts.names[static_cast<size_t>(model.parts.of_vertex[static_cast<size_t>(v)])]; };
    // The seen skin's range of colours: every mirrored or filled skin, scalp and neck vertex lies in it.
    Eigen::Vector3f lowest = Eigen::Vector3f::Constant(1), highest = Eigen::Vector3f::Zero();
    for (Eigen::Index v = 0; v < model.vertex_count(); ++v)
        if (texture.source[static_cast<size_t>(v)] == TextureSource::photo && part(v) == "skin")
            lowest = lowest.cwiseMin(texture.vertex_colours.col(v)), highest = highest.cwiseMax(texture.vertex_colours.col(v));
    int outside = 0, checked = 0;
    for (Eigen::Index v = 0; v < model.vertex_count(); ++v) {
        const TextureSource s = texture.source[static_cast<size_t>(v)];
        if ((s != TextureSource::mirror && s != TextureSource::fill) || (part(v) != "skin" && part(v) != "head")) continue;
        ++checked;
        const Eigen::Vector3f c = texture.vertex_colours.col(v);
        outside += (c.array() < lowest.array() - 1e-4f).any() || (c.array() > highest.array() + 1e-4f).any();
    }
    MESSAGE(checked << " skin, scalp and neck vertices mirrored or filled; " << outside << " outside the seen skin's colours");
    CHECK(checked > 3000);
    CHECK(outside == 0);
    // A mirrored vertex has the colour of the seen vertex nearest its reflection (the midline of
    // the mean face is the plane x = its median x).
    const Eigen::VectorXd& mean = model.hosvd().mean_shape;
    std::vector<double> xs;
    for (Eigen::Index v = 0; v < model.vertex_count(); ++v) xs.push_back(mean[3 * v]);
    std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(xs.size() / 2), xs.end());
    const double mid = xs[xs.size() / 2];
    int mirrored = 0, matching = 0;
    for (Eigen::Index v = 0; v < model.vertex_count() && mirrored < 200; v += 7) {
        if (texture.source[static_cast<size_t>(v)] != TextureSource::mirror) continue;
        Eigen::Vector3d r = mean.segment<3>(3 * v);
        r.x() = 2 * mid - r.x();
        double best = 1e30;
        Eigen::Index nearest = -1;
        for (Eigen::Index u = 0; u < model.vertex_count(); ++u) {
            const double d = (mean.segment<3>(3 * u) - r).squaredNorm();
            if (d < best && part(u) == part(v)) best = d, nearest = u;
        }
        ++mirrored;
        matching += nearest >= 0 && (texture.vertex_colours.col(v) - texture.vertex_colours.col(nearest)).norm() < 1e-6f;
    }
    MESSAGE(matching << " of " << mirrored << " mirrored vertices sampled have their reflection's colour");
    CHECK(mirrored > 50);
    CHECK(matching >= 0.9 * mirrored);
}

TEST_CASE("speckle_fraction: isolated dark and bright pixels among the changed ones, the photo's own edges not") {
    Image photo{60, 40, std::vector<uint8_t>(60 * 40 * 4, 255)};
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 60; ++x) {
            uint8_t* p = pixel(photo, x, y);
            const uint8_t v = x < 30 ? 60 : 200;  // a hard edge of the photo's own at x = 30
            p[0] = p[1] = p[2] = v;
        }
    Image edited = photo;
    for (int y = 10; y < 30; ++y)
        for (int x = 20; x < 40; ++x) pixel(edited, x, y)[1] = static_cast<uint8_t>(pixel(edited, x, y)[1] + 5);  // 400 changed
    for (const auto& [x, y] : std::vector<std::pair<int, int>>{{22, 12}, {26, 20}, {35, 15}, {37, 27}}) {
        uint8_t* p = pixel(edited, x, y);
        p[0] = p[1] = p[2] = x < 30 ? 250 : 5;  // bright specks on the dark side, dark on the bright
    }
    CHECK(speckle_fraction(photo, edited) == doctest::Approx(4.0 / 400));
    std::vector<char> ignored(60 * 40, 0);
    ignored[static_cast<size_t>(12) * 60 + 22] = 1;
    CHECK(speckle_fraction(photo, edited, ignored) == doctest::Approx(3.0 / 399));
    CHECK(speckle_fraction(photo, photo) == 0.0);
    CHECK_THROWS_AS(speckle_fraction(photo, Image{10, 10, std::vector<uint8_t>(400, 0)}), Error);
}

namespace {

// A black glasses frame: an ellipse round each eye (centre: its six landmarks' mean) and a bridge
// across the nose at the eyes' height, marked in `frame`. Returns the eyes' centres.
template <class Point>
std::array<Eigen::Vector2d, 2> paint_glasses(Image& photo, std::vector<char>& frame, Point&& point, double eye_width) {
    const Eigen::Vector3i black(22, 18, 18);
    std::array<Eigen::Vector2d, 2> centres{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
    for (int e = 0; e < 2; ++e) {
        for (int k = 0; k < 6; ++k) centres[static_cast<size_t>(e)] += point(36 + 6 * e + k) / 6;
        const int steps = 48;
        for (int k = 0; k < steps; ++k) {  // a lens's rim: an ellipse round the eye
            auto rim = [&](int j) -> Eigen::Vector2d {
                const double a = 2 * M_PI * j / steps;
                return centres[static_cast<size_t>(e)] + Eigen::Vector2d(0.8 * eye_width * std::cos(a), 0.45 * eye_width * std::sin(a));
            };
            paint_line(photo, frame, rim(k), rim(k + 1), 2, black);
        }
    }
    const double bridge_y = (centres[0].y() + centres[1].y()) / 2 - 0.2 * eye_width;
    paint_line(photo, frame, {centres[0].x() + 0.78 * eye_width, bridge_y}, {centres[1].x() - 0.78 * eye_width, bridge_y}, 2, black);
    return centres;
}

}  // namespace

// Glasses: a dark frame round both eyes and across the nose's bridge, and brows of dark hair above
// them. The frame is darker than the face's own hair and crosses the bridge from one eye to the
// other, so it is found and stays where it was when the face is edited; the brows (half the skin's
// brightness, wide) and the eyes are the face's and move with it.
TEST_CASE("occluders: a glasses frame round both eyes stays where it was, the brows above it move") {
    const Model& model = builtin_model();
    FrontFace planted = front_face(model, 3);
    Image& photo = planted.photo;
    const Raster& raster = planted.raster;
    auto point = [&](int k) { return planted.point(model, k); };
    const double eye_width = (point(39) - point(36)).norm();
    std::vector<char> brows(raster.triangle.size(), 0), frame(brows.size(), 0);
    const Eigen::Vector3i brow_hair(95, 70, 55);  // about half the planted skin's brightness
    auto paint_brows = [&](Image& image, std::vector<char>& mark) {
        for (int side : {17, 22})
            for (int k = side; k < side + 4; ++k)
                for (double up = 0; up <= 0.25 * eye_width; up += 1)
                    paint_line(image, mark, point(k) - Eigen::Vector2d(0, up), point(k + 1) - Eigen::Vector2d(0, up), 2, brow_hair);
        add_grain(image, mark);
    };
    paint_brows(photo, brows);
    const std::array<Eigen::Vector2d, 2> centres = paint_glasses(photo, frame, point, eye_width);
    for (size_t i = 0; i < frame.size(); ++i) brows[i] = brows[i] && !frame[i];

    const std::vector<char> occluders = find_occluders(model, planted.fitted, planted.camera, photo);
    long frame_pixels = 0, frame_found = 0, brow_pixels = 0, brows_found = 0;
    for (size_t i = 0; i < frame.size(); ++i) {
        if (raster.triangle[i] < 0) continue;
        if (frame[i]) ++frame_pixels, frame_found += occluders[i] != 0;
        if (brows[i]) ++brow_pixels, brows_found += occluders[i] != 0;
    }
    MESSAGE(frame_found << " of the frame's " << frame_pixels << " pixels found; " << brows_found << " of the brows' " << brow_pixels);
    CHECK(frame_pixels > 300);
    CHECK(frame_found == frame_pixels);
    CHECK(brow_pixels > 200);
    CHECK(brows_found <= brow_pixels / 10);  // only where the frame's grown edge meets them

    const Image out = PhotoEditor(model, planted.fitted, planted.camera, photo)
                          .edit(model.synthesize(planted.u2, model.emotion_coefficients("surprise", 4)));
    long brows_changed = 0;
    for (size_t i = 0; i < brows.size(); ++i)
        brows_changed += brows[i] && !std::equal(&photo.rgba[4 * i], &photo.rgba[4 * i] + 3, &out.rgba[4 * i]);
    MESSAGE("surprise 4: frame in place " << mark_iou(photo, out, frame) << ", " << brows_changed << " of the brows' pixels changed");
    CHECK(mark_iou(photo, out, frame) == 1.0);
    CHECK(brows_changed > brow_pixels / 4);

    // The head's texture takes none of the frame's colour: the skin's vertices under it are
    // filled (their mirror partners lie under the other lens), never painted black.
    const FaceTexture texture = extract_texture(model, planted.fitted, planted.camera, photo, 0);
    long under_frame = 0, dark_colours = 0;
    for (int v : model.parts.vertices_of("skin")) {
        const Eigen::Vector2d q = planted.camera.project(planted.fitted.segment<3>(3 * static_cast<Eigen::Index>(v)));
        const long x = std::lround(q.x()), y = std::lround(q.y());
        if (x < 0 || y < 0 || x >= photo.width || y >= photo.height) continue;
        const size_t i = static_cast<size_t>(y) * static_cast<size_t>(photo.width) + static_cast<size_t>(x);
        if (!frame[i]) continue;
        ++under_frame, dark_colours += texture.vertex_colours.col(v).mean() < 0.25f;
    }
    MESSAGE(dark_colours << " of the " << under_frame << " skin vertices under the frame take a dark colour in the texture");
    CHECK(under_frame > 50);
    CHECK(dark_colours == 0);

    // The same face without the frame: nothing near the eyes is taken for one.
    FrontFace bare = front_face(model, 3);
    std::vector<char> bare_brows(brows.size(), 0);
    paint_brows(bare.photo, bare_brows);
    const std::vector<char> bare_occluders = find_occluders(model, bare.fitted, bare.camera, bare.photo);
    long near_eyes_found = 0;
    for (size_t i = 0; i < bare_occluders.size(); ++i) {
        const Eigen::Vector2d p(static_cast<double>(i % static_cast<size_t>(photo.width)),
                                static_cast<double>(i / static_cast<size_t>(photo.width)));
        near_eyes_found += bare_occluders[i] && std::min((p - centres[0]).norm(), (p - centres[1]).norm()) < 1.5 * eye_width;
    }
    MESSAGE("without the frame: " << near_eyes_found << " occluder pixels near the eyes");
    CHECK(near_eyes_found == 0);
}

// A ring drawn tight round an eye, as a user circles it in a paint program (two pixels wide, its
// edges blended into the photo), lies wholly within the zone kept for the eye's own colours. It is
// vivid, which the lids, lashes and their shadows never are, so it stays; the eye inside it opens.
TEST_CASE("occluders: a ring drawn tight round an eye stays where it was, the eye inside it moves") {
    const Model& model = builtin_model();
    FrontFace planted = front_face(model, 4);
    Image& photo = planted.photo;
    auto point = [&](int k) { return planted.point(model, k); };
    Eigen::Vector2d eye = Eigen::Vector2d::Zero();
    for (int k = 36; k <= 41; ++k) eye += point(k) / 6;
    const double eye_width = (point(39) - point(36)).norm(), radius = 0.6 * eye_width;
    const Image before = photo;
    std::vector<char> ring(static_cast<size_t>(photo.width) * static_cast<size_t>(photo.height), 0), inside(ring.size(), 0);
    draw_soft_ring(photo, ring, eye, radius, {220, 30, 40});
    for (int y = 0; y < photo.height; ++y)
        for (int x = 0; x < photo.width; ++x)
            inside[static_cast<size_t>(y) * static_cast<size_t>(photo.width) + static_cast<size_t>(x)] =
                (Eigen::Vector2d(x, y) - eye).norm() < 0.45 * eye_width;
    const std::vector<char> occluders = find_occluders(model, planted.fitted, planted.camera, photo);
    long ring_pixels = 0, ring_found = 0;
    for (size_t i = 0; i < ring.size(); ++i) ring_pixels += ring[i], ring_found += ring[i] && occluders[i];
    const Image out = PhotoEditor(model, planted.fitted, planted.camera, photo)
                          .edit(model.synthesize(planted.u2, model.emotion_coefficients("surprise", 4)));
    long eye_pixels = 0, eye_changed = 0;
    for (size_t i = 0; i < inside.size(); ++i)
        eye_pixels += inside[i], eye_changed += inside[i] && !std::equal(&before.rgba[4 * i], &before.rgba[4 * i] + 3, &out.rgba[4 * i]);
    MESSAGE(ring_found << " of the ring's " << ring_pixels << " pixels found; surprise 4: ring in place " << mark_iou(photo, out, ring)
                       << ", " << eye_changed << " of the eye's " << eye_pixels << " pixels changed");
    CHECK(ring_pixels > 100);
    CHECK(ring_found == ring_pixels);
    CHECK(mark_iou(photo, out, ring) == 1.0);
    CHECK(eye_changed > eye_pixels / 4);
}

// A line drawn one pixel thick (a box's edge across the chin, its blended rows within the skin's
// limits) has only two neighbours of its own colour per pixel; it stays while the jaw drops under it.
TEST_CASE("occluders: a line one pixel thick across the chin stays where it was as the jaw drops") {
    const Model& model = builtin_model();
    FrontFace planted = front_face(model, 6);
    Image& photo = planted.photo;
    auto point = [&](int k) { return planted.point(model, k); };
    const int y = static_cast<int>(std::lround(point(57).y() + 0.75 * (point(8).y() - point(57).y())));  // below the lip's zone
    std::vector<char> line(static_cast<size_t>(photo.width) * static_cast<size_t>(photo.height), 0);
    for (int x = static_cast<int>(point(5).x()); x <= static_cast<int>(point(11).x()); ++x)
        for (int dy = -1; dy <= 1; ++dy) {
            const double ink = dy == 0 ? 1.0 : 0.2;  // the blended rows above and below
            const std::array<int, 3> yellow = {250, 220, 0};
            uint8_t* p = pixel(photo, x, y + dy);
            for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>(std::lround(ink * yellow[c] + (1 - ink) * p[c]));
            line[static_cast<size_t>(y + dy) * static_cast<size_t>(photo.width) + static_cast<size_t>(x)] = 1;
        }
    const std::vector<char> occluders = find_occluders(model, planted.fitted, planted.camera, photo);
    long line_pixels = 0, line_found = 0;
    for (size_t i = 0; i < line.size(); ++i) line_pixels += line[i], line_found += line[i] && occluders[i];
    const Image out = PhotoEditor(model, planted.fitted, planted.camera, photo)
                          .edit(model.synthesize(planted.u2, model.emotion_coefficients("surprise", 4)));
    MESSAGE(line_found << " of the line's " << line_pixels << " pixels found; surprise 4: line in place " << mark_iou(photo, out, line));
    CHECK(line_pixels > 100);
    CHECK(line_found == line_pixels);
    CHECK(mark_iou(photo, out, line) == 1.0);
}

namespace {

// Paints a width x height block of one colour centred on c, marking its pixels.
void paint_block(Image& photo, std::vector<char>& mark, const Eigen::Vector2d& c, int width, int height, const Eigen::Vector3i& colour) {
    for (int y = 0; y < height; ++y)
        paint_line(photo, mark, c + Eigen::Vector2d(-width / 2, y - height / 2), c + Eigen::Vector2d(width / 2 - 1, y - height / 2), 1,
                   colour);
}

// How many of the marked pixels over the skin are occluders, and how many there are.
std::pair<long, long> found_on_skin(const Model& model, const Raster& raster, const std::vector<char>& mark,
                                    const std::vector<char>& occluders) {
    long found = 0, total = 0;
    for (size_t i = 0; i < mark.size(); ++i)
        if (mark[i] && part_at(model, raster, i) == "skin") ++total, found += occluders[i] != 0;
    return {found, total};
}

}  // namespace

// A bar painted in the skin's own colour, at its own brightness, over the forehead: no colour or
// brightness tells it from the skin, only that it is one exact colour over many pixels, which no
// photographed surface is. A blown highlight (one flat colour too, its red channel clipped) and a
// flat patch smaller than a JPEG block are the face's own.
TEST_CASE("occluders: a bar painted in the skin's own colour stays where it was, a clipped highlight and a small flat patch move") {
    const Model& model = builtin_model();
    FrontFace planted = front_face(model, 5);
    Image& photo = planted.photo;
    const Raster& raster = planted.raster;
    auto point = [&](int k) { return planted.point(model, k); };
    const double eye_width = (point(39) - point(36)).norm(), brow = std::min(point(19).y(), point(24).y());
    const Eigen::Vector2d forehead((point(19).x() + point(24).x()) / 2, brow - 1.75 * eye_width);
    const uint8_t* skin = pixel(photo, static_cast<int>(forehead.x()), static_cast<int>(forehead.y()));
    const Eigen::Vector3i skin_colour(skin[0], skin[1], skin[2]);
    const long occluders_before = found_on_skin(model, raster, std::vector<char>(raster.triangle.size(), 1),
                                                find_occluders(model, planted.fitted, planted.camera, photo))
                                      .first;

    std::vector<char> bar(raster.triangle.size(), 0), highlight(bar.size(), 0), patch(bar.size(), 0);
    for (double y = brow - 2.2 * eye_width; y <= brow - 1.3 * eye_width; y += 1)
        paint_line(photo, bar, {point(0).x(), y}, {point(16).x(), y}, 1, skin_colour);
    paint_block(photo, highlight, (point(36) + point(48)) / 2, 14, 14, {255, 205, 172});  // the skin's hue, red clipped
    paint_block(photo, patch, (point(45) + point(54)) / 2, 5, 5, skin_colour);
    const std::vector<char> occluders = find_occluders(model, planted.fitted, planted.camera, photo);
    const auto [bar_found, bar_pixels] = found_on_skin(model, raster, bar, occluders);
    const long highlight_found = found_on_skin(model, raster, highlight, occluders).first;
    const long patch_found = found_on_skin(model, raster, patch, occluders).first;
    MESSAGE("skin colour " << skin_colour.transpose() << ": " << bar_found << " of the bar's " << bar_pixels
                           << " pixels on the skin found; highlight " << highlight_found << ", small patch " << patch_found
                           << ", occluders on the skin before painting " << occluders_before);
    CHECK(occluders_before == 0);
    CHECK(bar_pixels > 1000);
    CHECK(bar_found == bar_pixels);
    CHECK(highlight_found == 0);
    CHECK(patch_found == 0);

    const Image out = PhotoEditor(model, planted.fitted, planted.camera, photo)
                          .edit(model.synthesize(planted.u2, model.emotion_coefficients("surprise", 4)));
    long highlight_changed = 0;
    for (size_t i = 0; i < highlight.size(); ++i)
        highlight_changed += highlight[i] && !std::equal(&photo.rgba[4 * i], &photo.rgba[4 * i] + 3, &out.rgba[4 * i]);
    MESSAGE("surprise 4: bar in place " << mark_iou(photo, out, bar) << ", " << highlight_changed << " of the highlight's pixels changed");
    CHECK(mark_iou(photo, out, bar) >= 0.999);
    CHECK(highlight_changed > 0);
}
