// Start-up targets of the built-in real face (issue "A real human face out of the box"), timed as
// a user meets them, by launching the real programs:
//   the viewer, launched on the default data, to its first frame (drawn, read back, written as
//   a PNG, and the process gone: an upper bound) <= 1.5 s, with a peak resident set <= 500 MB,
//   and to every person's thumbnail <= 2.5 s;
//   `apathy info --data builtin` <= 1.5 s.
// The viewer runs in an Xvfb display the benchmark starts once (Debian's xvfb).
#include <benchmark/benchmark.h>

#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace {

struct Finished {
    double seconds = 0;
    long peak_kib = 0;  ///< the program's peak resident set, as GNU time measured it
    int status = -1;
};

// Runs a program to its end with stdout and stderr discarded, through GNU time (Debian's `time`),
// which reports the program's peak resident set. The program's own wait4 figure would not do: a
// child forked from this process starts with its resident set as high-water mark (gigabytes after
// the training benchmarks), and exec keeps it.
Finished run_program(std::vector<std::string> argv, const std::vector<std::string>& environment = {}) {
    const std::string peak_file = std::filesystem::temp_directory_path() / ("apathy_bench_peak_" + std::to_string(getpid()));
    argv.insert(argv.begin(), {"/usr/bin/time", "--format=%M", "--output=" + peak_file});
    const auto start = std::chrono::steady_clock::now();
    const pid_t child = fork();
    if (child == 0) {
        for (const std::string& e : environment) putenv(const_cast<char*>(e.c_str()));
        freopen("/dev/null", "w", stdout);
        freopen("/dev/null", "w", stderr);
        std::vector<char*> args;
        for (std::string& a : argv) args.push_back(a.data());
        args.push_back(nullptr);
        execvp(args[0], args.data());
        _exit(127);
    }
    Finished f;
    waitpid(child, &f.status, 0);
    f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ifstream(peak_file) >> f.peak_kib;  // kilobytes; 0 (and the target unmet) if time wrote none
    std::filesystem::remove(peak_file);
    return f;
}

// One Xvfb for the whole run, on a display number of its own.
class VirtualDisplay {
public:
    VirtualDisplay() {
        display_ = ":" + std::to_string(90 + getpid() % 100);
        pid_ = fork();
        if (pid_ == 0) {
            freopen("/dev/null", "w", stderr);
            execlp("Xvfb", "Xvfb", display_.c_str(), "-screen", "0", "1280x720x24", "-nolisten", "tcp", static_cast<char*>(nullptr));
            _exit(127);
        }
        const std::string socket = "/tmp/.X11-unix/X" + display_.substr(1);
        for (int i = 0; i < 100 && !std::filesystem::exists(socket); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        ready_ = std::filesystem::exists(socket);
    }
    ~VirtualDisplay() {
        kill(pid_, SIGTERM);
        waitpid(pid_, nullptr, 0);
    }
    bool ready() const { return ready_; }
    std::string environment() const { return "DISPLAY=" + display_; }

private:
    pid_t pid_ = -1;
    std::string display_;
    bool ready_ = false;
};

void report(benchmark::State& state, const Finished& f, double& peak_mib) {
    state.SetIterationTime(f.seconds);
    peak_mib = std::max(peak_mib, static_cast<double>(f.peak_kib) / 1024.0);
    if (!WIFEXITED(f.status) || WEXITSTATUS(f.status) != 0) state.SkipWithError("the program failed");
}

// The viewer launched with --screenshot after `frames` frames (counted from the frame the last
// thumbnail is made, with `after_thumbnails`), timed to the process's end.
void time_viewer_launch(benchmark::State& state, int frames, const char* name, bool after_thumbnails = false) {
    static VirtualDisplay display;
    if (!display.ready()) {
        state.SkipWithError("Xvfb did not start");
        return;
    }
    const std::string shot = std::filesystem::temp_directory_path() / (std::string(name) + "_" + std::to_string(getpid()) + ".png");
    double peak_mib = 0;
    for (auto _ : state) {
        std::filesystem::remove(shot);
        std::vector<std::string> argv = {APATHY_VIEWER_PATH, "--screenshot", shot, "--frames", std::to_string(frames)};
        if (after_thumbnails) argv.push_back("--after-thumbnails");
        report(state, run_program(argv, {display.environment()}), peak_mib);
    }
    std::filesystem::remove(shot);
    state.counters["peak_MiB"] = peak_mib;
}

void BM_viewer_launch_to_first_frame(benchmark::State& state) { time_viewer_launch(state, 1, "apathy_bench_first_frame"); }
BENCHMARK(BM_viewer_launch_to_first_frame)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(5);

// Launch to every person's thumbnail: the viewer makes them for 40 ms a frame from its second
// frame on; the frame after the last is made (the first to show it) is written and the process
// ends (an upper bound). Target: <= 2.5 s.
void BM_viewer_launch_to_thumbnails(benchmark::State& state) { time_viewer_launch(state, 2, "apathy_bench_thumbnails", true); }
BENCHMARK(BM_viewer_launch_to_thumbnails)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(5);

void BM_info_builtin(benchmark::State& state) {
    double peak_mib = 0;
    for (auto _ : state) report(state, run_program({APATHY_CLI_PATH, "info", "--data", "builtin"}), peak_mib);
    state.counters["peak_MiB"] = peak_mib;
}
BENCHMARK(BM_info_builtin)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(5);

}  // namespace
