// Where dlib's 68 points lie from the ICT Face Model's landmark vertices: a detector's convention
// as a fixed offset per point, measured on renders whose true faces are known.
#include "apathy/landmark_fit.hpp"

#include <array>

namespace apathy {
namespace {

struct VertexOffset {
    int vertex;  // the ICT Face Model's vertex of this iBUG point
    double x, y, z;
};

// `apathy_photo_truth --learn-offsets 12` (docs/PHOTO_BENCHMARK.md, "Where dlib puts its
// points"), as printed: 574 renders of 12 persons the built-in model was not trained on (seed
// 4049), each point's offset by least squares over the views, mirrored pairs averaged. The jaw's
// are zero: on the renders dlib puts those points on the silhouette of a bald head against a bare
// wall, up to 18 mm in front of the vertices at the jaw's sides; on photographs the outline of the
// jaw is another thing (hair, collars, shadow), and with the renders' jaw offsets the labelled
// real photos read 35 of 46 smiles against 40 without them.
constexpr std::array<VertexOffset, 68> kIctDlibOffsets = {{
    // jaw 0-16: zero (see above)
    {1225, 0.00, 0.00, 0.00},
    {1888, 0.00, 0.00, 0.00},
    {1052, 0.00, 0.00, 0.00},
    {367, 0.00, 0.00, 0.00},
    {1719, 0.00, 0.00, 0.00},
    {1722, 0.00, 0.00, 0.00},
    {2199, 0.00, 0.00, 0.00},
    {1447, 0.00, 0.00, 0.00},
    {966, 0.00, 0.00, 0.00},
    {3661, 0.00, 0.00, 0.00},
    {4390, 0.00, 0.00, 0.00},
    {3927, 0.00, 0.00, 0.00},
    {3924, 0.00, 0.00, 0.00},
    {2608, 0.00, 0.00, 0.00},
    {3272, 0.00, 0.00, 0.00},
    {4088, 0.00, 0.00, 0.00},
    {3443, 0.00, 0.00, 0.00},
    // brows 17-26
    {268, 0.29, -2.87, 5.32},
    {493, -1.00, -2.11, 0.82},
    {1914, -0.33, -1.26, -1.44},
    {2044, -0.94, -1.99, -2.53},
    {1401, -1.13, -3.66, -0.73},
    {3615, 1.13, -3.66, -0.73},
    {4240, 0.94, -1.99, -2.53},
    {4114, 0.33, -1.26, -1.44},
    {2734, 1.00, -2.11, 0.82},
    {2509, -0.29, -2.87, 5.32},
    // nose 27-35
    {978, 0.00, 2.04, -0.03},
    {4527, 0.00, 2.04, -1.22},
    {4942, 0.00, 0.98, -2.32},
    {4857, 0.00, 0.91, -3.01},
    {1140, -1.74, 5.22, 4.49},
    {2075, -1.30, 3.23, 1.83},
    {1147, 0.00, 2.16, 2.10},
    {4269, 1.30, 3.23, 1.83},
    {3360, 1.74, 5.22, 4.49},
    // eyes 36-47
    {1507, 1.60, 1.73, 4.31},
    {1542, 3.09, 1.32, 0.22},
    {1537, 0.88, 0.78, -0.37},
    {1528, -0.54, 3.31, 2.73},
    {1518, -0.05, 2.71, 0.62},
    {1511, 2.69, 2.43, 1.16},
    {3742, 0.54, 3.31, 2.73},
    {3751, -0.88, 0.78, -0.37},
    {3756, -3.09, 1.32, 0.22},
    {3721, -1.60, 1.73, 4.31},
    {3725, -2.69, 2.43, 1.16},
    {3732, 0.05, 2.71, 0.62},
    // outer lips 48-59
    {5708, -0.84, 2.43, 0.72},
    {5695, 0.19, -0.18, -1.47},
    {2081, 0.27, -0.92, -1.96},
    {0, 0.00, -2.36, -2.18},
    {4275, -0.27, -0.92, -1.96},
    {6200, -0.19, -0.18, -1.47},
    {6213, 0.84, 2.43, 0.72},
    {6346, -1.05, 0.91, 0.69},
    {6461, -2.98, 0.56, 0.60},
    {5518, 0.00, 1.16, -0.06},
    {5957, 2.98, 0.56, 0.60},
    {5841, 1.05, 0.91, 0.69},
    // inner lips 60-67
    {5702, 0.47, 2.32, 3.00},
    {5711, 3.32, 1.26, 3.38},
    {5533, 0.00, 0.97, 2.11},
    {6216, -3.32, 1.26, 3.38},
    {6207, -0.47, 2.32, 3.00},
    {6470, -3.99, 0.63, 3.00},
    {5517, 0.00, 0.85, 1.81},
    {5966, 3.99, 0.63, 3.00},
}};

}  // namespace

std::vector<Eigen::Vector3d> ibug68_detector_offsets(const Model& model, const std::string& landmark_set) {
    const auto set = model.landmarks.find(landmark_set);
    if (set == model.landmarks.end() || set->second.size() != kIctDlibOffsets.size()) return {};
    for (size_t i = 0; i < kIctDlibOffsets.size(); ++i)
        if (set->second[i] != kIctDlibOffsets[i].vertex) return {};
    std::vector<Eigen::Vector3d> offsets;
    for (const VertexOffset& o : kIctDlibOffsets) offsets.emplace_back(o.x, o.y, o.z);
    return offsets;
}

}  // namespace apathy
