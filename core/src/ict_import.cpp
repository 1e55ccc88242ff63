#include "apathy/ict_import.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/random.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

namespace apathy {
namespace fs = std::filesystem;

extern const char* const kDefaultIctRecipe;  // assets/recipes/ict-bu3dfe.json, embedded at build time

namespace {

constexpr double kMillimetresPerKitUnit = 10;  // the kit is in centimetres
const char* const kEmotions[] = {"anger", "disgust", "fear", "happiness", "sadness", "surprise"};

double finite_number(const nlohmann::json& j, const std::string& source, const std::string& where) {
    if (!j.is_number() || !std::isfinite(j.get<double>())) throw InputError(source, where + " must be a finite number");
    return j.get<double>();
}

int region_vertices(IctRegion region, int total) {
    if (region == IctRegion::face) return std::min(total, 9409);
    if (region == IctRegion::narrow) return std::min(total, 6706);
    return total;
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
            if (std::find(std::begin(kEmotions), std::end(kEmotions), emotion) == std::end(kEmotions))
                throw InputError(source, "emotion '" + emotion + "' is not one of the six BU-3DFE emotions");
            for (const auto& [unit, activation] : units.items()) {
                if (!r.units.count(unit)) throw InputError(source, "emotion " + emotion + " uses unit " + unit + ", which 'units' does not define");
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

IctRegion parse_ict_region(const std::string& name) {
    if (name == "face") return IctRegion::face;
    if (name == "narrow") return IctRegion::narrow;
    if (name == "full") return IctRegion::full;
    throw InputError("--region must be face, narrow or full, not '" + name + "'");
}

std::vector<int> read_ict_landmarks(const std::string& readme_path) {
    if (!fs::exists(readme_path)) throw InputError(readme_path, "file not found (the kit's README lists the 68 landmark indices)");
    std::istringstream in(read_file(readme_path));
    std::string line;
    long number = 0;
    bool next = false;
    while (std::getline(in, line)) {
        ++number;
        if (line.find("Multi-PIE 68 point facial landmarks indices") != std::string::npos) {
            next = true;
            continue;
        }
        if (!next || line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::vector<int> indices;
        std::stringstream list(line);
        for (std::string item; std::getline(list, item, ',');) {
            try {
                indices.push_back(std::stoi(item));
            } catch (const std::exception&) {
                throw InputError(readme_path, number, "landmark index '" + item + "' is not a number");
            }
        }
        if (indices.size() != 68) throw InputError(readme_path, number, std::to_string(indices.size()) + " landmark indices, expected 68");
        return indices;
    }
    throw InputError(readme_path, "no 'Multi-PIE 68 point facial landmarks indices' list");
}

IctCohort import_ict(const std::string& facekit_dir, const IctImportOptions& o) {
    const fs::path kit = fs::path(facekit_dir) / "FaceXModel";
    if (!fs::is_directory(kit)) throw InputError(facekit_dir, "not an ICT-FaceKit checkout (no FaceXModel/ folder)");
    if (o.persons < 1) throw InputError("--persons must be 1 or more");
    const EmotionRecipe& recipe = o.recipe;

    const std::string neutral_path = (kit / "generic_neutral_mesh.obj").string();
    const Mesh neutral = read_obj(neutral_path);
    const uint64_t topology = neutral.face_hash;
    auto delta_of = [&](const std::string& path) {
        ObjPositions shape = read_obj_positions(path);
        if (shape.positions.size() != neutral.positions.size())
            throw InputError(path, std::to_string(shape.positions.size() / 3) + " vertices, the generic neutral mesh has " +
                                       std::to_string(neutral.vertex_count()));
        if (shape.face_hash != topology) throw InputError(path, "faces differ from generic_neutral_mesh.obj");
        return Eigen::VectorXd(shape.positions - neutral.positions);
    };

    // Identity modes present: identity000.obj, identity001.obj, ... (any number of them).
    std::vector<std::string> identity_files;
    for (const auto& entry : fs::directory_iterator(kit))
        if (std::regex_match(entry.path().filename().string(), std::regex("identity[0-9]{3}\\.obj"))) identity_files.push_back(entry.path().string());
    std::sort(identity_files.begin(), identity_files.end());
    if (identity_files.empty()) throw InputError(kit.string(), "no identity modes (identity000.obj ...)");

    // Expression shapes the recipe uses, each read once.
    std::set<std::string> shape_names;
    for (const auto& [unit, shapes] : recipe.units)
        for (const auto& [shape, weight] : shapes) shape_names.insert(shape);
    std::map<std::string, Eigen::VectorXd> shape_delta;
    for (const std::string& name : shape_names) {
        const fs::path path = kit / (name + ".obj");
        if (!fs::exists(path)) throw InputError(recipe.source, "names shape '" + name + "', which " + kit.string() + " does not have");
        shape_delta[name] = delta_of(path.string());
    }
    const Eigen::Index N = region_vertices(o.region, neutral.vertex_count());
    std::vector<Eigen::VectorXd> identity(identity_files.size());
#pragma omp parallel for schedule(dynamic)
    for (long i = 0; i < static_cast<long>(identity_files.size()); ++i) identity[static_cast<size_t>(i)] = delta_of(identity_files[static_cast<size_t>(i)]);

    // Per-unit displacement fields (region only).
    std::map<std::string, Eigen::VectorXd> unit_field;
    for (const auto& [unit, shapes] : recipe.units) {
        Eigen::VectorXd field = Eigen::VectorXd::Zero(3 * N);
        for (const auto& [shape, weight] : shapes) field += weight * shape_delta[shape].head(3 * N);
        unit_field[unit] = field;
    }

    IctCohort out;
    out.identity_modes = static_cast<int>(identity.size());
    Dataset& data = out.data;
    char id[16];
    for (int p = 0; p < o.persons; ++p) {
        std::snprintf(id, sizeof id, "p%03d", p);
        data.persons.push_back(id);
    }
    data.expressions.push_back({"neutral", 0});
    for (const char* emotion : kEmotions)
        for (int level = 1; level <= 4; ++level) data.expressions.push_back({emotion, level});
    const int P = o.persons, E = data.expression_count();
    data.shapes.resize(3 * N, static_cast<Eigen::Index>(P) * E);
    out.apathy_shapes.resize(3 * N, P);

    Random rng(o.seed);
    for (int p = 0; p < P; ++p) {
        IctPerson person;
        person.id = data.persons[static_cast<size_t>(p)];
        Eigen::VectorXd apathy = neutral.positions.head(3 * N);
        for (const auto& mode : identity) {
            const double c = rng.normal(0, recipe.identity_sd);
            person.identity.push_back(c);
            apathy += c * mode.head(3 * N);
        }
        person.curve_exponent = rng.uniform(recipe.curve_low, recipe.curve_high);
        for (const auto& [emotion, units] : recipe.emotions) {
            person.intensity[emotion] = rng.normal(1, recipe.intensity_sd);
            for (const auto& [unit, activation] : units) person.mix[emotion][unit] = std::max(0.0, 1 + rng.normal(0, recipe.mix_sd));
        }
        for (const auto& [unit, range] : recipe.neutral) person.neutral[unit] = rng.uniform(range.first, range.second);
        out.apathy_shapes.col(p) = apathy;
        for (int e = 0; e < E; ++e) {
            const ExpressionLabel& label = data.expressions[static_cast<size_t>(e)];
            Eigen::VectorXd shape = apathy;
            if (label.is_neutral()) {
                for (const auto& [unit, a] : person.neutral) shape += a * unit_field[unit];
            } else {
                const double strength = person.intensity[label.emotion] * std::pow(label.level / 4.0, person.curve_exponent);
                for (const auto& [unit, activation] : recipe.emotions.at(label.emotion))
                    shape += strength * activation * person.mix[label.emotion][unit] * unit_field[unit];
            }
            data.shapes.col(data.column(p, e)) = kMillimetresPerKitUnit * shape;
        }
        out.apathy_shapes.col(p) *= kMillimetresPerKitUnit;
        out.people.push_back(person);
    }
    // Triangles of the region (the kit's quads split by the reader), and the 68 landmarks.
    std::vector<Eigen::Vector3i> faces;
    for (Eigen::Index t = 0; t < neutral.faces.cols(); ++t)
        if (neutral.faces.col(t).maxCoeff() < N) faces.push_back(neutral.faces.col(t));
    data.faces.resize(3, static_cast<Eigen::Index>(faces.size()));
    for (size_t t = 0; t < faces.size(); ++t) data.faces.col(static_cast<Eigen::Index>(t)) = faces[t];
    const std::string readme = (fs::path(facekit_dir) / "README.md").string();
    const std::vector<int> landmarks = read_ict_landmarks(readme);
    if (*std::max_element(landmarks.begin(), landmarks.end()) >= N)
        throw InputError(readme, "a landmark lies outside the chosen region");
    data.landmarks["ibug68"] = landmarks;
    validate_dataset(data, facekit_dir);
    return out;
}

void write_ict_cohort(const IctCohort& cohort, const IctImportOptions& options, const std::string& folder, Existing existing) {
    std::vector<std::string> ids;  // the truth's column order, which is the people's
    for (const IctPerson& person : cohort.people) ids.push_back(person.id);
    refuse_existing(truth_paths(folder, ids), existing);  // before the dataset, so all or nothing
    write_dataset(cohort.data, folder, existing);
    nlohmann::json j;
    j["source"] = "ICT-FaceKit";
    j["recipe"] = options.recipe.name;
    j["seed"] = options.seed;
    j["identity_modes"] = cohort.identity_modes;
    j["units"] = "millimetres (the kit's centimetres x 10)";
    j["strength"] = "activation of unit u for emotion k at level l: recipe[k][u] * mix[k][u] * intensity[k] * (l / 4)^curve_exponent";
    for (const IctPerson& person : cohort.people)
        j["persons"].push_back({{"id", person.id}, {"identity", person.identity}, {"curve_exponent", person.curve_exponent},
                                {"intensity", person.intensity}, {"mix", person.mix}, {"neutral", person.neutral},
                                {"apathy", "truth/apathy_" + person.id + ".obj"}});
    write_truth(folder, ids, cohort.apathy_shapes, cohort.data.faces, j.dump(2) + "\n", existing);
}

}  // namespace apathy
