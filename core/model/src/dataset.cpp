#include "apathy/dataset.hpp"

#include "apathy/error.hpp"

#include <algorithm>

namespace apathy {

ExpressionLabel parse_expression_label(const std::string& text) {
    size_t cut = text.rfind('_');
    if (cut == std::string::npos || cut == 0 || cut + 1 >= text.size())
        throw InputError("expression label '" + text + "' is not EMOTION_LEVEL (e.g. happiness_3)");
    ExpressionLabel label;
    label.emotion = text.substr(0, cut);
    const std::string digits = text.substr(cut + 1);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) || digits.size() > 3)
        throw InputError("expression label '" + text + "' has no integer level");
    label.level = std::stoi(digits);
    return label;
}

bool expression_order(const ExpressionLabel& a, const ExpressionLabel& b) {
    if (a.is_neutral() != b.is_neutral()) return a.is_neutral();
    if (a.emotion != b.emotion) return a.emotion < b.emotion;
    return a.level < b.level;
}

void validate_dataset(const Dataset& data, const std::string& source) {
    const Eigen::Index expected = static_cast<Eigen::Index>(data.person_count()) * data.expression_count();
    if (data.person_count() == 0 || data.expression_count() == 0) throw InputError(source, "no shapes");
    if (data.shapes.cols() != expected || data.shapes.rows() % 3 != 0 || data.shapes.rows() == 0)
        throw InputError(source, "shape matrix does not match the person and expression counts");
    // One pass over the (large) shapes: a NaN fails the comparison too; the message is sorted out after.
    if (!(data.shapes.array().abs() <= kMaxCoordinate).all()) {
        if (!data.shapes.allFinite()) throw InputError(source, "non-finite coordinate");
        throw InputError(source, "coordinate out of range (|x| <= 1e7)");
    }
    if (data.faces.size() > 0 && (data.faces.minCoeff() < 0 || data.faces.maxCoeff() >= data.vertex_count()))
        throw InputError(source, "face index out of range");
    for (const auto& [name, indices] : data.landmarks)
        for (int i : indices)
            if (i < 0 || i >= data.vertex_count()) throw InputError(source, "landmark '" + name + "' out of range");
    if (!data.texture.empty() && (data.texture.face_uv.cols() != data.faces.cols() || data.texture.face_uv.minCoeff() < 0 ||
                                  data.texture.face_uv.maxCoeff() >= data.texture.uv.cols()))
        throw InputError(source, "texture coordinates do not match the faces");
    if (!data.parts.empty() && static_cast<int>(data.parts.of_vertex.size()) != data.vertex_count())
        throw InputError(source, "parts cover " + std::to_string(data.parts.of_vertex.size()) + " vertices, the shapes have " +
                                     std::to_string(data.vertex_count()));
}

void validate_dataset(const FactoredDataset& data, const std::string& source) {
    const Dataset& l = data.labels;
    const Eigen::Index columns = static_cast<Eigen::Index>(l.person_count()) * l.expression_count();
    if (l.person_count() == 0 || l.expression_count() == 0) throw InputError(source, "no shapes");
    if (data.offset.size() == 0 || data.offset.size() % 3 != 0 || data.basis.rows() != data.offset.size() ||
        data.coefficients.rows() != data.basis.cols() || data.coefficients.cols() != columns)
        throw InputError(source, "factored shapes do not match the person and expression counts");
    if (!data.offset.allFinite() || !data.basis.allFinite() || !data.coefficients.allFinite())
        throw InputError(source, "non-finite coordinate or coefficient");
    Dataset sizes = l;  // labels, faces, landmarks and parts checked against a one-column stand-in
    sizes.persons = {"p"};
    sizes.expressions = {l.expressions.front()};
    sizes.shapes = data.offset;
    validate_dataset(sizes, source);
}

std::vector<int> VertexParts::vertices_of(const std::string& name) const {
    std::vector<int> out;
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) return out;
    const int part = static_cast<int>(it - names.begin());
    for (size_t v = 0; v < of_vertex.size(); ++v)
        if (of_vertex[v] == part) out.push_back(static_cast<int>(v));
    return out;
}

Dataset FactoredDataset::dense() const {
    validate_dataset(*this, "factored dataset");
    Dataset out = labels;
    out.shapes = basis * coefficients;
    out.shapes.colwise() += offset;
    return out;
}

}  // namespace apathy
