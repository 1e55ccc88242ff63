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
