#pragma once
// A minimal NumPy .npz archive: a ZIP of .npy arrays (plus raw entries such as a JSON header),
// stored or deflated (as numpy.savez_compressed writes), so that `numpy.load(path)` opens what
// apathy writes without this project.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace apathy {

/// One array as stored: little-endian, with its shape and memory order.
struct NpyArray {
    std::string dtype;  ///< "<f8", "<f4", "<i4", "<i2" or "|u1"
    std::vector<int64_t> shape;
    bool fortran_order = true;
    std::string bytes;  ///< raw element data
    int64_t element_count() const;
    /// Bytes per element of `dtype`, 0 for a dtype apathy does not read.
    static size_t element_size(const std::string& dtype);
};

class NpzWriter {
public:
    /// `deflate`: compress every entry (ZIP method 8, zlib level 9; the same input gives the same
    /// bytes with the same zlib). Stored entries (the default) let a reader skip inflating.
    explicit NpzWriter(bool deflate = false) : deflate_(deflate) {}
    /// Doubles as a Fortran-order array of the given shape (product must equal data size).
    void add(const std::string& name, const double* data, const std::vector<int64_t>& shape);
    void add(const std::string& name, const Eigen::MatrixXd& m) { add(name, m.data(), {m.rows(), m.cols()}); }
    void add(const std::string& name, const Eigen::VectorXd& v) { add(name, v.data(), {v.size()}); }
    /// int32 rows of a 3 x T index matrix as a C-order (T, 3) array.
    void add_triangles(const std::string& name, const Eigen::Matrix3Xi& faces);
    /// Any array as given (its bytes must hold shape's product of dtype elements).
    void add(const std::string& name, const NpyArray& array);
    /// A raw entry (not an array), e.g. "header.json".
    void add_raw(const std::string& name, const std::string& bytes);
    /// The archive's bytes.
    std::string finish() const;

private:
    bool deflate_ = false;
    std::vector<std::pair<std::string, std::string>> entries_;
};

class NpzReader {
public:
    /// Parses an archive; throws InputError naming `source` for a foreign, truncated or corrupt file.
    NpzReader(const std::string& bytes, std::string source);
    bool has(const std::string& name) const { return entries_.count(name) > 0; }
    const std::string& raw(const std::string& name) const;
    NpyArray array(const std::string& name) const;
    /// A float64 array as a matrix: 1-D arrays become a column, 2-D/3-D arrays keep Fortran
    /// layout folded to (first dimension) x (rest). `rows`/`cols` >= 0 are checked.
    Eigen::MatrixXd matrix(const std::string& name, Eigen::Index rows = -1, Eigen::Index cols = -1) const;
    Eigen::VectorXd vector(const std::string& name, Eigen::Index size = -1) const;
    Eigen::Matrix3Xi triangles(const std::string& name) const;

private:
    std::map<std::string, std::string> entries_;
    std::string source_;
};

}  // namespace apathy
