// The viewer's GL-free additions: undo history, numbered exports, recent files, folder listings,
// and the panels' state following the face (issue "A viewer a person enjoys using").
#include "app_state.hpp"
#include "files.hpp"
#include "history.hpp"

#include "apathy/error.hpp"
#include "viewer_fixtures.hpp"

#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace apathy;
using namespace apathy::viewer;
namespace fs = std::filesystem;
using apathy::viewer::testing::fresh_folder;
using apathy::viewer::testing::planted_model;

namespace {
void touch(const fs::path& p) { std::ofstream(p) << "x"; }

}  // namespace

TEST_CASE("undo and redo walk back and forth over person and expression edits, a model change included") {
    const auto model = planted_model(6);
    AppState s = make_state(model, "planted");
    History history;
    history.commit(s);
    const AppState start = s;
    select_person(s, 3);
    history.commit(s);
    set_emotion_strength(s, 2, 3.5f);
    history.commit(s);
    history.commit(s);  // an unchanged face is not a step
    CHECK(history.undo_steps() == 2);

    REQUIRE(history.undo(s));
    CHECK(s.person_weights[3] == 1);
    CHECK(s.expression == start.expression);
    REQUIRE(history.undo(s));
    CHECK(s.person == start.person);
    CHECK_FALSE(history.undo(s));  // nothing before the first recorded face
    REQUIRE(history.redo(s));
    REQUIRE(history.redo(s));
    CHECK(s.emotion == 2);
    CHECK(s.strength == 3.5f);
    CHECK(s.expression == model->emotion_coefficients(model->star().lines[2].emotion, 3.5));
    CHECK_FALSE(history.redo(s));

    // An edit after an undo drops the redo list; an edit not yet recorded is what undo takes back.
    REQUIRE(history.undo(s));
    CHECK(s.expression == model->apathy_coefficients());
    set_emotion_strength(s, 1, 2.0f);
    CHECK_FALSE(history.redo(s));
    REQUIRE(history.undo(s));
    CHECK(s.expression == model->apathy_coefficients());

    // Opening another model is a step too: undo returns to the first model and its face.
    const auto other = planted_model(4);
    history.commit(s);
    s = make_state(other, "other");
    history.commit(s);
    const uint64_t person_version = s.person_version;
    REQUIRE(history.undo(s));
    CHECK(s.model == model);
    CHECK(s.model_source == "planted");
    CHECK(s.expression == model->apathy_coefficients());
    CHECK(s.person_version != person_version);
}

TEST_CASE("the emotion slider follows the axes and the plot, and the morph's A and B say when they apply") {
    const auto model = planted_model(6);
    AppState s = make_state(model, "planted");
    set_training_expression(s, model->expression_index("fear_3"));
    const float fear_strength = s.strength;
    set_apathy(s);
    CHECK(s.strength == 0);
    // Moving the axes to fear 3's coordinates reads fear at (about) level 3 again.
    const Eigen::VectorXd c = model->expression_to_axes(model->expression_coefficients(model->expression_index("fear_3")));
    for (int k = 0; k < c.size(); ++k) set_axis(s, k, c[k]);
    CHECK(model->star().lines[static_cast<size_t>(s.emotion)].emotion == "fear");
    CHECK(s.strength == doctest::Approx(current_reading(s).strength));
    CHECK(std::abs(s.strength - fear_strength) < 0.5);
    // The plot: a click on a training dot finds it; far from every dot finds none.
    const Eigen::MatrixXd& U3 = model->hosvd().expression_basis;
    const int anger_2 = model->expression_index("anger_2");
    CHECK(training_dot_at(s, 0, 1, U3(anger_2, 0), U3(anger_2, 1), 1e-6, 1e-6) == anger_2);
    CHECK(training_dot_at(s, 0, 1, 1e3, 1e3, 1e-3, 1e-3) == -1);
    set_plot_point(s, 0, 1, U3(anger_2, 0), U3(anger_2, 1));
    CHECK(s.strength == doctest::Approx(current_reading(s).strength));

    morph_persons(s, 1, 4, 0.25f);
    CHECK(shows_morph(s));
    select_person(s, 2);
    CHECK(shows_morph(s));  // a pick is A at t = 0: A names the person shown
    CHECK(s.morph_a == 2);
    set_person_weight(s, 5, 0.3);
    CHECK_FALSE(shows_morph(s));  // a mix is not the A-to-B morph: A and B show "-"
    random_person(s, 7);
    CHECK_FALSE(shows_morph(s));
}

TEST_CASE("reset frames the current face from the front and undoes the pan") {
    AppState s = make_state(planted_model(6), "planted");
    const Camera home = s.camera;
    s.camera.orbit(300, 120);
    s.camera.pan(400, -250, 720);
    s.camera.zoom(-6);
    reset_view(s);
    CHECK(s.camera.yaw == 0);
    CHECK(s.camera.pitch == 0);
    // Framed on the current shape (here the apathy face, close to the mean the start framed).
    CHECK(glm::length(s.camera.target - home.target) < 0.05f * home.scene_radius);
    CHECK(s.camera.distance == doctest::Approx(home.distance).epsilon(0.1));
}

TEST_CASE("exports get new numbered names: one per call, never a replaced file") {
    const fs::path dir = fresh_folder("numbered");
    const std::string base = (dir / "apathy.png").string();
    CHECK(next_numbered_path(base) == (dir / "apathy-0001.png").string());
    touch(dir / "apathy-0007.png");
    touch(dir / "apathy-notanumber.png");
    touch(dir / "other-0042.png");
    CHECK(next_numbered_path(base) == (dir / "apathy-0008.png").string());  // after the highest
    std::vector<std::string> written;
    auto writer = [&](const std::string& path, Existing e) { write_file_atomically(path, "data " + path, e); };
    written.push_back(write_numbered(base, Existing::keep, writer));
    written.push_back(write_numbered(base, Existing::keep, writer));
    CHECK(written[0] == (dir / "apathy-0008.png").string());
    CHECK(written[1] == (dir / "apathy-0009.png").string());
    CHECK(read_file(written[0]) == "data " + written[0]);
    // A name taken meanwhile by someone else: the next number, and their file is kept.
    int calls = 0;
    const std::string raced = write_numbered(base, Existing::keep, [&](const std::string& path, Existing e) {
        if (calls++ == 0) touch(path);  // another process wins the race for this name
        write_file_atomically(path, "mine", e);
    });
    CHECK(raced == (dir / "apathy-0011.png").string());
    CHECK(read_file((dir / "apathy-0010.png").string()) == "x");
    // With "replace existing files" ticked: the name itself.
    CHECK(write_numbered(base, Existing::replace, writer) == base);
    fs::remove_all(dir);
}

TEST_CASE("recent files: newest first, no duplicates, at most ten, kept across sessions, an unwritable store ignored") {
    const fs::path dir = fresh_folder("recent");
    const std::string store = (dir / "config" / "apathy" / "recent.json").string();
    {
        RecentFiles recent(store);
        for (int i = 0; i < 12; ++i) recent.add((dir / ("model" + std::to_string(i) + ".npz")).string());
        recent.add((dir / "model5.npz").string());
        REQUIRE(recent.paths().size() == 10);
        CHECK(recent.paths()[0] == (dir / "model5.npz").string());
        CHECK(recent.paths()[1] == (dir / "model11.npz").string());
    }
    const RecentFiles again(store);
    REQUIRE(again.paths().size() == 10);
    CHECK(again.paths()[0] == (dir / "model5.npz").string());
    std::ofstream(store) << "{not json";
    CHECK(RecentFiles(store).paths().empty());
    RecentFiles nowhere("/proc/apathy-cannot-write-here/recent.json");
    nowhere.add("face.npz");  // no throw: the list lives for this session
    CHECK(nowhere.paths().size() == 1);
    CHECK(fs::path(nowhere.paths()[0]).is_absolute());
    fs::remove_all(dir);
}

TEST_CASE("the file browser lists folders first, then the wanted files, without hidden ones") {
    const fs::path dir = fresh_folder("browse");
    fs::create_directories(dir / "zeta");
    fs::create_directories(dir / "alpha");
    fs::create_directories(dir / ".hidden");
    for (const char* name : {"b.npz", "a.json", "c.obj", ".secret.npz"}) touch(dir / name);
    const auto entries = list_directory(dir.string(), {".npz", ".json"});
    REQUIRE(entries.size() == 4);
    CHECK(entries[0].name == "alpha");
    CHECK(entries[0].is_directory);
    CHECK(entries[1].name == "zeta");
    CHECK(entries[2].name == "a.json");
    CHECK(entries[3].name == "b.npz");
    CHECK(entries[3].bytes == 1);
    CHECK(list_directory(dir.string(), {}).size() == 5);
    CHECK_THROWS_AS(list_directory((dir / "missing").string(), {}), InputError);
    fs::remove_all(dir);
}
