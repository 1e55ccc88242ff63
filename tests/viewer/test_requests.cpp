// The frame's requests carried out without a window (state/requests.hpp): what a key or a button
// asks goes through one function, so these are the actions the window runs.
#include "requests.hpp"
#include "scene.hpp"

#include "apathy/model_file.hpp"
#include "viewer_fixtures.hpp"

#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace apathy;
using namespace apathy::viewer;
namespace fs = std::filesystem;
using apathy::viewer::testing::fresh_folder;
using apathy::viewer::testing::planted_model;

TEST_CASE("open: a model file, then a scene of it, applied in place, and a bad file is one error and the face is kept") {
    const fs::path dir = fresh_folder("requests_open");
    const auto model = planted_model(5);
    const std::string model_path = (dir / "model.npz").string();
    save_model(*model, model_path);

    AppState s = make_state(planted_model(4), "planted");
    History history;
    Requests requests;
    ExportPaths paths;
    paths.load = model_path;
    requests.load = true;
    apply_edits(s, requests, paths, history, nullptr);
    REQUIRE(s.error.empty());
    CHECK_FALSE(requests.load);
    CHECK(s.model_source == model_path);
    CHECK(s.model->person_count() == 5);
    CHECK(s.status == "opened " + model_path);

    // A scene of this model: its face comes back without reloading the model.
    set_emotion_strength(s, 1, 3.0f);
    select_person(s, 3);
    const std::string scene_path = (dir / "scene.json").string();
    save_scene(s, scene_path);
    const Eigen::VectorXd person = s.person, expression = s.expression;
    const std::shared_ptr<const Model> opened = s.model;
    set_apathy(s);
    select_person(s, 0);
    paths.load = scene_path;
    requests.load = true;
    apply_edits(s, requests, paths, history, nullptr);
    REQUIRE(s.error.empty());
    CHECK(s.model == opened);
    CHECK(s.person == person);
    CHECK(s.expression == expression);

    // A scene that is not JSON: an error naming the file, the face as it was.
    std::ofstream(dir / "broken.json") << "{ not json";
    paths.load = (dir / "broken.json").string();
    requests.load = true;
    apply_edits(s, requests, paths, history, nullptr);
    CHECK(s.error.find("broken.json") != std::string::npos);
    CHECK(s.person == person);
    CHECK(s.model == opened);
}

TEST_CASE("undo and redo requests, from a key or a button alike, step the history, and with nothing to undo the status says so") {
    AppState s = make_state(planted_model(4), "planted");
    History history;
    Requests requests;
    const ExportPaths paths;
    history.commit(s);
    requests.undo = true;
    apply_edits(s, requests, paths, history, nullptr);
    CHECK(s.status == "nothing to undo");
    CHECK_FALSE(requests.undo);

    const Eigen::VectorXd apathy = s.expression;
    set_emotion_strength(s, 0, 2.0f);
    history.commit(s);
    const Eigen::VectorXd happy = s.expression;
    requests.undo = true;
    apply_edits(s, requests, paths, history, nullptr);
    CHECK(s.expression == apathy);
    requests.redo = true;
    apply_edits(s, requests, paths, history, nullptr);
    CHECK(s.expression == happy);
}

TEST_CASE("exports: the mesh under a numbered name, the one-shot requests cleared and the boxes kept, a refused replace says how") {
    const fs::path dir = fresh_folder("requests_exports");
    AppState s = make_state(planted_model(4), "planted");
    Requests requests;
    ExportPaths paths;
    paths.mesh = (dir / "face.obj").string();
    requests.export_obj = requests.gltf_axes = true;
    requests.screenshot_with_ui = false;
    write_exports(s, requests, paths);
    REQUIRE(s.error.empty());
    CHECK(fs::exists(dir / "face-0001.obj"));
    CHECK(s.status == "wrote " + (dir / "face-0001.obj").string());
    CHECK_FALSE(requests.export_obj);
    CHECK(requests.gltf_axes);
    CHECK_FALSE(requests.screenshot_with_ui);

    // With "replace existing files" the name itself is written: where it cannot be, one error.
    paths.replace_existing = true;
    fs::create_directories(dir / "taken.obj");  // a folder where the file would go
    paths.mesh = (dir / "taken.obj").string();
    requests.export_obj = true;
    write_exports(s, requests, paths);
    CHECK_FALSE(s.error.empty());
    CHECK(fs::is_directory(dir / "taken.obj"));

    // A scene that exists, written with the box off, gets the next number (the old one kept).
    s.error.clear();
    paths.replace_existing = false;
    paths.scene = (dir / "scene.json").string();
    requests.save_scene = true;
    write_exports(s, requests, paths);
    requests.save_scene = true;
    write_exports(s, requests, paths);
    CHECK(s.error.empty());
    CHECK(fs::exists(dir / "scene-0001.json"));
    CHECK(fs::exists(dir / "scene-0002.json"));
}

TEST_CASE("a refused replacement's message says which box allows it") {
    const FileExistsError refused("apathy.png");
    CHECK(error_text(refused).find("tick 'replace existing files' in Export") != std::string::npos);
    const InputError other("bad");
    CHECK(error_text(other) == std::string(other.what()));
}
