#include "apathy/ict_import.hpp"
#include "apathy/dataset_io.hpp"

#include "apathy/emotions.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/memory.hpp"
#include "apathy/random.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

namespace apathy {
namespace fs = std::filesystem;

extern const char* const kDefaultIctRecipe;  // assets/recipes/ict-bu3dfe.json, embedded at build time

namespace {

double finite_number(const nlohmann::json& j, const std::string& source, const std::string& where) {
    if (!j.is_number() || !std::isfinite(j.get<double>())) throw InputError(source, where + " must be a finite number");
    return j.get<double>();
}

}  // namespace

EmotionRecipe parse_recipe(const std::string& text, const std::string& source) {
    EmotionRecipe r;
    r.source = source;
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        r.name = j.value("name", std::string("recipe"));
        for (const auto& [unit, shapes] : j.at("units").items()) {
            if (!shapes.is_object() || shapes.empty()) throw InputError(source, "unit " + unit + " needs a {shape: weight} object");
            for (const auto& [shape, weight] : shapes.items())
                r.units[unit][shape] = finite_number(weight, source, "units." + unit + "." + shape);
        }
        for (const auto& [emotion, units] : j.at("emotions").items()) {
            if (!is_bu3dfe_emotion(emotion)) throw InputError(source, "emotion '" + emotion + "' is not one of the six BU-3DFE emotions");
            for (const auto& [unit, activation] : units.items()) {
                if (!r.units.count(unit))
                    throw InputError(source, "emotion " + emotion + " uses unit " + unit + ", which 'units' does not define");
                r.emotions[emotion][unit] = finite_number(activation, source, "emotions." + emotion + "." + unit);
            }
        }
        if (r.emotions.size() != 6) throw InputError(source, "the recipe needs all six emotions (anger .. surprise)");
        const nlohmann::json neutral = j.value("neutral", nlohmann::json::object());  // a copy: items() must not outlive it
        for (const auto& [unit, range] : neutral.items()) {
            if (!r.units.count(unit)) throw InputError(source, "neutral uses unit " + unit + ", which 'units' does not define");
            if (!range.is_array() || range.size() != 2) throw InputError(source, "neutral." + unit + " needs [low, high]");
            r.neutral[unit] = {finite_number(range[0], source, "neutral." + unit), finite_number(range[1], source, "neutral." + unit)};
        }
        const nlohmann::json persons = j.value("persons", nlohmann::json::object());
        if (persons.contains("identity_sd")) r.identity_sd = finite_number(persons["identity_sd"], source, "persons.identity_sd");
        if (persons.contains("intensity_sd")) r.intensity_sd = finite_number(persons["intensity_sd"], source, "persons.intensity_sd");
        if (persons.contains("mix_sd")) r.mix_sd = finite_number(persons["mix_sd"], source, "persons.mix_sd");
        if (persons.contains("curve_exponent")) {
            const auto& c = persons["curve_exponent"];
            if (!c.is_array() || c.size() != 2) throw InputError(source, "persons.curve_exponent needs [low, high]");
            r.curve_low = finite_number(c[0], source, "persons.curve_exponent");
            r.curve_high = finite_number(c[1], source, "persons.curve_exponent");
        }
    } catch (const nlohmann::json::exception& e) {
        throw InputError(source, std::string("not a valid recipe: ") + e.what());
    }
    return r;
}

EmotionRecipe default_recipe() { return parse_recipe(kDefaultIctRecipe, "built-in recipe ict-bu3dfe"); }

IctCohort import_ict(const std::string& facekit_dir, const IctImportOptions& o) {
    const fs::path kit_folder = fs::path(facekit_dir) / "FaceXModel";
    if (!fs::is_directory(kit_folder)) throw InputError(facekit_dir, "not an ICT-FaceKit checkout (no FaceXModel/ folder)");
    if (o.persons < 1) throw InputError("--persons must be 1 or more");
    std::set<std::string> shape_names;  // only the shapes the recipe uses are read
    for (const auto& [unit, shapes] : o.recipe.units)
        for (const auto& [shape, weight] : shapes) {
            if (!fs::exists(kit_folder / (shape + ".obj")))
                throw InputError(o.recipe.source, "names shape '" + shape + "', which " + kit_folder.string() + " does not have");
            shape_names.insert(shape);
        }
    IctCohort cohort = draw_face_cohort(read_facekit(facekit_dir, o.region, shape_names), o);
    validate_dataset(cohort.data, facekit_dir);
    return cohort;
}

namespace {

// The cohort's labels: persons p000.., the neutral and the 24 BU-3DFE expressions, the kit's mesh.
Dataset cohort_labels(const FaceKit& kit, int persons) {
    Dataset labels;
    char id[16];
    for (int p = 0; p < persons; ++p) {
        std::snprintf(id, sizeof id, "p%03d", p);
        labels.persons.push_back(id);
    }
    labels.expressions.push_back({"neutral", 0});
    for (const char* emotion : kBu3dfeEmotions)
        for (int level = 1; level <= 4; ++level) labels.expressions.push_back({emotion, level});
    labels.faces = kit.faces;
    labels.landmarks["ibug68"] = kit.landmarks;
    labels.parts = kit.parts;
    labels.texture = {kit.uv, kit.face_uv};
    return labels;
}

// One person's recorded parameters, drawn in a fixed order (identity, strength curve, each
// emotion's intensity and unit mix, the neutral's units) so a seed gives the same cohort.
IctPerson draw_person(Random& rng, const EmotionRecipe& recipe, Eigen::Index identity_modes, const std::string& id) {
    IctPerson person;
    person.id = id;
    for (Eigen::Index i = 0; i < identity_modes; ++i) person.identity.push_back(rng.normal(0, recipe.identity_sd));
    person.curve_exponent = rng.uniform(recipe.curve_low, recipe.curve_high);
    for (const auto& [emotion, units] : recipe.emotions) {
        person.intensity[emotion] = rng.normal(1, recipe.intensity_sd);
        for (const auto& [unit, activation] : units) person.mix[emotion][unit] = std::max(0.0, 1 + rng.normal(0, recipe.mix_sd));
    }
    for (const auto& [unit, range] : recipe.neutral) person.neutral[unit] = rng.uniform(range.first, range.second);
    return person;
}

// The strength of an emotion's level for the person, with their own level spacing when drawn.
double strength_of(const IctPerson& person, const ExpressionLabel& label) {
    const double strength = person.intensity.at(label.emotion) * std::pow(label.level / 4.0, person.curve_exponent);
    const auto gain = person.level_gain.find(label.emotion);
    return gain == person.level_gain.end() ? strength : strength * gain->second.at(static_cast<size_t>(label.level - 1));
}

// The person's expression as coefficients over the kit's expression shapes: the neutral's units, or
// the emotion's units at the person's strength for the level, times the person's mix.
Eigen::VectorXd expression_of(const IctPerson& person, const ExpressionLabel& label, const EmotionRecipe& recipe,
                              const std::map<std::string, Eigen::VectorXd>& unit_weights, Eigen::Index shape_count) {
    Eigen::VectorXd expression = Eigen::VectorXd::Zero(shape_count);
    if (label.is_neutral()) {
        for (const auto& [unit, a] : person.neutral) expression += a * unit_weights.at(unit);
        return expression;
    }
    const double strength = strength_of(person, label);
    for (const auto& [unit, activation] : recipe.emotions.at(label.emotion))
        expression += strength * activation * person.mix.at(label.emotion).at(unit) * unit_weights.at(unit);
    return expression;
}

// Each unit's activation in the expression (as expression_of combines them).
std::map<std::string, double> unit_activations(const IctPerson& person, const ExpressionLabel& label, const EmotionRecipe& recipe) {
    if (label.is_neutral()) return person.neutral;
    std::map<std::string, double> out;
    const double strength = strength_of(person, label);
    for (const auto& [unit, activation] : recipe.emotions.at(label.emotion))
        out[unit] = strength * activation * person.mix.at(label.emotion).at(unit);
    return out;
}

// The scan difficulty's draws for a person, each knob from a stream of its own, so that turning
// one knob changes no other knob's draws and no draw of the cohort without difficulty.
struct DifficultyStreams {
    Random style, asymmetry, levels, drift;
    explicit DifficultyStreams(uint64_t seed)
        : style(seed ^ 0x7374796C65ull), asymmetry(seed ^ 0x61737964ull), levels(seed ^ 0x6C6576656C73ull), drift(seed ^ 0x6472696674ull) {}
};

void draw_difficulty(DifficultyStreams& rng, const ScanDifficulty& d, const EmotionRecipe& recipe, IctPerson& person) {
    constexpr int kFields = 9;
    if (d.style > 0)  // sum of squares style^2 on average: the fields are orthonormal
        for (int f = 0; f < kFields; ++f) person.style.push_back(rng.style.normal(0, d.style / std::sqrt(kFields)));
    for (const auto& [emotion, units] : recipe.emotions) {
        if (d.asymmetry > 0) person.asymmetry[emotion] = rng.asymmetry.normal(0, d.asymmetry);
        if (d.levels > 0)
            for (int level = 1; level <= 4; ++level)
                person.level_gain[emotion].push_back(std::max(0.0, 1 + rng.levels.normal(0, d.levels)));
    }
}

// The factored knobs' basis columns and their coefficients (see IctCohort::data).
void add_difficulty_columns(const FaceKit& kit, const std::map<std::string, Eigen::VectorXd>& unit_weights, const IctImportOptions& o,
                            DifficultyStreams& rng, IctCohort& out) {
    const ScanDifficulty& d = o.difficulty;
    FactoredDataset& data = out.data;
    const Eigen::Index N = kit.vertex_count(), base = data.basis.cols();
    const Eigen::MatrixXd fields = smooth_fields(kit.neutral);
    const Eigen::Index F = fields.cols();
    // psi: -1 at the head's left edge (x lowest) to 1 at its right, linear between.
    Eigen::VectorXd ramp(N);
    {
        const Eigen::Map<const Eigen::Matrix3Xd> points(kit.neutral.data(), 3, N);
        const double low = points.row(0).minCoeff(), high = points.row(0).maxCoeff();
        for (Eigen::Index v = 0; v < N; ++v) ramp[v] = std::clamp(2 * (points(0, v) - low) / std::max(high - low, 1e-9) - 1, -1.0, 1.0);
    }
    std::vector<std::string> units;
    for (const auto& entry : unit_weights) units.push_back(entry.first);
    const Eigen::Index U = static_cast<Eigen::Index>(units.size());
    const Eigen::Index style_columns = d.style > 0 ? U * F : 0, asymmetry_columns = d.asymmetry > 0 ? U : 0,
                       drift_columns = d.drift_mm > 0 ? 3 * F : 0;
    const Eigen::Index added = style_columns + asymmetry_columns + drift_columns;
    if (added == 0) return;
    Eigen::MatrixXd basis(data.basis.rows(), base + added);
    basis.leftCols(base) = data.basis;
    for (Eigen::Index u = 0; u < U; ++u) {
        const Eigen::VectorXd displacement = kit.shapes * unit_weights.at(units[static_cast<size_t>(u)]);
        for (Eigen::Index f = 0; f < F && style_columns; ++f)
            for (Eigen::Index v = 0; v < N; ++v)
                basis.col(base + u * F + f).segment<3>(3 * v) = fields(v, f) * displacement.segment<3>(3 * v);
        if (asymmetry_columns)
            for (Eigen::Index v = 0; v < N; ++v)
                basis.col(base + style_columns + u).segment<3>(3 * v) = ramp[v] * displacement.segment<3>(3 * v);
    }
    for (Eigen::Index f = 0; f < F && drift_columns; ++f)
        for (Eigen::Index axis = 0; axis < 3; ++axis) {
            auto column = basis.col(base + style_columns + asymmetry_columns + 3 * f + axis);
            column.setZero();
            for (Eigen::Index v = 0; v < N; ++v) column[3 * v + axis] = fields(v, f);
        }
    data.basis = std::move(basis);

    Eigen::MatrixXd coefficients = Eigen::MatrixXd::Zero(base + added, data.coefficients.cols());
    coefficients.topRows(base) = data.coefficients;
    const int E = data.labels.expression_count();
    for (int p = 0; p < data.person_count(); ++p) {
        const IctPerson& person = out.people[static_cast<size_t>(p)];
        for (int e = 0; e < E; ++e) {
            const ExpressionLabel& label = data.labels.expressions[static_cast<size_t>(e)];
            auto column = coefficients.col(data.labels.column(p, e));
            const std::map<std::string, double> activations = unit_activations(person, label, o.recipe);
            for (Eigen::Index u = 0; u < U; ++u) {
                const auto it = activations.find(units[static_cast<size_t>(u)]);
                if (it == activations.end()) continue;
                for (Eigen::Index f = 0; f < F && style_columns; ++f)
                    column[base + u * F + f] = it->second * person.style[static_cast<size_t>(f)];
                if (asymmetry_columns && !label.is_neutral())
                    column[base + style_columns + u] = it->second * person.asymmetry.at(label.emotion);
            }
            // The drift's RMS length over the vertices is drift_mm on average: 3F orthonormal terms.
            for (Eigen::Index k = 0; k < drift_columns; ++k)
                column[base + style_columns + asymmetry_columns + k] =
                    rng.drift.normal(0, d.drift_mm / std::sqrt(static_cast<double>(drift_columns)));
        }
    }
    data.coefficients = std::move(coefficients);
}

}  // namespace

IctCohort draw_face_cohort(const FaceKit& kit, const IctImportOptions& o) {
    if (o.persons < 1) throw InputError("--persons must be 1 or more");
    const EmotionRecipe& recipe = o.recipe;
    const auto I = static_cast<Eigen::Index>(kit.identity_names.size());
    // Each unit as coefficients over the kit's expression shapes (the basis after the identity modes).
    std::map<std::string, Eigen::VectorXd> unit_weights;
    for (const auto& [unit, shapes] : recipe.units) {
        Eigen::VectorXd w = Eigen::VectorXd::Zero(kit.shapes.cols());
        for (const auto& [shape, weight] : shapes) w[kit.shape_index(shape, recipe.source)] += weight;
        unit_weights[unit] = w;
    }

    IctCohort out;
    out.identity_modes = static_cast<int>(I);
    FactoredDataset& data = out.data;
    data.labels = cohort_labels(kit, o.persons);
    data.offset = kit.neutral;
    data.basis.resize(kit.neutral.size(), I + kit.shapes.cols());
    advise_huge_pages(data.basis.data(), static_cast<size_t>(data.basis.size()) * sizeof(double));
    data.basis << kit.identity, kit.shapes;
    const int P = o.persons, E = data.labels.expression_count();
    data.coefficients = Eigen::MatrixXd::Zero(data.basis.cols(), static_cast<Eigen::Index>(P) * E);

    Random rng(o.seed);
    DifficultyStreams difficulty_rng(o.seed);
    for (int p = 0; p < P; ++p) {
        IctPerson person = draw_person(rng, recipe, I, data.labels.persons[static_cast<size_t>(p)]);
        draw_difficulty(difficulty_rng, o.difficulty, recipe, person);
        const Eigen::Map<const Eigen::VectorXd> identity(person.identity.data(), I);
        for (int e = 0; e < E; ++e) {
            auto column = data.coefficients.col(data.labels.column(p, e));
            column.head(I) = identity;
            column.tail(kit.shapes.cols()) =
                expression_of(person, data.labels.expressions[static_cast<size_t>(e)], recipe, unit_weights, kit.shapes.cols());
        }
        out.people.push_back(std::move(person));
    }
    if (o.difficulty.factored_knobs()) add_difficulty_columns(kit, unit_weights, o, difficulty_rng, out);
    return out;
}

Eigen::VectorXd IctCohort::apathy_shape(int person) const {
    const auto I = static_cast<Eigen::Index>(identity_modes);
    return data.offset + data.basis.leftCols(I) * data.coefficients.col(data.labels.column(person, 0)).head(I);
}

Eigen::MatrixXd IctCohort::apathy_shapes() const {
    Eigen::MatrixXd shapes(data.offset.size(), data.person_count());
    for (int p = 0; p < data.person_count(); ++p) shapes.col(p) = apathy_shape(p);
    return shapes;
}

IctImportOptions builtin_cohort_options(int persons, uint64_t seed) {
    IctImportOptions options;
    options.persons = persons;
    options.seed = seed;
    options.region = IctRegion::head;
    return options;
}

IctCohort builtin_cohort(int persons, uint64_t seed) { return draw_face_cohort(builtin_face(), builtin_cohort_options(persons, seed)); }

void write_ict_cohort(const IctCohort& cohort, const IctImportOptions& options, const std::string& folder, Existing existing) {
    std::vector<std::string> ids;  // the truth's column order, which is the people's
    for (const IctPerson& person : cohort.people) ids.push_back(person.id);
    refuse_existing(truth_paths(folder, ids), existing);  // before the dataset, so all or nothing
    if (options.difficulty.dense_knobs())                 // the scans as a scanner gives them, holes imputed
        write_dataset(scanned_shapes(cohort.data, options.difficulty, options.seed), folder, existing);
    else
        write_dataset(cohort.data, folder, existing);
    nlohmann::json j;
    j["source"] = "ICT-FaceKit";
    j["region"] = options.region == IctRegion::head     ? "head"
                  : options.region == IctRegion::narrow ? "narrow"
                  : options.region == IctRegion::full   ? "full"
                                                        : "face";
    j["recipe"] = options.recipe.name;
    j["seed"] = options.seed;
    j["identity_modes"] = cohort.identity_modes;
    j["units"] = "millimetres (the kit's centimetres x 10)";
    j["strength"] = "activation of unit u for emotion k at level l: recipe[k][u] * mix[k][u] * intensity[k] * (l / 4)^curve_exponent";
    if (options.difficulty.any()) {
        j["scan_difficulty"] = describe_scan_difficulty(options.difficulty);
        j["scan_difficulty_fields"] =
            "style and drift: nine cosine fields of the neutral's bounding box up to order 2, orthonormal over "
            "the vertices; asymmetry: a ramp from -1 at the left edge to 1 at the right (docs/COHORT.md)";
    }
    for (const IctPerson& person : cohort.people) {
        nlohmann::json entry = {{"id", person.id},
                                {"identity", person.identity},
                                {"curve_exponent", person.curve_exponent},
                                {"intensity", person.intensity},
                                {"mix", person.mix},
                                {"neutral", person.neutral},
                                {"apathy", "truth/apathy_" + person.id + ".obj"}};
        if (!person.style.empty()) entry["style"] = person.style;
        if (!person.asymmetry.empty()) entry["asymmetry"] = person.asymmetry;
        if (!person.level_gain.empty()) entry["level_gain"] = person.level_gain;
        j["persons"].push_back(entry);
    }
    write_truth(folder, ids, cohort.apathy_shapes(), cohort.data.labels.faces, j.dump(2) + "\n", existing);
}

}  // namespace apathy
