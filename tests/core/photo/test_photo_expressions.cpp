// Real photos labelled by eye (tests/photos/expressions.csv, which says how): dlib's faces in
// Debian's libdlib19.1 example photos, fitted as a user fits them, read against the labels.
#include "apathy/face_detection.hpp"
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace apathy;
namespace fs = std::filesystem;

namespace {

struct LabelledFace {
    std::string photo;
    int face = 0;
    FaceBox box;
    std::string label;  // smile, neutral or other
};

std::vector<LabelledFace> labelled_faces() {
    std::ifstream in(fs::path(APATHY_SOURCE_DIR) / "tests/photos/expressions.csv");
    REQUIRE(in);
    std::vector<LabelledFace> faces;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("photo,", 0) == 0) continue;
        std::istringstream fields(line);
        std::vector<std::string> f;
        for (std::string field; std::getline(fields, field, ',');) f.push_back(field);
        REQUIRE(f.size() == 7);
        faces.push_back({f[0], std::stoi(f[1]), {std::stoi(f[2]), std::stoi(f[3]), std::stoi(f[4]), std::stoi(f[5]), 0}, f[6]});
    }
    return faces;
}

}  // namespace

TEST_CASE("labelled real photos: smiles read as happiness, neutral faces weakly, every head within the training persons") {
    const fs::path folder = "/usr/share/doc/libdlib19.1/examples/faces";
    if (!fs::exists(folder) || !face_detection_available()) {
        MESSAGE("skipped: needs Debian's libdlib19.1 examples and a build with dlib");
        return;
    }
    const std::vector<LabelledFace> faces = labelled_faces();
    REQUIRE(faces.size() == 68);
    const Model model = train_on_data("builtin");
    std::map<std::string, std::vector<FaceBox>> found;
    int smiles = 0, smiles_read = 0, neutrals = 0, neutrals_weak = 0, within = 0;
    for (const LabelledFace& face : faces) {
        CAPTURE(face.photo);
        CAPTURE(face.face);
        const Image photo = read_image((folder / face.photo).string());
        if (!found.count(face.photo)) found[face.photo] = detect_faces(photo, face.photo);
        const std::vector<FaceBox>& boxes = found[face.photo];
        REQUIRE(face.face < static_cast<int>(boxes.size()));
        const FaceBox& box = boxes[static_cast<size_t>(face.face)];
        REQUIRE(box.left == face.box.left);  // the labelled face is the one found
        REQUIRE(box.top == face.box.top);
        const LandmarkFit fit = fit_landmarks(model, face_landmarks(photo, boxes, face.face, face.photo).landmarks);
        const StarReading& r = fit.shape.reading;
        within += fit.head_distance <= fit.farthest_training_person;
        if (face.label == "smile") ++smiles, smiles_read += r.emotion == "happiness";
        if (face.label == "neutral") ++neutrals, neutrals_weak += std::abs(r.strength) <= 1.5;
    }
    MESSAGE(smiles_read << " of " << smiles << " smiles read as happiness; " << neutrals_weak << " of " << neutrals
                        << " neutral faces at strength <= 1.5; " << within << " of " << faces.size()
                        << " heads within the farthest training person");
    CHECK(within == static_cast<int>(faces.size()));
    CHECK(smiles_read >= 0.8 * smiles);  // the target is 90%
    CHECK(neutrals_weak >= 0.8 * neutrals);
}
