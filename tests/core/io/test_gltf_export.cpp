// The .glb export, read back with tinygltf (an independent reader) and checked against the
// planted truth and against synthesize.
#include "apathy/error.hpp"
#include "apathy/gltf_export.hpp"
#include "apathy/materials.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <cstring>

using namespace apathy;

namespace {

tinygltf::Model parse_glb(const std::string& bytes) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model gltf;
    std::string error, warning;
    const bool ok = loader.LoadBinaryFromMemory(&gltf, &error, &warning, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                static_cast<unsigned>(bytes.size()));
    INFO(error);
    REQUIRE(ok);
    return gltf;
}

/// A float VEC3 accessor's values as doubles, x,y,z interleaved.
Eigen::VectorXd read_vec3(const tinygltf::Model& gltf, int accessor_index) {
    const tinygltf::Accessor& accessor = gltf.accessors.at(static_cast<size_t>(accessor_index));
    REQUIRE(accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
    REQUIRE(accessor.type == TINYGLTF_TYPE_VEC3);
    const tinygltf::BufferView& view = gltf.bufferViews.at(static_cast<size_t>(accessor.bufferView));
    const unsigned char* data = gltf.buffers.at(static_cast<size_t>(view.buffer)).data.data() + view.byteOffset + accessor.byteOffset;
    Eigen::VectorXd out(static_cast<Eigen::Index>(3 * accessor.count));
    for (Eigen::Index i = 0; i < out.size(); ++i) {
        float f;
        std::memcpy(&f, data + 4 * i, 4);
        out[i] = f;
    }
    return out;
}

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

struct Exported {
    PlantedDataset planted;
    Model model;
    Blendshapes shapes;
    tinygltf::Model gltf;
};

Exported export_person(int person, bool axes) {
    PlantedSpec spec;
    spec.persons = 8;
    spec.grid = 10;
    Exported e{make_planted_dataset(spec), {}, {}, {}};
    TrainOptions train;
    train.ranks.person_rank = 5;      // the planted ranks (1 + person_dims, 1 + emotions):
    train.ranks.expression_rank = 7;  // the model then holds the planted faces exactly
    e.model = train_model(e.planted.data, train);
    BlendshapeOptions options;
    options.axes = axes;
    options.name = e.model.persons[static_cast<size_t>(person)];
    e.shapes = make_blendshapes(e.model, e.model.person_coefficients(person), options);
    e.gltf = parse_glb(glb_bytes(e.model, e.shapes));
    return e;
}

}  // namespace

TEST_CASE("glTF: the base is the person's planted apathy face, and weight 1 of each target is its planted strength 4") {
    const int person = 3;
    const Exported e = export_person(person, false);
    REQUIRE(e.gltf.meshes.size() == 1);
    const tinygltf::Primitive& primitive = e.gltf.meshes[0].primitives.at(0);
    const Eigen::VectorXd base = read_vec3(e.gltf, primitive.attributes.at("POSITION"));
    const Eigen::VectorXd truth_apathy = e.planted.apathy_shape(person);
    const double size = max_abs(truth_apathy);
    CHECK(max_abs(base - truth_apathy) < 1e-5 * size);

    // Targets named after the emotions, in the mesh's extras (what Blender and three.js read).
    const tinygltf::Value names = e.gltf.meshes[0].extras.Get("targetNames");
    REQUIRE(names.IsArray());
    REQUIRE(static_cast<int>(names.ArrayLen()) == 6);
    REQUIRE(primitive.targets.size() == 6);
    REQUIRE(e.gltf.meshes[0].weights.size() == 6);
    for (int k = 0; k < 6; ++k) {
        CAPTURE(k);
        const std::string emotion = names.Get(k).Get<std::string>();
        CHECK(emotion == emotion_name(k));
        const Eigen::VectorXd delta = read_vec3(e.gltf, primitive.targets[static_cast<size_t>(k)].at("POSITION"));
        const Eigen::VectorXd direction = e.planted.directions.col(k);
        // The planted levels lie at apathy + level * direction: weight l/4 is level l.
        for (int level = 1; level <= 4; ++level) {
            const Eigen::VectorXd truth = e.planted.shape_at(person, e.planted.apathy + level * direction);
            CHECK(max_abs(base + (level / 4.0) * delta - truth) < 1e-5 * size);
            const double weight =
                e.gltf.meshes[0].extras.Get("apathy").Get("levelWeights").Get(emotion).Get(std::to_string(level)).GetNumberAsDouble();
            CHECK(weight == doctest::Approx(level / 4.0).epsilon(1e-6));
        }
        // Beyond the line's end and on the conjugate side, as the star extrapolates.
        for (double w : {1.5, -0.5}) {
            const Eigen::VectorXd truth = e.planted.shape_at(person, e.planted.apathy + 4 * w * direction);
            CHECK(max_abs(base + w * delta - truth) < 1e-5 * size);
        }
    }
}

TEST_CASE("glTF: base + target equals synthesize to float32 precision, normals are unit, bounds are the data's") {
    const Exported e = export_person(5, true);
    const Model& model = e.model;
    const Eigen::VectorXd u2 = model.person_coefficients(5);
    const tinygltf::Primitive& primitive = e.gltf.meshes[0].primitives.at(0);
    const Eigen::VectorXd base = read_vec3(e.gltf, primitive.attributes.at("POSITION"));
    const double size = max_abs(base);
    CHECK(max_abs(base - model.synthesize(u2, model.apathy_coefficients())) <= 1e-7 * size);
    const int axes = static_cast<int>(model.pursuit().axes.cols());
    REQUIRE(axes > 0);
    REQUIRE(static_cast<int>(primitive.targets.size()) == 6 + axes);
    for (int k = 0; k < 6 + axes; ++k) {
        CAPTURE(k);
        const Eigen::VectorXd delta = read_vec3(e.gltf, primitive.targets[static_cast<size_t>(k)].at("POSITION"));
        Eigen::VectorXd u3;
        if (k < 6) {
            u3 = model.emotion_coefficients(emotion_name(k), 4);
        } else {
            Eigen::VectorXd c = Eigen::VectorXd::Zero(axes);
            c[k - 6] = 1;
            u3 = model.axes_to_expression(c);
            CHECK(e.gltf.meshes[0].extras.Get("targetNames").Get(k).Get<std::string>() == "axis_" + std::to_string(k - 5));
        }
        CHECK(max_abs(base + delta - model.synthesize(u2, u3)) <= 4e-7 * size);
        const tinygltf::Accessor& accessor =
            e.gltf.accessors.at(static_cast<size_t>(primitive.targets[static_cast<size_t>(k)].at("POSITION")));
        REQUIRE(accessor.minValues.size() == 3);
        for (int c = 0; c < 3; ++c) {
            double lo = delta[c], hi = delta[c];
            for (Eigen::Index i = c; i < delta.size(); i += 3) lo = std::min(lo, delta[i]), hi = std::max(hi, delta[i]);
            CHECK(accessor.minValues[static_cast<size_t>(c)] == lo);
            CHECK(accessor.maxValues[static_cast<size_t>(c)] == hi);
        }
    }
    const Eigen::VectorXd normals = read_vec3(e.gltf, primitive.attributes.at("NORMAL"));
    for (Eigen::Index v = 0; v < normals.size() / 3; ++v) CHECK(std::abs(normals.segment<3>(3 * v).norm() - 1) < 1e-6);
    // The model's landmark sets, by vertex, and the millimetre-to-metre scale on the node.
    REQUIRE(e.gltf.nodes.size() == 1);
    CHECK(e.gltf.nodes[0].scale == std::vector<double>{0.001, 0.001, 0.001});
    CHECK(e.gltf.nodes[0].name == model.persons[5]);
    const tinygltf::Value landmarks = e.gltf.meshes[0].extras.Get("apathy").Get("landmarks");
    for (const auto& [set, vertices] : model.landmarks) {
        REQUIRE(static_cast<size_t>(landmarks.Get(set).ArrayLen()) == vertices.size());
        for (size_t i = 0; i < vertices.size(); ++i) CHECK(landmarks.Get(set).Get(static_cast<int>(i)).GetNumberAsInt() == vertices[i]);
    }
    // Triangles as given.
    const tinygltf::Accessor& indices = e.gltf.accessors.at(static_cast<size_t>(primitive.indices));
    CHECK(indices.count == static_cast<size_t>(model.faces.size()));
}

TEST_CASE("glTF: vertex colours come from the parts' materials, and models without a star or a mesh are clear errors") {
    Exported e = export_person(0, false);
    CHECK(e.gltf.meshes[0].primitives[0].attributes.count("COLOR_0") == 0);
    Model model = e.model;
    model.parts.names = {"skin", "teeth"};
    model.parts.of_vertex.assign(static_cast<size_t>(model.vertex_count()), 0);
    model.parts.of_vertex.back() = 1;
    const tinygltf::Model gltf = parse_glb(glb_bytes(model, e.shapes));
    const Eigen::VectorXd colours = read_vec3(gltf, gltf.meshes[0].primitives[0].attributes.at("COLOR_0"));
    const Material skin = material_of_part("skin"), teeth = material_of_part("teeth");
    CHECK(colours[0] == doctest::Approx(skin.red));
    CHECK(colours[colours.size() - 3] == doctest::Approx(teeth.red));
    CHECK(colours[colours.size() - 3] != doctest::Approx(skin.red));

    Model no_star = e.model;
    no_star.set_star(StarStructure{});
    CHECK_THROWS_AS(make_blendshapes(no_star, no_star.person_coefficients(0)), InputError);
    Model no_axes = e.model;
    no_axes.set_star(no_axes.star(), PursuitBasis{});
    BlendshapeOptions with_axes;
    with_axes.axes = true;
    CHECK_THROWS_AS(make_blendshapes(no_axes, no_axes.person_coefficients(0), with_axes), InputError);
    Model points = e.model;
    points.faces.resize(3, 0);
    CHECK_THROWS_AS(glb_bytes(points, e.shapes), InputError);
}
