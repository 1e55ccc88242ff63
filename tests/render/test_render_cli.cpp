// apathy-render and apathy-viewer --screenshot as a user runs them.
#include "framebuffer.hpp"
#include "run_command.hpp"

#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace apathy::viewer;
namespace fs = std::filesystem;
using apathy::test::run;
using apathy::test::Run;

namespace {
std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
fs::path workdir() {
    const fs::path d = fs::temp_directory_path() / ("apathy_render_cli_" + std::to_string(::getpid()));
    fs::remove_all(d);  // apathy never replaces a file, so start from nothing
    fs::create_directories(d);
    return d;
}
}  // namespace

TEST_CASE("apathy-render: same options give the same PNG bytes, and grids have one cell per row and column") {
    const fs::path d = workdir();
    const std::string render = APATHY_RENDER;
    REQUIRE(run(render + " --emotion sadness --strength 3 --size 200x150 --out " + (d / "a.png").string()).code == 0);
    REQUIRE(run(render + " --emotion sadness --strength 3 --size 200x150 --out " + (d / "b.png").string()).code == 0);
    CHECK(slurp(d / "a.png") == slurp(d / "b.png"));
    CHECK(read_image((d / "a.png").string()).width == 200);
    REQUIRE(run(render + " --grid emotions --size 60x70 --out " + (d / "fig4.png").string()).code == 0);
    const Image fig4 = read_image((d / "fig4.png").string());
    CHECK(fig4.width == 110 + 9 * 60);  // labels + strengths -2 .. 6
    CHECK(fig4.height == 28 + 6 * 70);  // header + six emotions
    REQUIRE(run(render + " --grid axes --size 60x70 --out " + (d / "fig3.png").string()).code == 0);
    CHECK(read_image((d / "fig3.png").string()).width == 110 + 7 * 60);  // -3 .. +3
    fs::remove_all(d);
}

TEST_CASE("apathy-render: bad input is one line and exit code 2") {
    const fs::path d = workdir();
    const std::string render = APATHY_RENDER;
    std::ofstream(d / "bad.json") << "{\"format\": \"apathy-scene\", \"version\": 1";
    Run r = run(render + " --scene " + (d / "bad.json").string() + " --out " + (d / "x.png").string());
    CHECK(r.code == 2);
    CHECK(r.err.find((d / "bad.json").string() + ": not valid JSON") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    r = run(render + " --emotion joy --strength 1 --out " + (d / "x.png").string());
    CHECK(r.code == 2);
    CHECK(r.err.find("unknown emotion 'joy'") != std::string::npos);
    r = run(render + " --apathy --out /nonexistent-dir/x.png");
    CHECK(r.code == 2);
    CHECK(r.err.find("/nonexistent-dir/x.png: cannot write") != std::string::npos);
    r = run(render + " --apathy --size 10x --out " + (d / "x.png").string());
    CHECK(r.code == 2);
    CHECK(!fs::exists(d / "x.png"));
    fs::remove_all(d);
}

TEST_CASE("apathy-render and apathy-viewer --screenshot never replace a PNG without --force") {
    const fs::path d = workdir();
    const std::string png = (d / "kept.png").string();
    std::ofstream(png) << "keep me";
    for (const std::string& program : {std::string(APATHY_RENDER) + " --apathy", std::string(APATHY_VIEWER)}) {
        const std::string option = program == APATHY_VIEWER ? " --screenshot " : " --out ";
        CAPTURE(program);
        const Run r = run(program + option + png);  // refused before any window or model
        CHECK(r.code == 2);
        CHECK(r.err.find(png + ": already exists, not replaced") != std::string::npos);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
        CHECK(slurp(png) == "keep me");
    }
    REQUIRE(run(std::string(APATHY_RENDER) + " --apathy --size 64x48 --force --out " + png).code == 0);
    CHECK(apathy::read_image(png).width == 64);
    fs::remove_all(d);
}

TEST_CASE("apathy-viewer --screenshot renders the whole window with its panels (under xvfb-run)") {
    if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
        MESSAGE("xvfb-run not installed: skipped");
        return;
    }
    const fs::path d = workdir();
    const Run r = run("xvfb-run -a -s '-screen 0 1280x720x24' " + std::string(APATHY_VIEWER) + " --screenshot " +
                      (d / "window.png").string() + " --frames 2");
    REQUIRE_MESSAGE(r.code == 0, r.err);
    const Image window = read_image((d / "window.png").string());
    CHECK(window.width == 1280);
    CHECK(window.height == 720);
    // The left panel (ImGui's dark window with text) and the face in the middle differ from the
    // 3D background: count distinct colours in a panel strip and skin-coloured pixels mid-window.
    auto at = [&](int x, int y) { return &window.rgba[(static_cast<size_t>(y) * 1280 + x) * 4]; };
    int panel_text = 0, skin = 0;
    for (int y = 40; y < 400; ++y)
        for (int x = 5; x < 320; ++x) panel_text += at(x, y)[0] > 150;
    for (int y = 250; y < 450; ++y)
        for (int x = 540; x < 740; ++x) skin += at(x, y)[0] > 150 && at(x, y)[0] > at(x, y)[2] + 20;
    CHECK(panel_text > 500);
    CHECK(skin > 20000);
    fs::remove_all(d);
}
