#include "apathy/dataset_io.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/json_integers.hpp"
#include "apathy/memory.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/parallel_for.hpp"
#include "dataset_cache.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <set>
#include <sstream>

namespace apathy {
namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
    size_t b = s.find_first_not_of(" \t\r\"");
    if (b == std::string::npos) return "";
    size_t e = s.find_last_not_of(" \t\r\"");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(trim(field));
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    return fields;
}

struct ManifestRow {
    std::string file;
    std::string person;
    ExpressionLabel expression;
    long line = 0;
};

std::vector<ManifestRow> read_manifest(const std::string& manifest_path) {
    if (!fs::exists(manifest_path)) throw InputError(manifest_path, "file not found");
    std::stringstream text(read_file(manifest_path));
    std::string line;
    long line_number = 0;
    std::vector<ManifestRow> rows;
    bool header_seen = false;
    while (std::getline(text, line)) {
        ++line_number;
        if (trim(line).empty()) continue;
        if (!is_valid_utf8(line)) throw InputError(manifest_path, line_number, "not UTF-8 text");
        auto fields = split_csv_line(line);
        if (!header_seen) {
            if (fields != std::vector<std::string>{"file", "person", "emotion", "level"})
                throw InputError(manifest_path, line_number, "header must be 'file,person,emotion,level'");
            header_seen = true;
            continue;
        }
        if (fields.size() != 4) throw InputError(manifest_path, line_number, "expected 4 fields, found " + std::to_string(fields.size()));
        ManifestRow row;
        row.file = fields[0];
        row.person = fields[1];
        row.expression.emotion = fields[2];
        row.line = line_number;
        if (row.file.empty() || row.person.empty() || row.expression.emotion.empty())
            throw InputError(manifest_path, line_number, "empty field");
        const std::string& level = fields[3];
        if (level.empty() || level.size() > 3 || !std::all_of(level.begin(), level.end(), [](char c) { return c >= '0' && c <= '9'; }))
            throw InputError(manifest_path, line_number, "level '" + level + "' is not a non-negative integer");
        row.expression.level = std::stoi(level);
        if (row.expression.is_neutral() != (row.expression.level == 0))
            throw InputError(manifest_path, line_number, "level 0 is for neutral only, and neutral has level 0");
        if (row.expression.emotion.find_first_of("_ ") != std::string::npos)
            throw InputError(manifest_path, line_number, "emotion name must not contain '_' or spaces");
        rows.push_back(row);
    }
    if (!header_seen) throw InputError(manifest_path, "empty manifest (no header)");
    if (rows.empty()) throw InputError(manifest_path, "empty manifest (no shapes listed)");
    return rows;
}

LandmarkSets read_landmarks_json(const std::string& path, int vertex_count) {
    LandmarkSets sets;
    nlohmann::json document;
    try {
        document = nlohmann::json::parse(read_file(path));
    } catch (const nlohmann::json::exception& e) {
        throw InputError(path, std::string("not valid JSON: ") + e.what());
    }
    if (!document.is_object()) throw InputError(path, "expected an object of named index lists");
    for (auto it = document.begin(); it != document.end(); ++it) {
        if (!it.value().is_array()) throw InputError(path, "landmark set '" + it.key() + "' is not a list");
        std::vector<int> indices;
        for (const auto& v : it.value()) {
            if (!v.is_number_integer()) throw InputError(path, "landmark set '" + it.key() + "' holds a non-integer");
            long long index = v.get<long long>();
            if (index < 0 || index >= vertex_count)
                throw InputError(path, "landmark index " + std::to_string(index) + " out of range in '" + it.key() + "'");
            indices.push_back(static_cast<int>(index));
        }
        sets[it.key()] = std::move(indices);
    }
    return sets;
}

}  // namespace

std::string parts_to_json(const VertexParts& parts) {
    nlohmann::json runs = nlohmann::json::array();
    for (size_t v = 0; v < parts.of_vertex.size();) {
        size_t end = v;
        while (end < parts.of_vertex.size() && parts.of_vertex[end] == parts.of_vertex[v]) ++end;
        runs.push_back({parts.of_vertex[v], v, end - v});
        v = end;
    }
    return nlohmann::json{{"names", parts.names}, {"runs", runs}}.dump();
}

VertexParts parts_from_json(const std::string& text, int vertex_count, const std::string& source) {
    VertexParts parts;
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        parts.names = j.at("names").get<std::vector<std::string>>();
        parts.of_vertex.assign(static_cast<size_t>(vertex_count), -1);
        for (const auto& run : j.at("runs")) {
            const long long part = json_integer(run.at(0), source, "parts: a run's part"),
                            first = json_integer(run.at(1), source, "parts: a run's first vertex"),
                            count = json_integer(run.at(2), source, "parts: a run's vertex count");
            if (part < 0 || part >= static_cast<long long>(parts.names.size()) || first < 0 || count < 0 || first + count > vertex_count)
                throw InputError(source, "parts: run [" + std::to_string(part) + ", " + std::to_string(first) + ", " +
                                             std::to_string(count) + "] is out of range");
            std::fill_n(parts.of_vertex.begin() + first, count, static_cast<int>(part));
        }
    } catch (const nlohmann::json::exception& e) {
        throw InputError(source, std::string("parts: not valid parts JSON: ") + e.what());
    }
    if (std::find(parts.of_vertex.begin(), parts.of_vertex.end(), -1) != parts.of_vertex.end())
        throw InputError(source, "parts: not every vertex has a part");
    return parts;
}

InputError missing_shapes_error(const std::string& source, const std::vector<std::string>& missing, int total) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 12; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 12) list += ", ... (" + std::to_string(missing.size() - 12) + " more)";
    return InputError(source, std::to_string(missing.size()) + " of " + std::to_string(total) + " shapes missing: " + list +
                                  " (complete them, or pass --impute)");
}

namespace {

// The dataset's labels from its manifest: persons sorted, expressions in the canonical order; a
// (person, emotion, level) listed twice is an error naming its line.
Dataset labelled_dataset(const std::vector<ManifestRow>& rows, const std::string& manifest_path) {
    std::set<std::string> person_set;
    std::vector<ExpressionLabel> labels;
    std::set<std::pair<std::string, std::string>> seen;
    for (const auto& row : rows) {
        if (!seen.insert({row.person, row.expression.name()}).second)
            throw InputError(manifest_path, row.line, "duplicate shape for person " + row.person + ", " + row.expression.name());
        person_set.insert(row.person);
        if (std::find(labels.begin(), labels.end(), row.expression) == labels.end()) labels.push_back(row.expression);
    }
    std::sort(labels.begin(), labels.end(), expression_order);
    Dataset data;
    data.persons.assign(person_set.begin(), person_set.end());
    data.expressions = labels;
    return data;
}

// Which columns the manifest lists no file for (1), with their names.
std::vector<char> missing_columns(const Dataset& data, const std::vector<ManifestRow>& rows, std::vector<std::string>& names) {
    std::set<std::pair<std::string, std::string>> listed;
    for (const auto& row : rows) listed.insert({row.person, row.expression.name()});
    std::vector<char> missing(static_cast<size_t>(data.person_count()) * data.expression_count(), 0);
    for (int e = 0; e < data.expression_count(); ++e)
        for (int p = 0; p < data.person_count(); ++p) {
            const std::string& person = data.persons[static_cast<size_t>(p)];
            const std::string expression = data.expressions[static_cast<size_t>(e)].name();
            if (listed.count({person, expression})) continue;
            missing[static_cast<size_t>(data.column(p, e))] = 1;
            names.push_back(person + " " + expression);
        }
    return missing;
}

// The shapes and faces from the rows' OBJ files. The first row fixes topology and vertex count;
// the rest, positions only, load in parallel with their face lines' hash checked against the
// first's (the first bad one is the error).
void read_shapes(const std::string& folder, const std::vector<ManifestRow>& rows, Dataset& data) {
    auto column_of = [&](const ManifestRow& row) {
        const int p = static_cast<int>(std::lower_bound(data.persons.begin(), data.persons.end(), row.person) - data.persons.begin());
        const int e =
            static_cast<int>(std::find(data.expressions.begin(), data.expressions.end(), row.expression) - data.expressions.begin());
        return data.column(p, e);
    };
    const std::string first_path = (fs::path(folder) / rows[0].file).string();
    Mesh first = read_obj(first_path);
    const uint64_t topology = first.face_hash;
    data.faces = first.faces;
    const Eigen::Index rows3n = first.positions.size();
    data.shapes.resize(rows3n, static_cast<Eigen::Index>(data.person_count()) * data.expression_count());
    advise_huge_pages(data.shapes.data(), static_cast<size_t>(data.shapes.size()) * sizeof(double));
    data.shapes.setZero();
    data.shapes.col(column_of(rows[0])) = first.positions;
    parallel_for(static_cast<long>(rows.size()) - 1, 8, [&](long i) {
        const auto& row = rows[static_cast<size_t>(i + 1)];
        const std::string path = (fs::path(folder) / row.file).string();
        if (!fs::exists(path)) throw InputError(path, "file not found (listed in manifest.csv line " + std::to_string(row.line) + ")");
        ObjPositions mesh = read_obj_positions(path);
        if (mesh.positions.size() != rows3n)
            throw InputError(path, std::to_string(mesh.positions.size() / 3) + " vertices, expected " + std::to_string(rows3n / 3) +
                                       " as in " + rows[0].file);
        if (mesh.face_hash != topology) throw InputError(path, "faces differ from those of " + rows[0].file + " (another topology)");
        data.shapes.col(column_of(row)) = mesh.positions;
    });
}

}  // namespace

Dataset read_dataset(const std::string& folder, const DatasetReadOptions& options, DatasetReadInfo* info) {
    DatasetReadInfo local_info;
    DatasetReadInfo& report = info ? *info : local_info;
    report = {};
    if (!fs::is_directory(folder)) throw InputError(folder, "dataset folder not found");
    const std::string manifest_path = (fs::path(folder) / "manifest.csv").string();
    std::vector<ManifestRow> rows = read_manifest(manifest_path);
    Dataset data = labelled_dataset(rows, manifest_path);
    std::vector<std::string> missing_names;
    const std::vector<char> missing = missing_columns(data, rows, missing_names);
    if (!missing_names.empty() && !options.impute)
        throw missing_shapes_error(manifest_path, missing_names, static_cast<int>(missing.size()));

    // The cache, when every source is as it was.
    std::vector<std::string> sources = {"manifest.csv", "landmarks.json", "parts.json"};
    for (const auto& row : rows) sources.push_back(row.file);
    const std::string signature = source_signature(folder, sources);
    const bool cacheable = options.use_cache && missing_names.empty();
    if (cacheable) {
        if (std::optional<Dataset> cached = read_dataset_cache(folder, signature, report.cache_note)) {
            report.from_cache = true;
            return std::move(*cached);
        }
    }
    read_shapes(folder, rows, data);
    const std::string landmarks_path = (fs::path(folder) / "landmarks.json").string();
    if (fs::exists(landmarks_path)) data.landmarks = read_landmarks_json(landmarks_path, data.vertex_count());
    const std::string parts_path = (fs::path(folder) / "parts.json").string();
    if (fs::exists(parts_path)) data.parts = parts_from_json(read_file(parts_path), data.vertex_count(), parts_path);
    if (!missing_names.empty()) {
        impute_missing(data, missing);
        for (int e = 0; e < data.expression_count(); ++e)
            for (int p = 0; p < data.person_count(); ++p)
                if (missing[static_cast<size_t>(data.column(p, e))]) report.imputed.push_back({p, e});
    }
    validate_dataset(data, folder);
    if (cacheable) report.cache_written = write_dataset_cache(folder, data, signature);
    return data;
}

namespace {

// Writes the files of a dataset whose shapes `shape_of(column)` gives (labels from `data`).
template <class ShapeOf>
void write_dataset_files(const Dataset& data, const ShapeOf& shape_of, const std::string& folder, Existing existing) {
    std::string manifest = "file,person,emotion,level\n";
    std::vector<std::pair<std::string, Eigen::Index>> jobs;
    std::vector<std::string> paths = {(fs::path(folder) / "manifest.csv").string(), (fs::path(folder) / "landmarks.json").string(),
                                      (fs::path(folder) / "parts.json").string()};
    for (int p = 0; p < data.person_count(); ++p)
        for (int e = 0; e < data.expression_count(); ++e) {
            const auto& label = data.expressions[static_cast<size_t>(e)];
            std::string file = data.persons[static_cast<size_t>(p)] + "_" + label.name() + ".obj";
            manifest += file + "," + data.persons[static_cast<size_t>(p)] + "," + label.emotion + "," + std::to_string(label.level) + "\n";
            paths.push_back((fs::path(folder) / file).string());
            jobs.emplace_back(file, data.column(p, e));
        }
    refuse_existing(paths, existing);  // all or nothing: never half a dataset over another
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) throw InputError(folder, "cannot create folder: " + ec.message());
    // Faces are written to every file so each OBJ opens on its own in other tools.
    parallel_for(static_cast<long>(jobs.size()), 8, [&](long j) {
        const auto& [file, column] = jobs[static_cast<size_t>(j)];
        write_obj((fs::path(folder) / file).string(), shape_of(column), data.faces, existing);
    });
    if (!data.landmarks.empty()) {
        nlohmann::json document = nlohmann::json::object();
        for (const auto& [name, indices] : data.landmarks) document[name] = indices;
        write_file_atomically((fs::path(folder) / "landmarks.json").string(), document.dump(1) + "\n", existing);
    }
    if (!data.parts.empty()) write_file_atomically((fs::path(folder) / "parts.json").string(), parts_to_json(data.parts) + "\n", existing);
    // The manifest goes last: a folder with a manifest is a complete dataset.
    write_file_atomically((fs::path(folder) / "manifest.csv").string(), manifest, existing);
}

}  // namespace

void write_dataset(const Dataset& data, const std::string& folder, Existing existing) {
    validate_dataset(data, folder);
    write_dataset_files(
        data, [&](Eigen::Index column) { return data.shapes.col(column); }, folder, existing);
}

void write_dataset(const FactoredDataset& data, const std::string& folder, Existing existing) {
    validate_dataset(data, folder);
    write_dataset_files(
        data.labels, [&](Eigen::Index column) { return data.shape(column); }, folder, existing);
}

std::vector<std::string> truth_paths(const std::string& folder, const std::vector<std::string>& persons) {
    const fs::path truth = fs::path(folder) / "truth";
    std::vector<std::string> paths;
    for (const std::string& person : persons) paths.push_back((truth / ("apathy_" + person + ".obj")).string());
    paths.push_back((truth / "truth.json").string());
    return paths;
}

void write_truth(const std::string& folder, const std::vector<std::string>& persons, const Eigen::MatrixXd& apathy_shapes,
                 const Eigen::Matrix3Xi& faces, const std::string& truth_json, Existing existing) {
    const std::vector<std::string> paths = truth_paths(folder, persons);
    refuse_existing(paths, existing);
    std::error_code ec;
    fs::create_directories(fs::path(folder) / "truth", ec);
    if (ec) throw InputError((fs::path(folder) / "truth").string(), "cannot create folder: " + ec.message());
    parallel_for(static_cast<long>(persons.size()), 4,
                 [&](long p) { write_obj(paths[static_cast<size_t>(p)], apathy_shapes.col(p), faces, existing); });
    write_file_atomically(paths.back(), truth_json, existing);  // last: the record of a complete truth folder
}

}  // namespace apathy
