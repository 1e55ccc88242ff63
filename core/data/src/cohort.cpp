// Assembling the built-in cohort: persons, their performances of the 25 BU-3DFE expressions,
// the samples with scan noise, and the ground truth written beside the data.
#include "apathy/cohort.hpp"
#include "apathy/dataset_io.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/memory.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/parallel_for.hpp"
#include "cohort_face.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>

namespace apathy {
namespace {

Performance draw_performance(Random& random) {
    Performance p;
    p.curve_exponent = random.uniform(0.8, 1.25);
    for (const auto& [emotion, prototype] : emotion_prototypes()) {
        p.intensity[emotion] = cohort::clamped_normal(random, 1, 0.12);
        Activations mix{};
        for (int u = 0; u < kActionUnitCount; ++u) mix[static_cast<size_t>(u)] = std::max(0.0, 1 + 0.15 * random.normal());
        p.mix[emotion] = mix;
    }
    // Neutral is not apathy: BU-3DFE's neutrals carry parted lips, raised brows, a trace of a smile.
    auto set = [&](int au, double value) { p.neutral[static_cast<size_t>(action_unit_index(au))] = value; };
    set(25, random.uniform(0.15, 0.5));
    set(26, random.uniform(0, 0.2));
    set(1, random.uniform(0.05, 0.3));
    set(2, random.uniform(0.05, 0.3));
    set(12, random.uniform(0, 0.25));
    return p;
}

Activations activations_for(const Performance& p, const ExpressionLabel& label) {
    if (label.is_neutral()) return p.neutral;
    const Activations& prototype = emotion_prototypes().at(label.emotion);
    const Activations& mix = p.mix.at(label.emotion);
    const double strength = p.intensity.at(label.emotion) * std::pow(label.level / 4.0, p.curve_exponent);
    Activations a{};
    for (int u = 0; u < kActionUnitCount; ++u)
        a[static_cast<size_t>(u)] = strength * prototype[static_cast<size_t>(u)] * mix[static_cast<size_t>(u)];
    return a;
}

Eigen::VectorXd flat(const Eigen::Matrix3Xd& m) { return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()); }

}  // namespace

Cohort make_cohort(const CohortSpec& spec) {
    if (spec.persons < 1 || spec.persons > 100000) throw InputError("--persons must be between 1 and 100000");
    if (!(spec.noise_mm >= 0) || spec.noise_mm > 10) throw InputError("cohort noise must be between 0 and 10 mm");
    const cohort::FaceTemplate& face = cohort::face_template();
    cohort::action_unit_fields();  // build the shared fields before the threads need them

    Cohort c;
    c.spec = spec;
    Dataset& d = c.data;
    for (int p = 0; p < spec.persons; ++p) {
        char id[16];
        std::snprintf(id, sizeof id, spec.persons <= 1000 ? "p%03d" : "p%06d", p);
        d.persons.emplace_back(id);
    }
    d.expressions.push_back({"neutral", 0});
    for (const auto& entry : emotion_prototypes())
        for (int level = 1; level <= 4; ++level) d.expressions.push_back({entry.first, level});
    d.faces = face.faces;
    d.landmarks = cohort::face_landmarks(face);

    const int P = spec.persons, E = d.expression_count(), n3 = 3 * face.vertex_count();
    d.shapes.resize(n3, static_cast<Eigen::Index>(P) * E);
    advise_huge_pages(d.shapes.data(), static_cast<size_t>(d.shapes.size()) * sizeof(double));
    c.apathy_shapes.resize(n3, P);
    c.anatomy.resize(static_cast<size_t>(P));
    c.performance.resize(static_cast<size_t>(P));
    c.activations.resize(static_cast<size_t>(P) * E);

    // Each person draws from a generator of their own, so the result does not depend on how
    // the persons are shared between threads.
    parallel_for(P, 1, [&](long person) {
        const auto p = static_cast<int>(person);
        Random random(spec.seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(p) + 1);
        const Anatomy anatomy = cohort::draw_anatomy(random);
        const Performance performance = draw_performance(random);
        const Eigen::Matrix3Xd apathy = cohort::apathy_face(face, anatomy);
        c.apathy_shapes.col(p) = flat(apathy);
        for (int e = 0; e < E; ++e) {
            const Activations a = activations_for(performance, d.expressions[static_cast<size_t>(e)]);
            Eigen::VectorXd shape = flat(cohort::expressive_face(face, anatomy, apathy, a));
            if (spec.noise_mm > 0)
                for (Eigen::Index i = 0; i < shape.size(); ++i) shape[i] += spec.noise_mm * random.normal();
            d.shapes.col(d.column(p, e)) = shape;
            c.activations[static_cast<size_t>(d.column(p, e))] = a;
        }
        c.anatomy[static_cast<size_t>(p)] = anatomy;
        c.performance[static_cast<size_t>(p)] = performance;
    });
    return c;
}

namespace {

nlohmann::json activations_json(const Activations& a) {
    nlohmann::json j = nlohmann::json::object();
    for (int u = 0; u < kActionUnitCount; ++u) j["AU" + std::to_string(kActionUnits[static_cast<size_t>(u)])] = a[static_cast<size_t>(u)];
    return j;
}

nlohmann::json truth_json(const Cohort& c) {
    using nlohmann::json;
    json j;
    j["generator"] = "apathy built-in cohort";
    j["seed"] = c.spec.seed;
    j["noise_mm"] = c.spec.noise_mm;
    j["action_units"] = kActionUnits;
    json prototypes = json::object();
    for (const auto& [emotion, a] : emotion_prototypes()) prototypes[emotion] = activations_json(a);
    j["emotion_prototypes"] = prototypes;
    json persons = json::object();
    for (size_t p = 0; p < c.anatomy.size(); ++p) {
        const Anatomy& a = c.anatomy[p];
        const Performance& perf = c.performance[p];
        json entry;
        entry["anatomy"] = {{"face_width", a.face_width},
                            {"face_height", a.face_height},
                            {"face_depth", a.face_depth},
                            {"jaw_width", a.jaw_width},
                            {"chin", a.chin},
                            {"nose_length", a.nose_length},
                            {"nose_width", a.nose_width},
                            {"nose_bridge", a.nose_bridge},
                            {"eye_spacing_mm", a.eye_spacing},
                            {"eye_size", a.eye_size},
                            {"brow_height_mm", a.brow_height},
                            {"lip_thickness", a.lip_thickness},
                            {"cheekbones", a.cheekbones},
                            {"low_frequency_mm", a.low_frequency}};
        entry["curve_exponent"] = perf.curve_exponent;
        entry["intensity"] = perf.intensity;
        json mix = json::object();
        for (const auto& [emotion, m] : perf.mix) mix[emotion] = activations_json(m);
        entry["mix"] = mix;
        entry["apathy_file"] = "truth/apathy_" + c.data.persons[p] + ".obj";
        persons[c.data.persons[p]] = entry;
    }
    j["persons"] = persons;
    json samples = json::array();
    for (int p = 0; p < c.data.person_count(); ++p)
        for (int e = 0; e < c.data.expression_count(); ++e)
            samples.push_back({{"person", c.data.persons[static_cast<size_t>(p)]},
                               {"expression", c.data.expressions[static_cast<size_t>(e)].name()},
                               {"activations", activations_json(c.activations[static_cast<size_t>(c.data.column(p, e))])}});
    j["samples"] = samples;
    return j;
}

}  // namespace

void write_cohort(const Cohort& c, const std::string& folder, Existing existing) {
    refuse_existing(truth_paths(folder, c.data.persons), existing);  // before the dataset, so all or nothing
    write_dataset(c.data, folder, existing);
    write_truth(folder, c.data.persons, c.apathy_shapes, c.data.faces, truth_json(c).dump(1) + "\n", existing);
}

}  // namespace apathy
