// No data loss: no command replaces a file without --force (and then nothing at all is written),
// and a run killed at any moment leaves only complete files.
#include "cli_run.hpp"

#include "apathy/cohort.hpp"
#include "apathy/dataset_io.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/model_file.hpp"

#include <spawn.h>
#include <chrono>
#include <csignal>
#include <thread>

extern char** environ;

namespace {
void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
std::string read_text(const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
int files_in(const fs::path& folder) {
    int n = 0;
    for (const auto& entry : fs::recursive_directory_iterator(folder)) n += entry.is_regular_file();
    return n;
}

// A refused run: exit 2, one line naming the existing file and the remedy, the file untouched.
void check_refused(const std::string& arguments, const std::string& existing) {
    CAPTURE(arguments);
    const Run r = run(arguments);
    CHECK(r.code == 2);
    CHECK(line_count(r.err) == 1);
    CHECK(r.err.find(existing + ": already exists, not replaced (--force replaces it)") != std::string::npos);
    CHECK(read_text(existing) == "keep me\n");
}
}  // namespace

TEST_CASE("every command that writes refuses an existing output and writes nothing, unless --force") {
    Workspace w;
    const std::string data = " --data " + w.at("data");

    write_text(w.at("model.npz"), "keep me\n");
    check_refused("train" + data + " --out " + w.at("model.npz"), w.at("model.npz"));
    REQUIRE(run("train" + data + " --out " + w.at("model.npz") + " --force").code == 0);
    CHECK(load_model(w.at("model.npz")).person_count() == 10);

    write_text(w.at("face.obj"), "keep me\n");
    check_refused("synth --model " + w.at("model.npz") + " --person p001 --apathy --out " + w.at("face.obj"), w.at("face.obj"));
    REQUIRE(run("synth --model " + w.at("model.npz") + " --person p001 --apathy --out " + w.at("face.obj") + " --force").code == 0);
    CHECK(read_obj(w.at("face.obj")).vertex_count() == 64);

    // Several outputs: one that exists stops the run before any other is written.
    fs::create_directories(w.at("report"));
    write_text(w.at("report/fig_lambda.png"), "keep me\n");
    check_refused("evaluate" + data + " --experiments lambda --out " + w.at("report"), w.at("report/fig_lambda.png"));
    CHECK(files_in(w.at("report")) == 1);

    fs::create_directories(w.at("cohort/truth"));
    write_text(w.at("cohort/truth/truth.json"), "keep me\n");
    check_refused("demo-data --persons 2 --out " + w.at("cohort"), w.at("cohort/truth/truth.json"));
    CHECK(files_in(w.at("cohort")) == 1);  // no half dataset beside it
    REQUIRE(run("demo-data --persons 2 --force --out " + w.at("cohort")).code == 0);
    CHECK(read_dataset(w.at("cohort")).person_count() == 2);

    write_text(w.at("fit.json"), "keep me\n");
    write_text(w.at("points.pts"), "version: 1\nn_points: 1\n{\n1 2\n}\n");
    check_refused("fit-landmarks --model " + w.at("model.npz") + " --landmarks " + w.at("points.pts") + " --out " + w.at("fit.json"),
                  w.at("fit.json"));
}

TEST_CASE("a run killed at any moment leaves only complete files and never a manifest over a partial dataset") {
    Workspace w;
    const Cohort expected = make_cohort([] {
        CohortSpec spec;
        spec.persons = 4;
        return spec;
    }());
    const int vertices = expected.data.vertex_count();
    int killed_mid_write = 0;  // runs killed with some files written and others not
    // Kill later and later, with SIGKILL and SIGINT in turn, until a run finishes on its own.
    for (int attempt = 0, delay_ms = 20; attempt < 40; ++attempt, delay_ms += 40) {
        const fs::path folder = w.at("killed_" + std::to_string(attempt));
        const std::string cli = APATHY_CLI, out = folder.string();
        const char* argv[] = {cli.c_str(), "demo-data", "--procedural", "--persons", "4", "--out", out.c_str(), nullptr};
        pid_t pid = 0;
        REQUIRE(posix_spawn(&pid, cli.c_str(), nullptr, nullptr, const_cast<char**>(argv), environ) == 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        ::kill(pid, attempt % 2 ? SIGINT : SIGKILL);
        int status = 0;
        ::waitpid(pid, &status, 0);
        const bool finished = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        if (!fs::exists(folder)) continue;
        CAPTURE(delay_ms);
        for (const auto& entry : fs::recursive_directory_iterator(folder)) {
            if (!entry.is_regular_file()) continue;
            const std::string name = entry.path().filename().string();
            CAPTURE(name);
            CHECK(name.find(".tmp") == std::string::npos);
            if (entry.path().extension() == ".obj") CHECK(read_obj(entry.path().string()).vertex_count() == vertices);
        }
        // The manifest is written last: where it exists, the whole dataset reads, shape for shape.
        if (fs::exists(folder / "manifest.csv")) {
            const Dataset d = read_dataset(out);
            CHECK((d.shapes - expected.data.shapes).cwiseAbs().maxCoeff() < 1e-9);
        }
        if (finished) break;
        if (!fs::exists(folder / "manifest.csv") && files_in(folder) > 0) ++killed_mid_write;
    }
    MESSAGE("runs killed part-way through writing: " << killed_mid_write);
    CHECK(killed_mid_write >= 2);
}
