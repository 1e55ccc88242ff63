#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/model_file.hpp"
#include "apathy/npz.hpp"
#include "apathy/planted.hpp"

#include <doctest/doctest.h>

#include <filesystem>

using namespace apathy;

namespace {
Model small_model() {
    PlantedSpec spec;
    spec.persons = 8;
    spec.grid = 6;
    spec.noise = 0.01;
    Dataset d = make_planted_dataset(spec).data;
    d.landmarks["ibug68"] = {0, 5, 9};
    return train_model(d);
}
void check_rejected(const std::string& bytes, const std::string& fragment) {
    try {
        model_from_bytes(bytes, "m.npz");
        FAIL("accepted a bad model file");
    } catch (const InputError& e) {
        CAPTURE(e.what());
        CHECK(std::string(e.what()).rfind("m.npz: ", 0) == 0);
        CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
}
}  // namespace

TEST_CASE("model save/load round-trips exactly") {
    const Model model = small_model();
    const auto path = (std::filesystem::temp_directory_path() / "apathy_roundtrip.npz").string();
    save_model(model, path);
    const Model loaded = load_model(path);
    CHECK(loaded.persons == model.persons);
    CHECK(loaded.expressions.size() == model.expressions.size());
    CHECK(loaded.hosvd().mean_shape == model.hosvd().mean_shape);
    CHECK(loaded.hosvd().person_basis == model.hosvd().person_basis);
    CHECK(loaded.hosvd().expression_basis == model.hosvd().expression_basis);
    CHECK(loaded.hosvd().projected == model.hosvd().projected);
    CHECK(loaded.hosvd().total_energy == model.hosvd().total_energy);
    CHECK(loaded.faces == model.faces);
    CHECK(loaded.landmarks == model.landmarks);
    CHECK(loaded.star().apathy == model.star().apathy);
    REQUIRE(loaded.star().lines.size() == model.star().lines.size());
    for (size_t k = 0; k < model.star().lines.size(); ++k) {
        CHECK(loaded.star().lines[k].direction == model.star().lines[k].direction);
        CHECK(loaded.star().lines[k].positions == model.star().lines[k].positions);
        CHECK(loaded.star().lines[k].residual == model.star().lines[k].residual);
    }
    CHECK(loaded.pursuit().axes == model.pursuit().axes);
    CHECK(loaded.pursuit().to_axes == model.pursuit().to_axes);
    CHECK(loaded.core_gram() == model.core_gram());
    // Saving the loaded model gives the same bytes.
    CHECK(model_bytes(loaded) == model_bytes(model));
    std::filesystem::remove(path);
}

TEST_CASE("foreign, truncated, corrupt and wrong-version model files are clear errors") {
    const std::string good = model_bytes(small_model());
    check_rejected("hello, I am a text file", "not an apathy model");
    check_rejected("", "not an apathy model");
    check_rejected(good.substr(0, good.size() / 2), "truncated");
    check_rejected(good.substr(0, good.size() - 10), "truncated");
    std::string flipped = good;
    flipped[good.size() / 2] ^= 0x55;
    check_rejected(flipped, "corrupt");
    std::string future = good;
    const size_t at = future.find("\"version\": 1");
    REQUIRE(at != std::string::npos);
    future[at + 11] = '7';  // the CRC no longer matches either; fix it by rewriting the archive
    check_rejected(future, "corrupt");
    // A well-formed archive with another version number.
    NpzWriter writer;
    writer.add_raw("header.json", "{\"format\": \"apathy-model\", \"version\": 7}");
    check_rejected(writer.finish(), "version 7");
    NpzWriter other;
    other.add_raw("header.json", "{\"format\": \"something-else\", \"version\": 1}");
    check_rejected(other.finish(), "not an apathy model");
    // Floats where integers belong, beyond int's range: errors, not casts (found by fuzzing).
    NpzWriter huge_version;
    huge_version.add_raw("header.json", "{\"format\": \"apathy-model\", \"version\": 1e300}");
    check_rejected(huge_version.finish(), "version is not an integer");
    NpzWriter huge_count;
    huge_count.add_raw("header.json",
                       "{\"format\": \"apathy-model\", \"version\": 1, \"persons\": [], \"expressions\": [], \"vertex_count\": 1e300}");
    check_rejected(huge_count.finish(), "vertex_count is not an integer");
    NpzWriter zero_count;
    zero_count.add_raw("header.json",
                       "{\"format\": \"apathy-model\", \"version\": 1, \"persons\": [], \"expressions\": [], \"vertex_count\": 0}");
    check_rejected(zero_count.finish(), "vertex_count is 0, outside 1..1000000000");
    CHECK_THROWS_AS(load_model("/nonexistent/model.npz"), InputError);
}
