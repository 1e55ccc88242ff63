// The binary dataset cache: `.apathy-cache.npz` beside manifest.csv, a NumPy archive (shapes
// as a float64 3N x (P*E) array, faces, and a JSON header with the labels and the sources'
// sizes and modification times). Reused while the sources are unchanged; never trusted blindly.
#include "dataset_cache.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/npz.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace apathy {
namespace fs = std::filesystem;

namespace {
constexpr int kCacheVersion = 1;
}

std::string cache_path(const std::string& folder) { return (fs::path(folder) / ".apathy-cache.npz").string(); }

std::string source_signature(const std::string& folder, const std::vector<std::string>& files) {
    nlohmann::json list = nlohmann::json::array();
    for (const std::string& name : files) {
        const fs::path path = fs::path(folder) / name;
        std::error_code ec;
        const auto size = fs::file_size(path, ec);
        const auto time = fs::last_write_time(path, ec);
        if (ec) {
            list.push_back({name, -1, 0});
            continue;
        }
        list.push_back({name, size, static_cast<long long>(time.time_since_epoch().count())});
    }
    return list.dump();
}

std::optional<Dataset> read_dataset_cache(const std::string& folder, const std::string& signature, std::string& note) {
    const std::string path = cache_path(folder);
    if (!fs::exists(path)) return std::nullopt;
    try {
        const NpzReader npz(read_file(path), path);
        const nlohmann::json header = nlohmann::json::parse(npz.raw("header.json"));
        if (header.at("format") != "apathy-dataset-cache" || header.at("version") != kCacheVersion) {
            note = "cache from another version";
            return std::nullopt;
        }
        if (header.at("sources").dump() != signature) {
            note = "sources changed since the cache was written";
            return std::nullopt;
        }
        Dataset data;
        data.persons = header.at("persons").get<std::vector<std::string>>();
        for (const auto& label : header.at("expressions")) data.expressions.push_back(parse_expression_label(label.get<std::string>()));
        data.landmarks = header.at("landmarks").get<LandmarkSets>();
        data.shapes = npz.matrix("shapes", -1, static_cast<Eigen::Index>(data.persons.size() * data.expressions.size()));
        if (npz.has("faces.npy")) data.faces = npz.triangles("faces");
        validate_dataset(data, path);
        return data;
    } catch (const std::exception& e) {  // corrupt or foreign: rebuild it
        note = std::string("cache unreadable (") + e.what() + ")";
        return std::nullopt;
    }
}

bool write_dataset_cache(const std::string& folder, const Dataset& data, const std::string& signature) {
    try {
        nlohmann::json header;
        header["format"] = "apathy-dataset-cache";
        header["version"] = kCacheVersion;
        header["sources"] = nlohmann::json::parse(signature);
        header["persons"] = data.persons;
        std::vector<std::string> labels;
        for (const auto& e : data.expressions) labels.push_back(e.name());
        header["expressions"] = labels;
        header["landmarks"] = data.landmarks;
        NpzWriter npz;
        npz.add("shapes", data.shapes);
        if (data.faces.cols() > 0) npz.add_triangles("faces", data.faces);
        npz.add_raw("header.json", header.dump());
        write_file_atomically(cache_path(folder), npz.finish());
        return true;
    } catch (const Error&) {
        return false;  // a read-only dataset folder: no cache, and no failure
    }
}

}  // namespace apathy
