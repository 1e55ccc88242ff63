#pragma once
// Resident-set figures for the memory targets, from /proc/self/status (kB): VmHWM is the peak,
// VmRSS the current.
#include <cstring>
#include <fstream>
#include <string>

namespace apathy::bench {

inline long status_kib(const char* key) {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::strlen(key)));
    return -1;
}
/// Writing 5 to clear_refs resets VmHWM (Linux >= 4.0), so the peak seen after it is the
/// measured step's.
inline void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

}  // namespace apathy::bench
