#include "apathy/model_file.hpp"
#include "apathy/dataset_io.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/json_integers.hpp"
#include "apathy/npz.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace apathy {
using nlohmann::json;

namespace {

json rank_reason_json(const RankReason& reason) {
    json scores = json::array();
    for (const RankScore& s : reason.scores) {
        json score = {{"person_rank", s.person_rank}, {"expression_rank", s.expression_rank}};
        for (const auto& [name, value] : named_figures(s)) score[name] = value;
        scores.push_back(score);
    }
    return {{"rule", reason.rule}, {"summary", reason.summary}, {"scores", scores}};
}

RankReason rank_reason_from_json(const json& j, const std::string& source) {
    RankReason reason;
    reason.rule = j.at("rule").get<std::string>();
    reason.summary = j.at("summary").get<std::string>();
    // Figures a file's version did not write read as 0 (apathy_spread, person_residual before the
    // rank rule of issue 25; the fitted ones after it).
    for (const json& s : j.at("scores"))
        reason.scores.push_back({static_cast<int>(json_integer(s.at("person_rank"), source, "rank_choice.person_rank", 0)),
                                 static_cast<int>(json_integer(s.at("expression_rank"), source, "rank_choice.expression_rank", 0)),
                                 s.value("expression_transfer", 0.0), s.value("person_transfer", 0.0), s.value("centroid_error", 0.0),
                                 s.value("star_error", 0.0), s.value("star_transfer", 0.0), s.value("score", 0.0),
                                 s.value("apathy_spread", 0.0), s.value("person_residual", 0.0)});
    return reason;
}

}  // namespace

std::string model_bytes(const Model& model) {
    const Hosvd& h = model.hosvd();
    json header;
    header["format"] = "apathy-model";
    header["version"] = kModelFormatVersion;
    header["persons"] = model.persons;
    json expressions = json::array();
    for (const auto& e : model.expressions) expressions.push_back(e.name());
    header["expressions"] = expressions;
    header["vertex_count"] = model.vertex_count();
    header["person_rank"] = model.person_rank();
    header["expression_rank"] = model.expression_rank();
    header["total_energy"] = h.total_energy;
    header["lambdas"] = {{"person_tikhonov", model.lambdas.person_tikhonov},
                         {"person_sum", model.lambdas.person_sum},
                         {"expression_tikhonov", model.lambdas.expression_tikhonov},
                         {"expression_sum", model.lambdas.expression_sum}};
    json landmarks = json::object();
    for (const auto& [name, indices] : model.landmarks) landmarks[name] = indices;
    header["landmarks"] = landmarks;
    if (!model.parts.empty()) header["parts"] = json::parse(parts_to_json(model.parts));
    json star;
    star["available"] = model.star().available;
    star["iterations"] = model.star().iterations;
    star["residual"] = model.star().residual;
    star["neutral_threshold"] = model.star().neutral_threshold;
    json lines = json::array();
    for (const auto& line : model.star().lines)
        lines.push_back({{"emotion", line.emotion},
                         {"expressions", line.expressions},
                         {"levels", line.levels},
                         {"positions", line.positions},
                         {"residual", line.residual}});
    star["lines"] = lines;
    header["star"] = star;
    header["pursuit_sweeps"] = model.pursuit().sweeps;
    header["rank_choice"] = rank_reason_json(model.rank_reason);

    NpzWriter npz;
    npz.add_raw("header.json", header.dump(1) + "\n");
    npz.add("mean_shape", h.mean_shape);
    npz.add("person_basis", h.person_basis);
    npz.add("expression_basis", h.expression_basis);
    // M as a (3N, L2, L3) Fortran array: core[:, l2, l3] is one basis shape.
    npz.add("core", h.projected.data(), {h.projected.rows(), h.person_rank(), h.expression_rank()});
    npz.add("person_spectrum", h.person_spectrum);
    npz.add("expression_spectrum", h.expression_spectrum);
    npz.add_triangles("faces", model.faces);
    if (!model.texture.empty()) {
        npz.add("uv", Eigen::MatrixXd(model.texture.uv));
        npz.add_triangles("face_uv", model.texture.face_uv);
    }
    if (model.star().available) {
        npz.add("apathy", model.star().apathy);
        Eigen::MatrixXd directions(static_cast<Eigen::Index>(model.star().lines.size()), model.expression_rank());
        for (size_t k = 0; k < model.star().lines.size(); ++k)
            directions.row(static_cast<Eigen::Index>(k)) = model.star().lines[k].direction.transpose();
        npz.add("line_directions", directions);
    }
    if (model.pursuit().axes.size() > 0) {
        npz.add("pursuit_axes", model.pursuit().axes);
        npz.add("pursuit_to_axes", model.pursuit().to_axes);
        npz.add("pursuit_kurtosis", model.pursuit().kurtosis);
        npz.add("pursuit_moment_eigenvalues", model.pursuit().moment_eigenvalues);
    }
    return npz.finish();
}

Model model_from_bytes(const std::string& bytes, const std::string& source) {
    NpzReader npz(bytes, source);
    if (!npz.has("header.json")) throw InputError(source, "not an apathy model (no header.json)");
    json header;
    try {
        header = json::parse(npz.raw("header.json"));
    } catch (const json::exception&) {
        throw InputError(source, "corrupt model header (not JSON)");
    }
    Model model;
    try {  // every header access: a field of the wrong type is json::type_error (found by fuzzing)
        if (!header.is_object() || header.value("format", "") != "apathy-model")
            throw InputError(source, "not an apathy model (header format is not 'apathy-model')");
        const long long version = json_integer_or(header, "version", -1, source);
        if (version != kModelFormatVersion)
            throw InputError(source, "model format version " + std::to_string(version) + "; this build reads version " +
                                         std::to_string(kModelFormatVersion));
        model.persons = header.at("persons").get<std::vector<std::string>>();
        for (const auto& e : header.at("expressions")) model.expressions.push_back(parse_expression_label(e.get<std::string>()));
        const Eigen::Index P = model.person_count(), E = model.expression_count();
        const Eigen::Index vertices = json_integer(header.at("vertex_count"), source, "vertex_count", 1, 1'000'000'000);
        const Eigen::Index n3 = 3 * vertices;
        const Eigen::Index L2 = json_integer(header.at("person_rank"), source, "person_rank");
        const Eigen::Index L3 = json_integer(header.at("expression_rank"), source, "expression_rank");
        Hosvd h;
        h.total_energy = header.at("total_energy").get<double>();
        h.mean_shape = npz.vector("mean_shape", n3);
        h.person_basis = npz.matrix("person_basis", P, L2);
        h.expression_basis = npz.matrix("expression_basis", E, L3);
        h.projected = npz.matrix("core", n3, L2 * L3);
        h.person_spectrum = npz.vector("person_spectrum", P);
        h.expression_spectrum = npz.vector("expression_spectrum", E);
        model.set_hosvd(std::move(h));
        model.faces = npz.triangles("faces");
        if (model.faces.size() > 0 && (model.faces.minCoeff() < 0 || model.faces.maxCoeff() >= n3 / 3))
            throw InputError(source, "face index out of range");
        const json& l = header.at("lambdas");
        model.lambdas = {l.at("person_tikhonov").get<double>(), l.at("person_sum").get<double>(), l.at("expression_tikhonov").get<double>(),
                         l.at("expression_sum").get<double>()};
        for (auto it = header.at("landmarks").begin(); it != header.at("landmarks").end(); ++it) {
            model.landmarks[it.key()] = json_int_vector(it.value(), source, "landmarks." + it.key(), 0, static_cast<int>(n3 / 3 - 1));
        }
        if (npz.has("face_uv.npy")) {
            model.texture.uv = npz.matrix("uv", 2);
            model.texture.face_uv = npz.triangles("face_uv");
            if (model.texture.face_uv.cols() != model.faces.cols() ||
                (model.texture.face_uv.size() > 0 &&
                 (model.texture.face_uv.minCoeff() < 0 || model.texture.face_uv.maxCoeff() >= model.texture.uv.cols())))
                throw InputError(source, "face_uv does not match the faces and uv");
            if (!model.texture.uv.allFinite()) throw InputError(source, "uv holds non-finite numbers");
        }
        if (header.contains("parts")) model.parts = parts_from_json(header.at("parts").dump(), static_cast<int>(n3 / 3), source);
        const json& star = header.at("star");
        StarStructure loaded_star;
        PursuitBasis loaded_pursuit;
        loaded_star.available = star.at("available").get<bool>();
        loaded_star.iterations = static_cast<int>(json_integer(star.at("iterations"), source, "star.iterations"));
        loaded_star.residual = star.at("residual").get<double>();
        // Files from before the readings (issue 25) have none: the default.
        loaded_star.neutral_threshold = star.value("neutral_threshold", kDefaultNeutralThreshold);
        if (!std::isfinite(loaded_star.neutral_threshold) || loaded_star.neutral_threshold < 0)
            throw InputError(source, "corrupt model header: star.neutral_threshold must be a non-negative number");
        if (loaded_star.available) {
            loaded_star.apathy = npz.vector("apathy", L3);
            const Eigen::MatrixXd directions = npz.matrix("line_directions", static_cast<Eigen::Index>(star.at("lines").size()), L3);
            Eigen::Index k = 0;
            for (const auto& entry : star.at("lines")) {
                EmotionLine line;
                line.emotion = entry.at("emotion").get<std::string>();
                line.expressions = json_int_vector(entry.at("expressions"), source, "star.lines.expressions");
                line.levels = json_int_vector(entry.at("levels"), source, "star.lines.levels");
                line.positions = entry.at("positions").get<std::vector<double>>();
                line.residual = entry.at("residual").get<double>();
                for (int j : line.expressions)
                    if (j < 0 || j >= E) throw InputError(source, "emotion line refers to a missing expression");
                if (line.levels.size() != line.expressions.size() || line.positions.size() != line.expressions.size())
                    throw InputError(source, "emotion line '" + line.emotion + "' is inconsistent");
                line.direction = directions.row(k++).transpose();
                loaded_star.lines.push_back(line);
            }
        }
        if (npz.has("pursuit_axes.npy")) {
            loaded_pursuit.axes = npz.matrix("pursuit_axes", L3, L3);
            loaded_pursuit.to_axes = npz.matrix("pursuit_to_axes", L3, L3);
            loaded_pursuit.kurtosis = npz.vector("pursuit_kurtosis", L3);
            loaded_pursuit.moment_eigenvalues = npz.vector("pursuit_moment_eigenvalues", L3 * L3);
            loaded_pursuit.sweeps = static_cast<int>(json_integer_or(header, "pursuit_sweeps", 0, source));
        }
        model.set_star(std::move(loaded_star), std::move(loaded_pursuit));
        // Optional: a model written before ranks were cross-validated says nothing of its choice.
        if (header.contains("rank_choice"))
            model.rank_reason = rank_reason_from_json(header.at("rank_choice"), source);
        else
            model.rank_reason = {"unknown", "the model file does not say how its ranks were chosen", {}};
    } catch (const json::exception& e) {
        throw InputError(source, std::string("corrupt model header: ") + e.what());
    }
    return model;
}

void save_model(const Model& model, const std::string& path, Existing existing) {
    write_file_atomically(path, model_bytes(model), existing);
}

Model load_model(const std::string& path) { return model_from_bytes(read_file(path), path); }

}  // namespace apathy
