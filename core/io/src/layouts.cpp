#include "apathy/layouts.hpp"
#include "apathy/dataset_io.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/mesh_io.hpp"
#include "dataset_cache.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace apathy {
namespace fs = std::filesystem;

namespace {

constexpr int kBu3dfePoints = 83;

// Gathers (person, label) -> shape into a complete dataset: missing shapes are listed, or
// imputed with options.impute, as for manifest datasets.
Dataset assemble(const std::string& folder, std::map<std::pair<std::string, std::string>, Eigen::VectorXd>& shapes,
                 std::vector<ExpressionLabel> labels, const DatasetReadOptions& options) {
    Dataset data;
    std::set<std::string> persons;
    for (const auto& [key, shape] : shapes) persons.insert(key.first);
    data.persons.assign(persons.begin(), persons.end());
    std::sort(labels.begin(), labels.end(), expression_order);
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    data.expressions = labels;
    const int P = data.person_count(), E = data.expression_count();
    const Eigen::Index rows = shapes.begin()->second.size();
    data.shapes.setZero(rows, static_cast<Eigen::Index>(P) * E);
    std::vector<char> missing(static_cast<size_t>(P) * E, 0);
    std::vector<std::string> missing_names;
    for (int e = 0; e < E; ++e)
        for (int p = 0; p < P; ++p) {
            auto it = shapes.find({data.persons[static_cast<size_t>(p)], labels[static_cast<size_t>(e)].name()});
            if (it == shapes.end()) {
                missing[static_cast<size_t>(data.column(p, e))] = 1;
                missing_names.push_back(data.persons[static_cast<size_t>(p)] + " " + labels[static_cast<size_t>(e)].name());
                continue;
            }
            data.shapes.col(data.column(p, e)) = it->second;
        }
    if (!missing_names.empty()) {
        if (!options.impute) throw missing_shapes_error(folder, missing_names, P * E);
        impute_missing(data, missing);
    }
    return data;
}

}  // namespace

DatasetLayout detect_layout(const std::string& folder) {
    if (!fs::is_directory(folder)) throw InputError(folder, "dataset folder not found");
    if (fs::exists(fs::path(folder) / "manifest.csv")) return DatasetLayout::apathy;
    for (const auto& entry : fs::directory_iterator(folder)) {
        const std::string name = entry.path().filename().string();
        if (entry.is_directory() && std::regex_match(name, std::regex("[FM][0-9]{4}"))) return DatasetLayout::bu3dfe;
        if (entry.is_directory() && std::regex_match(name, std::regex("Tester_[0-9]+")) && fs::is_directory(entry.path() / "Blendshape"))
            return DatasetLayout::facewarehouse;
    }
    throw InputError(folder, "not a dataset: no manifest.csv, no BU-3DFE person folders (F0001 ..), no FaceWarehouse Tester_*/Blendshape");
}

Eigen::VectorXd read_bnd(const std::string& path) {
    std::istringstream in(read_file(path));
    std::string line;
    long number = 0;
    std::vector<double> values;
    while (std::getline(in, line)) {
        ++number;
        std::istringstream fields(line);
        std::vector<double> numbers;
        for (double v; fields >> v;) numbers.push_back(v);
        if (!fields.eof()) throw InputError(path, number, "expected numbers ('x y z' or 'index x y z')");
        if (numbers.empty()) continue;
        if (numbers.size() != 3 && numbers.size() != 4) throw InputError(path, number, "expected 'x y z' or 'index x y z'");
        for (size_t k = numbers.size() - 3; k < numbers.size(); ++k) {
            if (!std::isfinite(numbers[k]) || std::abs(numbers[k]) > kMaxCoordinate)
                throw InputError(path, number, "coordinate out of range");
            values.push_back(numbers[k]);
        }
    }
    if (values.size() != 3 * kBu3dfePoints)
        throw InputError(path, std::to_string(values.size() / 3) + " points, a BU-3DFE landmark file has " + std::to_string(kBu3dfePoints));
    return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

Dataset read_bu3dfe(const std::string& folder, const DatasetReadOptions& options) {
    static const std::map<std::string, std::string> codes = {{"NE", "neutral"},   {"AN", "anger"},   {"DI", "disgust"}, {"FE", "fear"},
                                                             {"HA", "happiness"}, {"SA", "sadness"}, {"SU", "surprise"}};
    const std::regex name_rule("([FM][0-9]{4})_([A-Z]{2})([0-9]{2})([A-Z]{2})_F3D\\.bnd");
    std::map<std::pair<std::string, std::string>, Eigen::VectorXd> shapes;
    std::vector<ExpressionLabel> labels;
    std::vector<fs::path> files;
    for (const auto& person : fs::directory_iterator(folder)) {
        if (!person.is_directory() || !std::regex_match(person.path().filename().string(), std::regex("[FM][0-9]{4}"))) continue;
        for (const auto& file : fs::directory_iterator(person.path()))
            if (file.path().extension() == ".bnd") files.push_back(file.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
        std::smatch m;
        const std::string name = file.filename().string();
        if (!std::regex_match(name, m, name_rule)) throw InputError(file.string(), "not a BU-3DFE name (F0001_AN01WH_F3D.bnd)");
        if (m[1] != file.parent_path().filename().string())
            throw InputError(file.string(), "belongs to person " + m[1].str() + ", not to this folder");
        const auto code = codes.find(m[2]);
        if (code == codes.end()) throw InputError(file.string(), "unknown expression code " + m[2].str() + " (NE, AN, DI, FE, HA, SA, SU)");
        const int level = std::stoi(m[3]);
        if ((code->second == "neutral") != (level == 0) || level > 4)
            throw InputError(file.string(), "level " + m[3].str() + ": neutral is 00, the emotions 01-04");
        const ExpressionLabel label{code->second, level};
        if (!shapes.emplace(std::make_pair(m[1].str(), label.name()), read_bnd(file.string())).second)
            throw InputError(file.string(), "a second scan of " + m[1].str() + " " + label.name());
        labels.push_back(label);
    }
    if (files.empty()) throw InputError(folder, "no BU-3DFE landmark files (F0001/F0001_NE00WH_F3D.bnd ..)");
    Dataset data = assemble(folder, shapes, labels, options);
    std::vector<int> all(kBu3dfePoints);
    for (int i = 0; i < kBu3dfePoints; ++i) all[static_cast<size_t>(i)] = i;
    data.landmarks["bu3dfe83"] = all;
    validate_dataset(data, folder);
    return data;
}

Dataset read_facewarehouse(const std::string& folder, const DatasetReadOptions& options) {
    std::map<std::pair<std::string, std::string>, Eigen::VectorXd> shapes;
    std::vector<ExpressionLabel> labels;
    Eigen::Matrix3Xi faces;
    uint64_t topology = 0;
    std::string first;
    std::vector<fs::path> files;
    for (const auto& tester : fs::directory_iterator(folder)) {
        if (!tester.is_directory() || !std::regex_match(tester.path().filename().string(), std::regex("Tester_[0-9]+"))) continue;
        const fs::path blend = tester.path() / "Blendshape";
        if (!fs::is_directory(blend)) continue;
        for (const auto& file : fs::directory_iterator(blend))
            if (file.path().extension() == ".obj") files.push_back(file.path());
    }
    std::sort(files.begin(), files.end());
    const std::regex name_rule("shape_([0-9]+)\\.obj");
    for (const fs::path& file : files) {
        std::smatch m;
        const std::string name = file.filename().string();
        if (!std::regex_match(name, m, name_rule)) throw InputError(file.string(), "not a FaceWarehouse blendshape name (shape_<k>.obj)");
        const int k = std::stoi(m[1]);
        char own[24];
        std::snprintf(own, sizeof own, "blendshape%02d", k);  // zero-padded, so the labels sort as the shapes
        const ExpressionLabel label = k == 0 ? ExpressionLabel{"neutral", 0} : ExpressionLabel{own, 0};
        const std::string person = file.parent_path().parent_path().filename().string();
        Eigen::VectorXd positions;
        if (first.empty()) {
            const Mesh mesh = read_obj(file.string());
            faces = mesh.faces;
            positions = mesh.positions;
            topology = mesh.face_hash;
            first = file.string();
        } else {
            ObjPositions mesh = read_obj_positions(file.string());
            if (mesh.face_hash != topology) throw InputError(file.string(), "faces differ from those of " + first + " (another topology)");
            positions = std::move(mesh.positions);
        }
        if (!shapes.empty() && positions.size() != shapes.begin()->second.size())
            throw InputError(file.string(), std::to_string(positions.size() / 3) + " vertices, expected " +
                                                std::to_string(shapes.begin()->second.size() / 3) + " as in " + first);
        shapes[{person, label.name()}] = std::move(positions);
        labels.push_back(label);
    }
    if (files.empty()) throw InputError(folder, "no FaceWarehouse blendshapes (Tester_1/Blendshape/shape_0.obj ..)");
    Dataset data = assemble(folder, shapes, labels, options);
    data.faces = faces;
    validate_dataset(data, folder);
    return data;
}

Dataset read_any_dataset(const std::string& folder, const DatasetReadOptions& options, DatasetReadInfo* info) {
    switch (detect_layout(folder)) {
        case DatasetLayout::bu3dfe:
            return read_bu3dfe(folder, options);
        case DatasetLayout::facewarehouse:
            return read_facewarehouse(folder, options);
        case DatasetLayout::apathy:
            break;
    }
    return read_dataset(folder, options, info);
}

}  // namespace apathy
