#include "progress.hpp"

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

namespace apathy::cli {
namespace {
bool g_line_open = false;  // a terminal line waiting for its newline
}

Progress progress_reporter(bool eta) {
    struct State {
        std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
        std::string step;
        int quarter = -1;
    };
    auto state = std::make_shared<State>();
    const bool terminal = isatty(STDERR_FILENO) == 1;
    return [state, terminal, eta](const std::string& step, int done, int total) {
        if (step == "done") return;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - state->start).count();
        char timing[96] = "";
        if (eta)
            std::snprintf(timing, sizeof timing, ", %.0f s elapsed, ETA %.0f s", elapsed, done > 0 ? elapsed / done * (total - done) : 0.0);
        const int shown = std::min(done + 1, total);
        if (terminal) {
            std::fprintf(stderr, "\r%s: %d of %d%s   ", step.c_str(), shown, total, timing);
            g_line_open = true;
        } else {
            const int quarter = total > 0 ? 4 * done / total : 0;
            if (step == state->step && quarter == state->quarter) return;
            state->step = step;
            state->quarter = quarter;
            std::fprintf(stderr, "%s: %d of %d%s\n", step.c_str(), shown, total, timing);
        }
        std::fflush(stderr);
    };
}

void finish_progress() {
    if (!g_line_open) return;
    std::fprintf(stderr, "\n");
    g_line_open = false;
}

}  // namespace apathy::cli
