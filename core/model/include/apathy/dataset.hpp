#pragma once
// The person x expression shape collection every part of apathy trains on (its files:
// apathy/dataset_io.hpp).
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace apathy {

/// The largest coordinate magnitude any reader accepts (millimetres, or pixels for landmarks),
/// and any synthesised shape may have: far beyond a face or a photo, and small enough that sums
/// of squares over billions of coordinates stay finite. Beyond it is a clear error, not overflow.
constexpr double kMaxCoordinate = 1e7;

/// One expression of the BU-3DFE scheme: "neutral" at level 0, or an emotion at level 1..4.
struct ExpressionLabel {
    std::string emotion;
    int level = 0;
    /// The manifest's label, e.g. "happiness_3", "neutral_0".
    std::string name() const { return emotion + "_" + std::to_string(level); }
    bool is_neutral() const { return emotion == "neutral"; }
    bool operator==(const ExpressionLabel& o) const { return emotion == o.emotion && level == o.level; }
};

/// Parses "happiness_3" / "neutral_0"; throws InputError on anything else.
ExpressionLabel parse_expression_label(const std::string& text);

/// Named sets of landmark vertex indices, e.g. "ibug68", "bu3dfe83".
using LandmarkSets = std::map<std::string, std::vector<int>>;

/// Which part of the head each vertex belongs to (skin, lips, sclera, iris, teeth, ...), so a
/// renderer can give each its own material. Empty when a dataset does not say.
struct VertexParts {
    std::vector<std::string> names;  ///< part names, e.g. "skin", "teeth"
    std::vector<int> of_vertex;      ///< per vertex, an index into names
    bool empty() const { return of_vertex.empty(); }
    /// The vertices of one part (none when the part is absent).
    std::vector<int> vertices_of(const std::string& name) const;
};
/// A texture layout: UVs per triangle corner (seams need more UVs than vertices). Empty when a
/// dataset has none.
struct TextureLayout {
    Eigen::Matrix2Xd uv;       ///< texture coordinates, [0, 1] per tile (u may span several tiles)
    Eigen::Matrix3Xi face_uv;  ///< per triangle, its corners' indices into uv
    bool empty() const { return face_uv.cols() == 0; }
};

/// A complete 3N x P x E shape tensor with its labels.
///
/// Shapes are stored as the columns of a 3N x (P*E) matrix, x,y,z interleaved,
/// column index p + P*e (person fastest). This is the column-major layout of the
/// tensor W_orig of the paper (Sec. II-A) with modes (coordinate, person, expression).
struct Dataset {
    std::vector<std::string> persons;          ///< P person IDs, sorted
    std::vector<ExpressionLabel> expressions;  ///< E labels: neutral first, then emotions by name and level
    Eigen::MatrixXd shapes;                    ///< 3N x (P*E), millimetres
    Eigen::Matrix3Xi faces;                    ///< triangles (0-based), empty for point sets
    LandmarkSets landmarks;                    ///< optional, carried into the model
    VertexParts parts;                         ///< optional, carried into the model
    TextureLayout texture;                     ///< optional (the built-in face's), carried into the model

    int person_count() const { return static_cast<int>(persons.size()); }
    int expression_count() const { return static_cast<int>(expressions.size()); }
    int vertex_count() const { return static_cast<int>(shapes.rows() / 3); }
    Eigen::Index column(int person, int expression) const { return person + static_cast<Eigen::Index>(person_count()) * expression; }
    auto shape(int person, int expression) const { return shapes.col(column(person, expression)); }
};

/// A dataset whose every shape is offset + basis * coefficients.col(p + P*e): what a linear face
/// model (the ICT-FaceKit, the built-in face) generates. It trains without ever forming the
/// 3N x (P*E) shape matrix (train_model), and writes one shape at a time.
struct FactoredDataset {
    Dataset labels;                ///< persons, expressions, faces, landmarks, parts; `shapes` empty
    Eigen::VectorXd offset;        ///< 3N, millimetres
    Eigen::MatrixXd basis;         ///< 3N x K, millimetres per unit coefficient
    Eigen::MatrixXd coefficients;  ///< K x (P*E), in Dataset::column order

    int person_count() const { return labels.person_count(); }
    int expression_count() const { return labels.expression_count(); }
    int vertex_count() const { return static_cast<int>(offset.size() / 3); }
    Eigen::VectorXd shape(Eigen::Index column) const { return offset + basis * coefficients.col(column); }
    Eigen::VectorXd shape(int person, int expression) const { return shape(labels.column(person, expression)); }
    /// The shapes as a dense dataset (3N x P*E doubles: for small cohorts and dense-only code).
    Dataset dense() const;
};

/// Canonical expression order: neutral first, then emotions alphabetically, levels ascending.
bool expression_order(const ExpressionLabel& a, const ExpressionLabel& b);

/// Fills the shapes whose `missing` entry (P x E, person fastest) is true by iterative
/// low-rank reconstruction: start from person mean + expression mean - overall mean, then
/// alternate HOSVD (ranks from the first guess at 99.9% energy in both modes, then fixed) and
/// replacing the missing shapes with the model's reconstruction until they change by less
/// than 1e-6 of the shapes' size.
/// Returns the iterations used.
int impute_missing(Dataset& data, const std::vector<char>& missing, int max_iterations = 100);

/// Fills the missing vertices of partly missing shapes (`missing_vertices[column]`: the vertices a
/// scan lacks, in Dataset::column order; empty for a whole scan) the same way: first the person's
/// mean plus the expression's mean minus the overall mean over the whole scans, then alternating
/// HOSVD at fixed ranks and the reconstruction of the missing rows only. Returns the iterations.
int impute_missing_vertices(Dataset& data, const std::vector<std::vector<int>>& missing_vertices, int max_iterations = 100);

/// Checks shape/label consistency (counts, finite values, landmark range); throws InputError
/// naming `source` when something is off. read_dataset calls it; generators should too.
void validate_dataset(const Dataset& data, const std::string& source);

/// Checks a factored dataset's sizes and values as validate_dataset does a dense one.
void validate_dataset(const FactoredDataset& data, const std::string& source);

}  // namespace apathy
