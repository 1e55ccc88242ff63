#include "apathy/npz.hpp"

#include "apathy/error.hpp"
#include "checksums.hpp"

#include <zlib.h>
#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>
#include <sstream>

namespace apathy {
namespace {

// zlib's CRC-32 (the ZIP checksum), several times faster than a byte table on 500 MB caches.
uint32_t crc32(const std::string& data) {
    uLong c = ::crc32(0L, Z_NULL, 0);
    for (size_t at = 0; at < data.size();) {  // zlib takes 32-bit lengths
        const size_t piece = std::min<size_t>(data.size() - at, 1u << 30);
        c = ::crc32(c, reinterpret_cast<const Bytef*>(data.data() + at), static_cast<uInt>(piece));
        at += piece;
    }
    return static_cast<uint32_t>(c);
}

void put16(std::string& out, uint32_t v) {
    out.push_back(static_cast<char>(v & 0xFF));
    out.push_back(static_cast<char>((v >> 8) & 0xFF));
}
void put32(std::string& out, uint32_t v) {
    put16(out, v & 0xFFFF);
    put16(out, v >> 16);
}
uint32_t get16(const std::string& s, size_t at) {
    return static_cast<uint32_t>(static_cast<unsigned char>(s[at])) | static_cast<uint32_t>(static_cast<unsigned char>(s[at + 1])) << 8;
}
uint32_t get32(const std::string& s, size_t at) { return get16(s, at) | get16(s, at + 2) << 16; }

std::string npy_bytes(const std::string& dtype, const std::vector<int64_t>& shape, bool fortran, const void* data, size_t byte_count) {
    std::string dims;
    for (int64_t d : shape) dims += std::to_string(d) + ", ";
    if (shape.size() > 1)
        dims.erase(dims.size() - 2);  // "(n,)" for 1-D, "(a, b)" otherwise
    else if (!shape.empty())
        dims.pop_back();
    std::string header = "{'descr': '" + dtype + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': (" + dims + "), }";
    const size_t unpadded = 10 + header.size() + 1;
    header.append((64 - unpadded % 64) % 64, ' ');
    header.push_back('\n');
    std::string out = "\x93NUMPY";
    out.push_back(1);
    out.push_back(0);
    put16(out, static_cast<uint32_t>(header.size()));
    out += header;
    out.append(static_cast<const char*>(data), byte_count);
    return out;
}

// Raw deflate (no zlib header), as ZIP's method 8 wants.
std::string deflate_bytes(const std::string& data, const std::string& name) {
    z_stream z{};
    if (deflateInit2(&z, 9, Z_DEFLATED, -15, 9, Z_DEFAULT_STRATEGY) != Z_OK) throw Error("zlib: cannot start deflate");
    std::string out(deflateBound(&z, static_cast<uLong>(data.size())), '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    z.avail_in = static_cast<uInt>(data.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    const int status = deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    if (status != Z_STREAM_END) throw Error("zlib: cannot compress entry '" + name + "'");
    return out;
}

std::string inflate_bytes(const std::string& packed, size_t size, const std::string& source, const std::string& name) {
    // Deflate expands at most about 1032:1, so a larger recorded size is a corrupt directory;
    // checking it first keeps a mutated size from allocating gigabytes.
    if (size > 1032 * packed.size() + 64) throw InputError(source, "corrupt archive (entry '" + name + "' claims an impossible size)");
    std::string out(size, '\0');
    z_stream z{};
    if (inflateInit2(&z, -15) != Z_OK) throw Error("zlib: cannot start inflate");
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(packed.data()));
    z.avail_in = static_cast<uInt>(packed.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    const int status = inflate(&z, Z_FINISH);
    const size_t produced = z.total_out;
    inflateEnd(&z);
    if (status != Z_STREAM_END || produced != size)
        throw InputError(source, "corrupt archive (entry '" + name + "' does not inflate to its recorded size)");
    return out;
}

}  // namespace

size_t NpyArray::element_size(const std::string& dtype) {
    if (dtype == "<f8") return 8;
    if (dtype == "<f4" || dtype == "<i4") return 4;
    if (dtype == "<i2") return 2;
    if (dtype == "|u1") return 1;
    return 0;
}

int64_t NpyArray::element_count() const {
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    return n;
}

void NpzWriter::add(const std::string& name, const double* data, const std::vector<int64_t>& shape) {
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    entries_.emplace_back(name + ".npy", npy_bytes("<f8", shape, true, data, static_cast<size_t>(n) * sizeof(double)));
}

void NpzWriter::add_triangles(const std::string& name, const Eigen::Matrix3Xi& faces) {
    static_assert(sizeof(int) == 4, "int32 expected");
    entries_.emplace_back(name + ".npy",
                          npy_bytes("<i4", {faces.cols(), 3}, false, faces.data(), static_cast<size_t>(faces.size()) * sizeof(int)));
}

void NpzWriter::add(const std::string& name, const NpyArray& a) {
    const size_t size = NpyArray::element_size(a.dtype);
    if (size == 0 || a.bytes.size() != static_cast<size_t>(a.element_count()) * size)
        throw Error("npz: array '" + name + "' does not match its dtype and shape");
    entries_.emplace_back(name + ".npy", npy_bytes(a.dtype, a.shape, a.fortran_order, a.bytes.data(), a.bytes.size()));
}

void NpzWriter::add_raw(const std::string& name, const std::string& bytes) { entries_.emplace_back(name, bytes); }

std::string NpzWriter::finish() const {
    std::string out, directory;
    for (const auto& [name, data] : entries_) {
        if (data.size() >= 0xFFFFFFFFull || out.size() >= 0xFFFFFFFFull)
            throw Error("model archive entry '" + name + "' exceeds 4 GB (ZIP64 is not supported)");
        const uint32_t crc = crc32(data), offset = static_cast<uint32_t>(out.size());
        const auto size = static_cast<uint32_t>(data.size());
        const std::string packed = deflate_ ? deflate_bytes(data, name) : std::string();
        const std::string& body = deflate_ ? packed : data;
        const auto packed_size = static_cast<uint32_t>(body.size());
        const uint32_t method = deflate_ ? 8 : 0;
        // Local file header: stored (0) or deflated (8), no data descriptor, fixed 1980-01-01
        // timestamp so that the same model gives the same bytes.
        put32(out, 0x04034b50);
        put16(out, 20);
        put16(out, 0);
        put16(out, method);
        put16(out, 0);
        put16(out, 0x21);
        put32(out, crc);
        put32(out, packed_size);
        put32(out, size);
        put16(out, static_cast<uint32_t>(name.size()));
        put16(out, 0);
        out += name;
        out += body;
        put32(directory, 0x02014b50);
        put16(directory, 20);
        put16(directory, 20);
        put16(directory, 0);
        put16(directory, method);
        put16(directory, 0);
        put16(directory, 0x21);
        put32(directory, crc);
        put32(directory, packed_size);
        put32(directory, size);
        put16(directory, static_cast<uint32_t>(name.size()));
        put16(directory, 0);
        put16(directory, 0);
        put16(directory, 0);
        put16(directory, 0);
        put32(directory, 0);
        put32(directory, offset);
        directory += name;
    }
    const auto directory_offset = static_cast<uint32_t>(out.size());
    out += directory;
    put32(out, 0x06054b50);
    put16(out, 0);
    put16(out, 0);
    put16(out, static_cast<uint32_t>(entries_.size()));
    put16(out, static_cast<uint32_t>(entries_.size()));
    put32(out, static_cast<uint32_t>(directory.size()));
    put32(out, directory_offset);
    put16(out, 0);
    return out;
}

NpzReader::NpzReader(const std::string& bytes, std::string source) : source_(std::move(source)) {
    if (bytes.size() < 4 || get32(bytes, 0) != 0x04034b50) throw InputError(source_, "not an apathy model (not a .npz archive)");
    if (bytes.size() < 22) throw InputError(source_, "truncated model file");
    // The end-of-central-directory record sits in the last 22 bytes (we write no comment).
    size_t end = std::string::npos;
    for (size_t at = bytes.size() - 22 + 1; at-- > 0 && bytes.size() - at <= 22 + 0xFFFF;)
        if (get32(bytes, at) == 0x06054b50) {
            end = at;
            break;
        }
    if (end == std::string::npos) throw InputError(source_, "truncated model file (no ZIP directory)");
    const uint32_t count = get16(bytes, end + 10);
    size_t at = get32(bytes, end + 16);
    for (uint32_t i = 0; i < count; ++i) {
        if (at + 46 > bytes.size() || get32(bytes, at) != 0x02014b50) throw InputError(source_, "corrupt model file (bad ZIP directory)");
        const uint32_t method = get16(bytes, at + 10), crc = get32(bytes, at + 16);
        const uint32_t packed_size = get32(bytes, at + 20), size = get32(bytes, at + 24);
        const uint32_t name_length = get16(bytes, at + 28);
        const uint32_t extra = get16(bytes, at + 30), comment = get16(bytes, at + 32);
        const size_t local = get32(bytes, at + 42);
        if (at + 46 + name_length > bytes.size()) throw InputError(source_, "corrupt model file (bad ZIP directory)");
        const std::string name = bytes.substr(at + 46, name_length);
        if (method != 0 && method != 8)
            throw InputError(source_,
                             "entry '" + name + "' uses ZIP method " + std::to_string(method) + " (only stored and deflated are read)");
        if (method == 0 && packed_size != size) throw InputError(source_, "corrupt model file (bad ZIP directory)");
        if (local + 30 > bytes.size() || get32(bytes, local) != 0x04034b50)
            throw InputError(source_, "corrupt model file (bad entry header)");
        const size_t data_at = local + 30 + get16(bytes, local + 26) + get16(bytes, local + 28);
        if (data_at + packed_size > bytes.size()) throw InputError(source_, "truncated model file (entry '" + name + "')");
        std::string data = bytes.substr(data_at, packed_size);
        if (method == 8) data = inflate_bytes(data, size, source_, name);
        if (!detail::checksum_matches(crc32(data), crc)) throw InputError(source_, "corrupt model file (checksum of '" + name + "')");
        entries_[name] = std::move(data);
        at += 46 + name_length + extra + comment;
    }
}

const std::string& NpzReader::raw(const std::string& name) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) throw InputError(source_, "model file lacks '" + name + "'");
    return it->second;
}

NpyArray NpzReader::array(const std::string& name) const {
    const std::string& data = raw(name + ".npy");
    const std::string where = "array '" + name + "'";
    if (data.size() < 10 || data.compare(0, 6, "\x93NUMPY") != 0 || data[6] != 1)
        throw InputError(source_, where + " is not a version-1 .npy array");
    const size_t header_length = get16(data, 8);
    if (10 + header_length > data.size()) throw InputError(source_, where + " is truncated");
    const std::string header = data.substr(10, header_length);
    NpyArray a;
    auto field = [&](const std::string& key) {
        size_t at = header.find("'" + key + "':");
        if (at == std::string::npos) throw InputError(source_, where + " header lacks " + key);
        return header.substr(at + key.size() + 3);
    };
    std::string descr = field("descr");
    size_t q1 = descr.find('\''), q2 = descr.find('\'', q1 + 1);
    a.dtype = descr.substr(q1 + 1, q2 - q1 - 1);
    a.fortran_order = field("fortran_order").rfind(" True", 0) == 0;
    std::string shape = field("shape");
    shape = shape.substr(shape.find('(') + 1, shape.find(')') - shape.find('(') - 1);
    std::stringstream dims(shape);
    std::string dim;
    const size_t element_size = NpyArray::element_size(a.dtype);
    if (element_size == 0) throw InputError(source_, where + " has unsupported dtype " + a.dtype);
    const size_t payload = data.size() - 10 - header_length;
    size_t elements = 1;
    while (std::getline(dims, dim, ',')) {
        const size_t first = dim.find_first_not_of(' ');
        if (first == std::string::npos) continue;
        const size_t last = dim.find_last_not_of(' ');
        long long value = -1;
        const auto [end, error] = std::from_chars(dim.data() + first, dim.data() + last + 1, value);
        // Every dimension a whole number, and their product no more than the bytes present
        // (checked as it grows, so a mutated shape cannot overflow it; found by fuzzing).
        if (error != std::errc() || end != dim.data() + last + 1 || value < 0) throw InputError(source_, where + " has a malformed shape");
        if (value > 0 && elements > payload / element_size / static_cast<size_t>(value))
            throw InputError(source_, where + " size does not match its shape");
        elements *= static_cast<size_t>(value);
        a.shape.push_back(value);
    }
    a.bytes = data.substr(10 + header_length);
    if (a.bytes.size() != elements * element_size) throw InputError(source_, where + " size does not match its shape");
    return a;
}

Eigen::MatrixXd NpzReader::matrix(const std::string& name, Eigen::Index rows, Eigen::Index cols) const {
    NpyArray a = array(name);
    if (a.dtype != "<f8" || (!a.fortran_order && a.shape.size() > 1) || a.shape.empty())
        throw InputError(source_, "array '" + name + "' is not a Fortran-order float64 array");
    const Eigen::Index r = a.shape[0], c = r == 0 ? 0 : a.element_count() / r;
    if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
        throw InputError(source_, "array '" + name + "' has shape " + std::to_string(r) + "x" + std::to_string(c) + ", expected " +
                                      std::to_string(rows) + "x" + std::to_string(cols));
    Eigen::MatrixXd m(r, c);
    std::memcpy(m.data(), a.bytes.data(), a.bytes.size());
    return m;
}

Eigen::VectorXd NpzReader::vector(const std::string& name, Eigen::Index size) const {
    Eigen::MatrixXd m = matrix(name, size, 1);
    return m.col(0);
}

Eigen::Matrix3Xi NpzReader::triangles(const std::string& name) const {
    NpyArray a = array(name);
    if (a.dtype != "<i4" || a.fortran_order || a.shape.size() != 2 || a.shape[1] != 3)
        throw InputError(source_, "array '" + name + "' is not an int32 (T, 3) array");
    Eigen::Matrix3Xi faces(3, a.shape[0]);
    std::memcpy(faces.data(), a.bytes.data(), a.bytes.size());
    return faces;
}

}  // namespace apathy
