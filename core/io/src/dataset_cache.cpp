// The binary dataset cache: `.apathy-cache.npz` beside manifest.csv, a NumPy archive (shapes
// as a float64 3N x (P*E) array, faces, and a JSON header with the labels and the sources'
// sizes and modification times). Reused while the sources are unchanged; never trusted blindly.
#include "dataset_cache.hpp"

#include "checksums.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/dataset_io.hpp"
#include "apathy/error.hpp"
#include "apathy/json_integers.hpp"
#include "apathy/npz.hpp"

#include "apathy/memory.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

namespace apathy {
namespace fs = std::filesystem;

namespace {
constexpr int kCacheVersion = 1;

uint32_t le(const unsigned char* p, int bytes) {
    uint32_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}

// A stored (uncompressed) ZIP read in place with pread: the 500 MB shapes entry goes straight
// into the matrix that keeps it, in one read and one CRC pass. (Reading the file into a string
// and copying entries out cost three fresh 500 MB buffers, whose page faults cost more than the
// copies: slower than parsing the OBJ files.)
// Closes its descriptor however the owner's constructor ends: a StoredZip whose constructor
// throws never runs its destructor (a corrupt cache leaked one descriptor a read until the
// process ran out; found by fuzzing).
struct FileDescriptor {
    int fd;
    explicit FileDescriptor(int fd) : fd(fd) {}
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    ~FileDescriptor() {
        if (fd >= 0) ::close(fd);
    }
    operator int() const { return fd; }
};

class StoredZip {
public:
    explicit StoredZip(const std::string& path) : path_(path), fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
        if (fd_ < 0) throw InputError(path, "cannot open");
        const off_t size = ::lseek(fd_, 0, SEEK_END);
        unsigned char end[22];
        if (size < 22 || !read_at(end, 22, size - 22) || le(end, 4) != 0x06054b50) throw InputError(path, "not a stored ZIP");
        const uint32_t count = le(end + 10, 2), directory_size = le(end + 12, 4), directory_at = le(end + 16, 4);
        if (static_cast<off_t>(directory_at) + static_cast<off_t>(directory_size) > size) throw InputError(path, "bad ZIP directory");
        std::vector<unsigned char> directory(directory_size);
        if (!read_at(directory.data(), directory_size, directory_at)) throw InputError(path, "truncated ZIP directory");
        for (size_t at = 0, i = 0; i < count; ++i) {
            if (at + 46 > directory.size() || le(&directory[at], 4) != 0x02014b50) throw InputError(path, "bad ZIP directory");
            const unsigned char* e = &directory[at];
            const uint32_t name_length = le(e + 28, 2);
            if (le(e + 10, 2) != 0 || at + 46 + name_length > directory.size()) throw InputError(path, "bad ZIP entry");
            Entry entry{le(e + 16, 4), le(e + 20, 4), le(e + 42, 4)};
            // An entry must lie inside the file, or its size would be allocated before the read
            // fails (a mutated size asked for 4 GB; found by fuzzing).
            if (static_cast<off_t>(entry.local) + 30 + static_cast<off_t>(entry.size) > size) throw InputError(path, "bad ZIP entry");
            entries_[std::string(reinterpret_cast<const char*>(e + 46), name_length)] = entry;
            at += 46 + name_length + le(e + 30, 2) + le(e + 32, 2);
        }
    }
    bool has(const std::string& name) const { return entries_.count(name) > 0; }
    std::string read(const std::string& name) {
        const Entry& e = entry(name);
        std::string bytes(e.size, '\0');
        read_data(e, bytes.data(), 0, e.size);
        if (!detail::checksum_matches(
                static_cast<uint32_t>(::crc32(0, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size()))), e.crc))
            throw InputError(path_, "checksum of " + name);
        return bytes;
    }
    /// A float64 Fortran-order 2-D .npy entry, read into `m` (sized from its header).
    void read_matrix(const std::string& name, Eigen::MatrixXd& m) {
        const Entry& e = entry(name);
        std::string head(std::min<uint32_t>(e.size, 256), '\0');
        read_data(e, head.data(), 0, head.size());
        if (head.size() < 10 || head.compare(0, 6, "\x93NUMPY") != 0) throw InputError(path_, name + " is not a .npy array");
        const size_t header_end = 10 + le(reinterpret_cast<const unsigned char*>(head.data()) + 8, 2);
        std::smatch match;
        const std::string header = head.substr(0, std::min(header_end, head.size()));
        if (!std::regex_search(header, match, std::regex("'descr': '<f8', 'fortran_order': True, 'shape': \\(([0-9]+), ([0-9]+)\\)")))
            throw InputError(path_, name + " is not a float64 Fortran-order matrix");
        const Eigen::Index rows = std::stol(match[1]), cols = std::stol(match[2]);
        const size_t capacity = (e.size - std::min<size_t>(e.size, header_end)) / sizeof(double);
        if ((cols > 0 && static_cast<size_t>(rows) > capacity / static_cast<size_t>(cols)) ||  // no overflowing product
            header_end + static_cast<size_t>(rows * cols) * sizeof(double) != e.size)
            throw InputError(path_, name + " has the wrong size");
        m.resize(rows, cols);
        advise_huge_pages(m.data(), static_cast<size_t>(m.size()) * sizeof(double));
        read_data(e, reinterpret_cast<char*>(m.data()), header_end, e.size - header_end);
        uLong crc = ::crc32(0, reinterpret_cast<const Bytef*>(head.data()), static_cast<uInt>(header_end));
        const char* data = reinterpret_cast<const char*>(m.data());
        for (size_t at = 0, total = e.size - header_end; at < total;) {
            const size_t piece = std::min<size_t>(total - at, 1u << 30);
            crc = ::crc32(crc, reinterpret_cast<const Bytef*>(data + at), static_cast<uInt>(piece));
            at += piece;
        }
        if (!detail::checksum_matches(static_cast<uint32_t>(crc), e.crc)) throw InputError(path_, "checksum of " + name);
    }

private:
    struct Entry {
        uint32_t crc, size, local;
    };
    const Entry& entry(const std::string& name) const {
        auto it = entries_.find(name);
        if (it == entries_.end()) throw InputError(path_, "no entry " + name);
        return it->second;
    }
    bool read_at(void* dest, size_t size, off_t at) const {
        for (size_t done = 0; done < size;) {
            const ssize_t n = ::pread(fd_, static_cast<char*>(dest) + done, size - done, at + static_cast<off_t>(done));
            if (n <= 0) return false;
            done += static_cast<size_t>(n);
        }
        return true;
    }
    void read_data(const Entry& e, char* dest, size_t offset, size_t size) const {
        unsigned char local[30];
        if (!read_at(local, 30, e.local) || le(local, 4) != 0x04034b50) throw InputError(path_, "bad ZIP entry header");
        const off_t data_at = e.local + 30 + le(local + 26, 2) + le(local + 28, 2);
        if (!read_at(dest, size, data_at + static_cast<off_t>(offset))) throw InputError(path_, "truncated entry");
    }
    std::string path_;
    FileDescriptor fd_;
    std::map<std::string, Entry> entries_;
};

}  // namespace

bool is_valid_utf8(const std::string& text) {
    // RFC 3629's table: no overlong forms, no surrogates, nothing beyond U+10FFFF (a looser test
    // let 0xF6 through, which JSON refuses; found by fuzzing).
    auto byte = [&](size_t i) { return i < text.size() ? static_cast<unsigned char>(text[i]) : 0u; };
    for (size_t i = 0; i < text.size();) {
        const unsigned c = byte(i);
        int length = 0;
        unsigned second_lo = 0x80, second_hi = 0xBF;
        if (c < 0x80)
            length = 1;
        else if (c >= 0xC2 && c <= 0xDF)
            length = 2;
        else if (c >= 0xE0 && c <= 0xEF)
            length = 3, second_lo = c == 0xE0 ? 0xA0 : 0x80, second_hi = c == 0xED ? 0x9F : 0xBF;
        else if (c >= 0xF0 && c <= 0xF4)
            length = 4, second_lo = c == 0xF0 ? 0x90 : 0x80, second_hi = c == 0xF4 ? 0x8F : 0xBF;
        else
            return false;
        if (length > 1 && (byte(i + 1) < second_lo || byte(i + 1) > second_hi)) return false;
        for (int k = 2; k < length; ++k)
            if (byte(i + static_cast<size_t>(k)) < 0x80 || byte(i + static_cast<size_t>(k)) > 0xBF) return false;
        i += static_cast<size_t>(length);
    }
    return true;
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
        StoredZip zip(path);
        const nlohmann::json header = nlohmann::json::parse(zip.read("header.json"));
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
        for (const auto& [name, indices] : header.at("landmarks").items())  // ranges: validate_dataset below
            data.landmarks[name] = json_int_vector(indices, path, "landmarks." + name);
        zip.read_matrix("shapes.npy", data.shapes);
        if (data.shapes.cols() != static_cast<Eigen::Index>(data.persons.size() * data.expressions.size()))
            throw InputError(path, "shapes do not match the labels");
        if (zip.has("faces.npy")) {  // small: through the general reader
            NpzWriter faces_only;
            faces_only.add_raw("faces.npy", zip.read("faces.npy"));
            data.faces = NpzReader(faces_only.finish(), path).triangles("faces");
        }
        if (header.contains("parts")) data.parts = parts_from_json(header.at("parts").dump(), data.vertex_count(), path);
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
        if (!data.parts.empty()) header["parts"] = nlohmann::json::parse(parts_to_json(data.parts));
        NpzWriter npz;
        npz.add("shapes", data.shapes);
        if (data.faces.cols() > 0) npz.add_triangles("faces", data.faces);
        npz.add_raw("header.json", header.dump());
        // The cache is apathy's own derived file, rebuilt whenever stale: replacing it loses nothing.
        write_file_atomically(cache_path(folder), npz.finish(), Existing::replace);
        return true;
    } catch (const Error&) {
        return false;  // a read-only dataset folder: no cache, and no failure
    }
}

}  // namespace apathy
