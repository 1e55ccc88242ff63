// The `apathy` program end to end on generated data: train, info, synth, fit, and its errors.
#include "cli_run.hpp"

#include "apathy/cohort.hpp"
#include "apathy/dataset.hpp"
#include "apathy/dataset_io.hpp"
#include "apathy/face_detection.hpp"
#include "apathy/face_kit.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/model_file.hpp"
#include "apathy/planted.hpp"
#include "apathy/pts.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

TEST_CASE("train, info, synth and fit end to end") {
    Workspace w;
    const std::string model = w.at("model.npz");
    Run train = run("train --data " + w.at("data") + " --out " + model + " --person-rank 5 --expression-rank 7");
    REQUIRE(train.code == 0);
    CHECK(train.out.find("10 persons x 25 expressions, 64 vertices") != std::string::npos);
    CHECK(fs::exists(model));

    Run info = run("info --model " + model + " --json");
    REQUIRE(info.code == 0);
    const auto j = nlohmann::json::parse(info.out);
    CHECK(j["persons"].size() == 10);
    CHECK(j["expressions"].size() == 25);
    CHECK(j["ranks"]["person"] == 5);
    CHECK(j["ranks"]["expression"] == 7);
    CHECK(j["apathy"].size() == 7);
    CHECK(j["lines"].size() == 6);
    CHECK(j["lines"][3]["emotion"] == "happiness");
    CHECK(j["lines"][3]["residual"].get<double>() < 1e-6);
    CHECK(j["neutral_distance_to_apathy"].get<double>() > 0.01);
    CHECK(j["landmarks"].is_object());
    CHECK(run("info --model " + model).out.find("point of apathy:") != std::string::npos);

    // A training expression reproduces the training shape; apathy reproduces the planted apathy shape.
    REQUIRE(run("synth --model " + model + " --person p003 --expression happiness_3 --out " + w.at("h3.obj")).code == 0);
    const Mesh h3 = read_obj(w.at("h3.obj"));
    CHECK((h3.positions - w.planted.data.shape(3, 15)).cwiseAbs().maxCoeff() < 1e-4);
    CHECK(h3.faces == w.planted.data.faces);
    REQUIRE(run("synth --model " + model + " --person p003 --apathy --out " + w.at("a.obj")).code == 0);
    CHECK((read_obj(w.at("a.obj")).positions - w.planted.apathy_shape(3)).cwiseAbs().maxCoeff() < 1e-4);
    REQUIRE(run("synth --model " + model + " --person-weights p001=0.5,p002=0.5 --emotion surprise --strength 5 --out " + w.at("mix.obj"))
                .code == 0);
    Eigen::VectorXd x_mix = 0.5 * (w.planted.person_factors.row(1) + w.planted.person_factors.row(2)).transpose();
    Eigen::VectorXd y(7);
    y << 1, w.planted.apathy + 5 * w.planted.directions.col(5);
    CHECK((read_obj(w.at("mix.obj")).positions - w.planted.shape(x_mix, y)).cwiseAbs().maxCoeff() < 1e-4);
    REQUIRE(run("synth --model " + model + " --person p000 --axes 0.5,0,0,0,0,0,0 --out " + w.at("ax.obj")).code == 0);

    // Fitting a training shape: the planted label comes back.
    const std::string shape = w.at("data/p004_sadness_2.obj");
    for (const char* method : {"baseline", "prop1", "prop2"}) {
        CAPTURE(method);
        Run fit = run("fit --model " + model + " --shape " + shape + " --method " + method + " --json");
        REQUIRE(fit.code == 0);
        const auto f = nlohmann::json::parse(fit.out);
        CHECK(f["relative_error"].get<double>() < 0.05);
        CHECK(f["u2"].size() == 5);
        CHECK(f["u3"].size() == 7);
        // Every method reads the star the same way (the baseline's free scale does not enter).
        CHECK(f["emotion"] == "sadness");
        CHECK(f["strength"].get<double>() == doctest::Approx(2).epsilon(0.05));
        CHECK(f["clarity"] == "clear");
        CHECK(f["reading"].get<std::string>().rfind("sadness ", 0) == 0);
        CHECK(f["off_star"].get<double>() < 0.3);
        CHECK(f["nearest_lines"].size() == 2);
        if (std::string(method) != "baseline") CHECK(f["nearest_person"] == "p004");
    }
    CHECK(run("info --data builtin").code == 0);
}

TEST_CASE("bad input: one line naming the file, exit code 2") {
    Workspace w;
    const std::string model = w.at("model.npz");
    REQUIRE(run("train --data " + w.at("data") + " --out " + model).code == 0);
    auto expect_bad = [](const Run& r, const std::string& fragment) {
        CAPTURE(r.err);
        CHECK(r.code == 2);
        CHECK(line_count(r.err) == 1);
        CHECK(r.err.find(fragment) != std::string::npos);
    };
    expect_bad(run("train --data " + w.at("nowhere") + " --out " + w.at("m2.npz")), w.at("nowhere") + ": dataset folder not found");
    std::ofstream(w.at("data/p002_fear_4.obj")) << "v 1 2 3\nv 4 nan 6\n";
    expect_bad(run("train --data " + w.at("data") + " --out " + w.at("m2.npz")), w.at("data/p002_fear_4.obj") + ":2:");
    CHECK(!fs::exists(w.at("m2.npz")));
    std::ofstream(w.at("junk.npz")) << "not a model";
    expect_bad(run("info --model " + w.at("junk.npz")), w.at("junk.npz") + ": not an apathy model");
    expect_bad(run("info --model " + w.at("missing.npz")), w.at("missing.npz") + ": cannot open file");
    expect_bad(run("synth --model " + model + " --person p999 --apathy --out " + w.at("x.obj")), "unknown person 'p999'");
    expect_bad(run("synth --model " + model + " --person p001 --expression joy_9 --out " + w.at("x.obj")), "unknown expression 'joy_9'");
    expect_bad(run("synth --model " + model + " --person p001 --emotion joy --strength 1 --out " + w.at("x.obj")), "unknown emotion 'joy'");
    expect_bad(run("synth --model " + model + " --person-weights p001=abc --apathy --out " + w.at("x.obj")), "not a finite number");
    expect_bad(run("synth --model " + model + " --person p001 --apathy --out /nonexistent/dir/x.obj"),
               "/nonexistent/dir/x.obj: cannot write");
    std::ofstream(w.at("small.obj")) << "v 0 0 0\nv 1 1 1\nv 2 2 2\n";
    expect_bad(run("fit --model " + model + " --shape " + w.at("small.obj")), w.at("small.obj") + ": 3 vertices, the model has 64");
    expect_bad(run("fit --model " + model + " --shape " + w.at("none.obj")), w.at("none.obj") + ": file not found");
    expect_bad(run("fit --model " + model + " --shape " + w.at("small.obj") + " --method magic"), "--method");
    expect_bad(run("frobnicate"), "subcommand");
    expect_bad(run("synth --model " + model + " --out x.obj"), "--person");
}

// The ranks, cross-validated by default: the chosen pair is one of those scored, and no pair
// scored lower by more than the parsimony's 2%.
void check_cross_validated_ranks(const nlohmann::json& report) {
    CHECK(report["ranks"]["rule"] == "cv");
    REQUIRE(!report["ranks"]["scores"].empty());
    double best = 1e300, chosen = -1;
    for (const auto& score : report["ranks"]["scores"]) {
        best = std::min(best, score["score"].get<double>());
        if (score["person_rank"] == report["ranks"]["person_rank"] && score["expression_rank"] == report["ranks"]["expression_rank"])
            chosen = score["score"].get<double>();
    }
    CHECK(chosen >= 0);
    CHECK(chosen <= best * 1.02 + 1e-15);
}

// Every figure, as SVG and as a PNG that decodes.
void check_figures(const Workspace& w, const std::vector<std::string>& figures) {
    for (const std::string& stem : figures) {
        std::ifstream svg(w.at("report/" + stem + ".svg"));
        const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
        CHECK_MESSAGE(text.rfind("<svg ", 0) == 0, stem);
        CHECK(text.find("</svg>") != std::string::npos);
        const Image png = read_image(w.at("report/" + stem + ".png"));
        CHECK(png.width >= 600);
    }
}

// The reproduction table on the planted star: exact lines meeting off the neutral, levels evenly
// along them (so level 4 follows from levels 1-3), and no 68 landmarks to fit.
void check_reproduction_table(const nlohmann::json& report, const std::string& markdown_path) {
    const auto& claims = report["reproduction"];
    REQUIRE(claims.size() == 8);
    CHECK(claims[0]["claim"].get<std::string>().rfind("Fig. 1", 0) == 0);
    CHECK(claims[0]["holds"].get<std::string>().rfind("yes", 0) == 0);
    CHECK(claims[1]["holds"].get<std::string>().rfind("yes", 0) == 0);
    CHECK(claims[1]["ours"].get<std::string>().find("off by 0.000") != std::string::npos);
    CHECK(claims[6]["claim"].get<std::string>().rfind("Sec. VII", 0) == 0);
    CHECK(claims[6]["ours"].get<std::string>().find("baseline") != std::string::npos);
    CHECK(claims[7]["holds"] == "not measured");
    std::ifstream md_in(markdown_path);
    const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
    CHECK(md.find("## Reproduction: the paper's claims on this data") != std::string::npos);
}

TEST_CASE("evaluate writes report.json with every figure and report.md") {
    Workspace w;
    const Run r = run("evaluate --data " + w.at("data") + " --out " + w.at("report"));
    REQUIRE(r.code == 0);
    std::ifstream in(w.at("report/report.json"));
    const auto report = nlohmann::json::parse(in);
    for (const char* model : {"baseline", "prop1", "prop2"})
        for (const char* error : {"fit", "person_transfer", "expression_transfer"})
            for (const char* stat : {"mean", "median", "p90"}) CHECK(report["transfer"][model][error][stat].is_number());
    for (const char* rule : {"baseline", "prop1", "prop2", "apathy_angular"}) {
        CHECK(report["classification"][rule]["accuracy"].get<double>() > 1.0 / 7);
        CHECK(report["classification"][rule]["confusion"].size() == 7);
    }
    CHECK(report["transfer"]["prop1"]["expression_transfer"]["mean"].get<double>() <
          report["transfer"]["baseline"]["expression_transfer"]["mean"].get<double>());
    CHECK(fs::exists(w.at("report/report.md")));
    const std::vector<std::string> figures = {"fig1_expression_space", "fig_mode_spectra", "fig5_errors",
                                              "fig_confusion",         "fig_lambda",       "fig_ranks"};
    CHECK(report["figures"].get<std::vector<std::string>>() == figures);
    check_cross_validated_ranks(report);
    CHECK(report["space"]["expression_rank"] == report["ranks"]["expression_rank"]);
    check_figures(w, figures);
    // The space: the full model's star, as `apathy info` would show it.
    CHECK(report["space"]["apathy"].size() == report["space"]["expression_rank"].get<size_t>());
    CHECK(report["space"]["lines"].size() == 6);
    CHECK(report["space"]["expressions"].size() == 25);
    CHECK(report["space"]["neutral_distance_to_apathy"].get<double>() > 0);  // neutral is not apathy
    check_reproduction_table(report, w.at("report/report.md"));
    // Scan difficulty is the built-in cohort's; a folder's scans are what they are.
    auto expect_bad = [](const Run& bad, const std::string& fragment) {
        CAPTURE(bad.err);
        CHECK(bad.code == 2);
        CHECK(line_count(bad.err) == 1);
        CHECK(bad.err.find(fragment) != std::string::npos);
    };
    expect_bad(run("evaluate --data " + w.at("data") + " --out " + w.at("r5") + " --scan-difficulty mild"), "applies to --data builtin");
    expect_bad(run("evaluate --data builtin --out " + w.at("r5") + " --scan-difficulty style=lots"), "style needs a number");
    CHECK(!fs::exists(w.at("r5")));
    expect_bad(run("import ict --facekit " + w.at("nokit") + " --out " + w.at("scans") + " --scan-difficulty holes=3"),
               "holes needs a number in 0..1");
    CHECK(!fs::exists(w.at("scans")));
    expect_bad(run("demo-data --procedural --scan-difficulty mild --out " + w.at("scans")), "the real face's");
    CHECK(!fs::exists(w.at("scans")));
    CHECK(run("evaluate --data " + w.at("data") + " --out " + w.at("r2") + " --experiments magic").code == 2);
    const Run bad_jobs = run("evaluate --data " + w.at("data") + " --out " + w.at("r2") + " --jobs -1");
    CHECK(bad_jobs.code == 2);
    CHECK(bad_jobs.err.find("--jobs") != std::string::npos);
    CHECK(!fs::exists(w.at("r2")));
    REQUIRE(run("evaluate --data " + w.at("data") + " --out " + w.at("r4") + " --experiments space --jobs 1").code == 0);
    std::ifstream space_in(w.at("r4/report.json"));
    const auto space = nlohmann::json::parse(space_in);
    CHECK(space["threads"] == 1);
    CHECK(space["figures"].size() == 3);  // the space, its spectra and the ranks it was trained with
    CHECK(!space.contains("classification"));

    REQUIRE(run("evaluate --data " + w.at("data") + " --out " + w.at("r3") + " --experiments lambda").code == 0);
    std::ifstream lambda_in(w.at("r3/report.json"));
    const auto lambda = nlohmann::json::parse(lambda_in);
    CHECK(lambda["lambda"]["grid"].size() == lambda["lambda"]["expression_transfer_error"].size());
    CHECK(lambda["lambda"]["best"].get<double>() > 0);
    CHECK(!lambda.contains("transfer"));

    // train --lambdas cv stores the chosen weights in the model.
    REQUIRE(run("train --data " + w.at("data") + " --lambdas cv --out " + w.at("cv.npz")).code == 0);
    const auto info = nlohmann::json::parse(run("info --json --model " + w.at("cv.npz")).out);
    CHECK(info["lambdas"]["person_tikhonov"].get<double>() == lambda["lambda"]["best"].get<double>());
}

TEST_CASE("--help on every command, exit code 0") {
    for (const char* command : {"", "train ", "info ", "synth ", "fit ", "demo-data ", "evaluate "}) {
        CAPTURE(command);
        const Run r = run(std::string(command) + "--help");
        CHECK(r.code == 0);
        CHECK(r.out.find("--help") != std::string::npos);
    }
}

TEST_CASE("fit-landmarks: a procedural cohort face seen by a known camera, and every bad input a one-line error") {
    Workspace w;
    const std::string model = w.at("cohort.npz");
    REQUIRE(run("train --data procedural --ranks energy --out " + model).code == 0);  // a model to fit, fast: not the rank search
    const Cohort cohort = make_cohort();
    const Eigen::VectorXd truth = cohort.data.shape(11, 4 * 4);  // expression 16 is happiness_4 (neutral, then 4 levels each)
    REQUIRE(cohort.data.expressions[16].name() == "happiness_4");
    const PhotoCamera camera = PhotoCamera::from_angles(-25, 5, 3, 1.8, {300, 250});
    Eigen::Matrix2Xd points(2, 68);
    const auto& landmarks = cohort.data.landmarks.at("ibug68");
    // As a detector marks them: the jaw points where the silhouette is (core's contour rule, on
    // the cohort's own mean shape), and, for --fixed-contour, the landmark vertices themselves.
    const Model cohort_model = train_model(cohort.data);
    const std::vector<int> seen = visible_landmark_vertices(truth, landmarks, contour_candidates(cohort_model, landmarks), camera);
    Eigen::Matrix2Xd fixed(2, 68);
    for (int i = 0; i < 68; ++i) {
        points.col(i) = camera.project(truth.segment<3>(3 * static_cast<Eigen::Index>(seen[static_cast<size_t>(i)])));
        fixed.col(i) = camera.project(truth.segment<3>(3 * static_cast<Eigen::Index>(landmarks[static_cast<size_t>(i)])));
    }
    std::ofstream(w.at("face.pts")) << pts_text(points);
    std::ofstream(w.at("fixed.pts")) << pts_text(fixed);

    // The points are the cohort's own vertices, so --exact-points (a detector's need the defaults).
    const Run fit = run("fit-landmarks --model " + model + " --landmarks " + w.at("face.pts") + " --slide-contour --exact-points --out " +
                        w.at("r.json") + " --mesh " + w.at("fit.obj") + " --overlay " + w.at("overlay.png") +
                        " --morph-to sadness_4,neutral_0 --frames 4");
    CAPTURE(fit.err);
    REQUIRE(fit.code == 0);
    std::ifstream in(w.at("r.json"));
    const auto r = nlohmann::json::parse(in);
    MESSAGE("yaw " << r["camera"]["yaw_pitch_roll_degrees"][0].get<double>() << " (true -25), reprojection "
                   << r["reprojection_error_px"].get<double>() << " px, " << r["emotion"].get<std::string>() << " at "
                   << r["strength"].get<double>());
    CHECK(std::abs(r["camera"]["yaw_pitch_roll_degrees"][0].get<double>() + 25) < 4);
    CHECK(std::abs(r["camera"]["yaw_pitch_roll_degrees"][1].get<double>() - 5) < 4);
    CHECK(r["emotion"] == "happiness");
    CHECK(r["reprojection_error_px"].get<double>() < 2);
    CHECK(r["person_coefficients"].size() > 0);
    CHECK(r["morph"].size() == 2);
    CHECK(r["morph"][0]["frames"].size() == 4);
    CHECK(read_obj(w.at("fit.obj")).vertex_count() == 7342);
    CHECK(read_obj(r["morph"][1]["frames"][3].get<std::string>()).vertex_count() == 7342);
    const Image overlay = read_image(w.at("overlay.png"));  // no photo: a white canvas holding the points
    CHECK(overlay.width >= static_cast<int>(points.row(0).maxCoeff()));

    REQUIRE(run("fit-landmarks --model " + model + " --landmarks " + w.at("fixed.pts") + " --exact-points --out " + w.at("f.json")).code ==
            0);
    std::ifstream fixed_in(w.at("f.json"));
    const auto f = nlohmann::json::parse(fixed_in);
    CHECK(std::abs(f["camera"]["yaw_pitch_roll_degrees"][0].get<double>() + 25) < 4);
    CHECK(f["emotion"] == "happiness");
    CHECK(f["landmark_vertices"].get<std::vector<int>>() == landmarks);

    auto expect_bad = [](const Run& r, const std::string& fragment) {
        CAPTURE(r.err);
        CHECK(r.code == 2);
        CHECK(line_count(r.err) == 1);
        CHECK(r.err.find(fragment) != std::string::npos);
    };
    std::ofstream(w.at("bad.pts")) << "version: 1\nn_points: 68\n{\n1 2\n3 oops\n";
    expect_bad(run("fit-landmarks --model " + model + " --landmarks " + w.at("bad.pts") + " --out " + w.at("x.json")),
               w.at("bad.pts") + ":5:");
    std::ofstream(w.at("few.pts")) << "version: 1\nn_points: 2\n{\n1 2\n3 4\n}\n";
    expect_bad(run("fit-landmarks --model " + model + " --landmarks " + w.at("few.pts") + " --out " + w.at("x.json")),
               w.at("few.pts") + ": 2 points, the model's ibug68 set has 68");
    expect_bad(
        run("fit-landmarks --model " + model + " --landmarks " + w.at("face.pts") + " --out " + w.at("x.json") + " --morph-to joy_9"),
        "joy_9");
    expect_bad(run("fit-landmarks --model " + model + " --out " + w.at("x.json")), "--landmarks");
    expect_bad(run("fit-landmarks --model " + model + " --landmarks " + w.at("none.pts") + " --out " + w.at("x.json")), w.at("none.pts"));
    // Points that belong to another photo: face.pts lies around (300, 250), off a 100 x 80 photo.
    write_png(Image{100, 80, std::vector<uint8_t>(100 * 80 * 4, 200)}, w.at("small.png"));
    expect_bad(run("fit-landmarks --model " + model + " --image " + w.at("small.png") + " --landmarks " + w.at("face.pts") + " --out " +
                   w.at("x.json")),
               w.at("face.pts") + ": point 1 at (");
    CHECK(!fs::exists(w.at("x.json")));
}

TEST_CASE("fit-landmarks: a face close to the lens gets a pinhole, at a given focal length with --focal-px") {
    Workspace w;
    const std::string model = w.at("cohort.npz");
    REQUIRE(run("train --data procedural --ranks energy --out " + model).code == 0);
    const Cohort cohort = make_cohort();
    const Eigen::VectorXd truth = cohort.data.shape(11, 4 * 4);  // happiness_4
    const auto& landmarks = cohort.data.landmarks.at("ibug68");
    // The model's landmark vertices through a pinhole 400 units from the model's origin.
    PhotoCamera close = PhotoCamera::from_angles(-25, 5, 3, 1.8, {300, 250});
    close.distance = 400;
    Eigen::Matrix2Xd points(2, 68);
    for (int i = 0; i < 68; ++i)
        points.col(i) = close.project(truth.segment<3>(3 * static_cast<Eigen::Index>(landmarks[static_cast<size_t>(i)])));
    std::ofstream(w.at("close.pts")) << pts_text(points);
    const Run pinhole =
        run("fit-landmarks --model " + model + " --landmarks " + w.at("close.pts") + " --exact-points --out " + w.at("c.json"));
    CAPTURE(pinhole.err);
    REQUIRE(pinhole.code == 0);
    CHECK(pinhole.out.find("pinhole at") != std::string::npos);
    std::ifstream close_in(w.at("c.json"));
    const auto c = nlohmann::json::parse(close_in);
    MESSAGE("close-up: " << c["camera"]["distance"].get<double>() << " units (true 400), reprojection "
                         << c["reprojection_error_px"].get<double>() << " px, orthographic "
                         << c["camera"]["orthographic_error_px"].get<double>());
    CHECK(c["camera"]["model"].get<std::string>().rfind("pinhole", 0) == 0);
    CHECK(std::abs(c["camera"]["distance"].get<double>() / 400 - 1) < 0.2);
    CHECK(c["reprojection_error_px"].get<double>() < 0.5 * c["camera"]["orthographic_error_px"].get<double>());
    REQUIRE(run("fit-landmarks --model " + model + " --landmarks " + w.at("close.pts") + " --exact-points --focal-px 720 --out " +
                w.at("g.json"))
                .code == 0);
    std::ifstream given_in(w.at("g.json"));
    CHECK(nlohmann::json::parse(given_in)["camera"]["focal_px"].get<double>() == doctest::Approx(720));
    const Run bad = run("fit-landmarks --model " + model + " --landmarks " + w.at("close.pts") +
                        " --camera orthographic --focal-px 720 --out " + w.at("x.json"));
    CHECK(bad.code == 2);
    CHECK(line_count(bad.err) == 1);
    CHECK(bad.err.find("a focal length is given for the orthographic camera") != std::string::npos);
    CHECK(!fs::exists(w.at("x.json")));
}

TEST_CASE(
    "import ict: a folder that is not a kit and a recipe naming a missing shape exit 2 with one line, a kit imports and trains twice") {
    Workspace w;
    const Run not_kit = run("import ict --facekit " + w.at("nowhere") + " --out " + w.at("ict"));
    CHECK(not_kit.code == 2);
    CHECK(line_count(not_kit.err) == 1);
    CHECK(not_kit.err.find(w.at("nowhere") + ": not an ICT-FaceKit checkout") != std::string::npos);
    const char* kit = std::getenv("ICT_FACEKIT_DIR");
    if (!kit || !*kit) {
        MESSAGE("skipped the kit part: set ICT_FACEKIT_DIR to an ICT-FaceKit checkout");
        return;
    }
    std::ofstream(w.at("recipe.json"))
        << R"({"units": {"AU12": {"mouthGrin_L": 1}}, "emotions": {"anger": {"AU12": 1}, "disgust": {"AU12": 1},
        "fear": {"AU12": 1}, "happiness": {"AU12": 1}, "sadness": {"AU12": 1}, "surprise": {"AU12": 1}}})";
    const Run bad =
        run(std::string("import ict --facekit ") + kit + " --out " + w.at("ict") + " --persons 2 --recipe " + w.at("recipe.json"));
    CHECK(bad.code == 2);
    CHECK(line_count(bad.err) == 1);
    CHECK(bad.err.find(w.at("recipe.json") + ": names shape 'mouthGrin_L'") != std::string::npos);
    CHECK(!fs::exists(w.at("ict")));

    REQUIRE(run(std::string("import ict --facekit ") + kit + " --out " + w.at("ict") + " --persons 5").code == 0);
    CHECK(fs::exists(w.at("ict/truth/truth.json")));
    CHECK(fs::exists(w.at("ict/truth/apathy_p004.obj")));
    const Run first = run("train --data " + w.at("ict") + " --out " + w.at("ict.npz"));
    REQUIRE(first.code == 0);
    CHECK(first.out.find("5 persons x 25 expressions, 9409 vertices") != std::string::npos);
    CHECK(first.out.find("from its cache") == std::string::npos);
    const Run second = run("train --data " + w.at("ict") + " --out " + w.at("ict2.npz"));
    REQUIRE(second.code == 0);
    CHECK(second.out.find("read " + w.at("ict") + " from its cache") != std::string::npos);
    const auto info = nlohmann::json::parse(run("info --json --model " + w.at("ict2.npz")).out);
    CHECK(info["landmarks"]["ibug68"].size() == 68);
}

TEST_CASE("demo-data writes the real face with its parts and truth, and a model trained on the files keeps the parts") {
    Workspace w;
    const std::string folder = w.at("real");
    const Run demo = run("demo-data --persons 3 --out " + folder);
    CAPTURE(demo.err);
    REQUIRE(demo.code == 0);
    CHECK(demo.out.find("3 persons x 25 expressions (24591 vertices)") != std::string::npos);
    const apathy::Dataset data = apathy::read_dataset(folder);
    const apathy::IctCohort expected = apathy::builtin_cohort(3);
    CHECK(data.vertex_count() == 24591);
    CHECK((data.shapes - expected.data.dense().shapes).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(data.landmarks.at("ibug68") == apathy::builtin_face().landmarks);
    CHECK(data.parts.of_vertex == apathy::builtin_face().parts.of_vertex);
    CHECK(data.parts.names == apathy::builtin_face().parts.names);
    const apathy::Mesh truth = apathy::read_obj(folder + "/truth/apathy_p002.obj");
    CHECK((truth.positions - expected.apathy_shape(2)).cwiseAbs().maxCoeff() < 1e-9);
    std::ifstream in(folder + "/truth/truth.json");
    const auto j = nlohmann::json::parse(in);
    CHECK(j["persons"].size() == 3);
    CHECK(j["region"] == "head");
    CHECK(j["persons"][0]["identity"].size() == 20);

    const Run train = run("train --data " + folder + " --out " + w.at("real.npz"));
    REQUIRE(train.code == 0);
    const Run info = run("info --model " + w.at("real.npz") + " --json");
    REQUIRE(info.code == 0);
    CHECK(nlohmann::json::parse(info.out)["vertex_count"] == 24591);
    CHECK(apathy::load_model(w.at("real.npz")).parts.of_vertex == apathy::builtin_face().parts.of_vertex);
    const Run procedural = run("demo-data --procedural --persons 2 --out " + w.at("procedural"));
    REQUIRE(procedural.code == 0);
    CHECK(apathy::read_dataset(w.at("procedural")).vertex_count() == apathy::make_cohort().data.vertex_count());
}

TEST_CASE("the shape predictor is read where APATHY_DLIB_PREDICTOR says: a missing one is a one-line error naming it") {
    const std::string photo = "/usr/share/doc/libdlib19.1/examples/faces/2008_002470.jpg";
    if (!face_detection_available() || !fs::exists(photo)) {
        MESSAGE("skipped: this build has no dlib, or Debian's libdlib19.1 example photos are missing");
        return;
    }
    const fs::path dir = fs::temp_directory_path() / unique("apathy_predictor");
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string missing = (dir / "no-such-predictor.dat").string();
    ::setenv("APATHY_DLIB_PREDICTOR", missing.c_str(), 1);
    const Run r = run("fit-landmarks --data procedural --image " + photo + " --out " + (dir / "fit.json").string());
    ::unsetenv("APATHY_DLIB_PREDICTOR");
    CHECK(r.code == 2);
    CHECK(line_count(r.err) == 1);
    CHECK(r.err.find(missing) != std::string::npos);
    CHECK(r.err.find("shape predictor not found") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "fit.json"));
    fs::remove_all(dir);
}
