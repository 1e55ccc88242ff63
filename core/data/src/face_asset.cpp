// The built-in face asset: a kit's head region quantised into a compressed .npz (see
// assets/ict/README.md for the layout), and its reader.
#include "apathy/dataset_io.hpp"
#include "apathy/error.hpp"
#include "apathy/face_kit.hpp"
#include "apathy/json_integers.hpp"
#include "apathy/memory.hpp"
#include "apathy/npz.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <limits>

// The committed asset, embedded by face_asset_data.S.
extern "C" const char apathy_face_asset_begin[];
extern "C" const char apathy_face_asset_end[];

namespace apathy {
namespace {

constexpr int kAssetVersion = 1;

template <class Integer>
NpyArray quantised(const char* dtype, std::vector<int64_t> shape, const Eigen::Ref<const Eigen::MatrixXd>& values, double step,
                   const std::string& what) {
    NpyArray a;
    a.dtype = dtype;
    a.shape = std::move(shape);
    a.fortran_order = false;
    a.bytes.resize(static_cast<size_t>(values.size()) * sizeof(Integer));
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        const double q = std::round(values.data()[i] / step);
        if (!(std::abs(q) <= std::numeric_limits<Integer>::max())) throw Error("face asset: " + what + " exceeds its integer range");
        const auto v = static_cast<Integer>(q);
        std::memcpy(&a.bytes[static_cast<size_t>(i) * sizeof(Integer)], &v, sizeof v);
    }
    return a;
}

NpyArray int32_rows(const Eigen::Matrix3Xi& m) {
    NpyArray a{"<i4", {m.cols(), 3}, false, std::string(reinterpret_cast<const char*>(m.data()), static_cast<size_t>(m.size()) * 4)};
    return a;
}

// Checks an integer array's type and size, and gives its element i.
template <class Integer>
struct IntegerArray {
    IntegerArray(const NpyArray& a, const char* dtype, int64_t count, const std::string& source, const char* name) : array(a) {
        if (a.dtype != dtype || a.fortran_order || a.element_count() != count)
            throw InputError(source, std::string("face asset: array '") + name + "' has the wrong type or shape");
    }
    Integer operator[](int64_t i) const {
        Integer v;
        std::memcpy(&v, &array.bytes[static_cast<size_t>(i) * sizeof(Integer)], sizeof v);
        return v;
    }
    const NpyArray& array;
};

Eigen::Matrix3Xi int32_triangles(const NpyArray& a, Eigen::Index bound, const std::string& source, const char* name) {
    if (a.dtype != "<i4" || a.fortran_order || a.shape.size() != 2 || a.shape[1] != 3)
        throw InputError(source, std::string("face asset: array '") + name + "' is not an int32 (T, 3) array");
    Eigen::Matrix3Xi m(3, a.shape[0]);
    std::memcpy(m.data(), a.bytes.data(), a.bytes.size());
    if (m.size() > 0 && (m.minCoeff() < 0 || m.maxCoeff() >= bound))
        throw InputError(source, std::string("face asset: '") + name + "' index out of range");
    return m;
}

}  // namespace

std::string build_face_asset(const std::string& facekit_dir) {
    const FaceKit kit = read_facekit(facekit_dir, IctRegion::head);
    const auto N = static_cast<int64_t>(kit.vertex_count());
    nlohmann::json header;
    header["format"] = "apathy-face-asset";
    header["version"] = kAssetVersion;
    header["source"] = "ICT-FaceKit, ICT Face Model Light (FaceXModel/), MIT licence: see LICENSE beside this file";
    header["region"] = "head: kit vertices [0:24590]";
    header["units"] = "millimetres (the kit's centimetres x 10)";
    header["neutral_step_mm"] = kAssetNeutralMm;
    header["displacement_step_mm"] = kAssetDisplacementMm;
    header["identity_names"] = kit.identity_names;
    header["shape_names"] = kit.shape_names;
    header["landmarks"] = {{"ibug68", kit.landmarks}};
    header["parts"] = nlohmann::json::parse(parts_to_json(kit.parts));

    // Displacements as (K, 3, N): every shape's x row, then y, then z. A coordinate's values run
    // smoothly along the vertex order, which zlib packs a quarter better than x,y,z interleaved.
    const Eigen::Index K = kit.identity.cols() + kit.shapes.cols();
    Eigen::MatrixXd planar(N, 3 * K);
    for (Eigen::Index k = 0; k < K; ++k) {
        const auto column = k < kit.identity.cols() ? kit.identity.col(k) : kit.shapes.col(k - kit.identity.cols());
        for (int axis = 0; axis < 3; ++axis)
            planar.col(3 * k + axis) = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<3>>(column.data() + axis, N);
    }
    NpzWriter npz(/*deflate=*/true);
    npz.add_raw("header.json", header.dump(1) + "\n");
    npz.add("neutral", quantised<int32_t>("<i4", {N, 3}, kit.neutral, kAssetNeutralMm, "the neutral mesh"));
    npz.add("displacements", quantised<int16_t>("<i2", {K, 3, N}, planar, kAssetDisplacementMm, "a displacement"));
    npz.add("triangles", int32_rows(kit.faces));
    npz.add("triangle_uv", int32_rows(kit.face_uv));
    Eigen::MatrixXf uv = kit.uv.cast<float>();
    npz.add(
        "uv",
        NpyArray{"<f4", {uv.cols(), 2}, false, std::string(reinterpret_cast<const char*>(uv.data()), static_cast<size_t>(uv.size()) * 4)});
    return npz.finish();
}

FaceKit read_face_asset(const std::string& bytes, const std::string& source) {
    const NpzReader npz(bytes, source);
    FaceKit kit;
    try {
        const nlohmann::json header = nlohmann::json::parse(npz.raw("header.json"));
        if (header.at("format") != "apathy-face-asset" || header.at("version") != kAssetVersion)
            throw InputError(source, "not an apathy face asset of version " + std::to_string(kAssetVersion));
        kit.identity_names = header.at("identity_names").get<std::vector<std::string>>();
        kit.shape_names = header.at("shape_names").get<std::vector<std::string>>();
        kit.landmarks = json_int_vector(header.at("landmarks").at("ibug68"), source, "landmarks.ibug68");
        const NpyArray neutral = npz.array("neutral");
        if (neutral.shape.size() != 2 || neutral.shape[1] != 3) throw InputError(source, "face asset: 'neutral' is not (N, 3)");
        const int64_t N = neutral.shape[0];
        const IntegerArray<int32_t> positions(neutral, "<i4", 3 * N, source, "neutral");
        kit.neutral.resize(3 * N);
        for (int64_t i = 0; i < 3 * N; ++i) kit.neutral[i] = kAssetNeutralMm * positions[i];
        const auto I = static_cast<Eigen::Index>(kit.identity_names.size()), S = static_cast<Eigen::Index>(kit.shape_names.size());
        const NpyArray displacements_array = npz.array("displacements");
        const IntegerArray<int16_t> planar(displacements_array, "<i2", (I + S) * 3 * N, source, "displacements");
        kit.identity.resize(3 * N, I);
        kit.shapes.resize(3 * N, S);
        for (Eigen::MatrixXd* m : {&kit.identity, &kit.shapes})
            advise_huge_pages(m->data(), static_cast<size_t>(m->size()) * sizeof(double));
        for (Eigen::Index k = 0; k < I + S; ++k) {
            double* column = k < I ? kit.identity.col(k).data() : kit.shapes.col(k - I).data();
            for (int64_t v = 0; v < N; ++v)
                for (int axis = 0; axis < 3; ++axis) column[3 * v + axis] = kAssetDisplacementMm * planar[(3 * k + axis) * N + v];
        }
        const NpyArray uv = npz.array("uv");
        if (uv.dtype != "<f4" || uv.fortran_order || uv.shape.size() != 2 || uv.shape[1] != 2)
            throw InputError(source, "face asset: 'uv' is not a float32 (U, 2) array");
        Eigen::Matrix2Xf uv_float(2, uv.shape[0]);
        std::memcpy(uv_float.data(), uv.bytes.data(), uv.bytes.size());
        kit.uv = uv_float.cast<double>();
        kit.faces = int32_triangles(npz.array("triangles"), N, source, "triangles");
        kit.face_uv = int32_triangles(npz.array("triangle_uv"), kit.uv.cols(), source, "triangle_uv");
        if (kit.face_uv.cols() != kit.faces.cols()) throw InputError(source, "face asset: triangle_uv does not match triangles");
        kit.parts = parts_from_json(header.at("parts").dump(), static_cast<int>(N), source);
        for (int v : kit.landmarks)
            if (v < 0 || v >= N) throw InputError(source, "face asset: landmark index out of range");
        if (kit.landmarks.size() != 68) throw InputError(source, "face asset: 68 landmarks expected");
    } catch (const nlohmann::json::exception& e) {
        throw InputError(source, std::string("face asset: bad header: ") + e.what());
    }
    return kit;
}

std::string builtin_face_asset_bytes() {
    return std::string(apathy_face_asset_begin, static_cast<size_t>(apathy_face_asset_end - apathy_face_asset_begin));
}

const FaceKit& builtin_face() {
    static const FaceKit kit = read_face_asset(builtin_face_asset_bytes(), "built-in face asset (assets/ict/face.npz)");
    return kit;
}

}  // namespace apathy
