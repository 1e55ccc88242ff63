#pragma once
// A small, fully specified random generator (xoshiro256** seeded by splitmix64, ziggurat
// normals) so that generated data are byte-identical across compilers and standard libraries,
// which std::normal_distribution does not promise.
#include <cmath>
#include <cstdint>
#include <cstdlib>

namespace apathy {

class Random {
public:
    explicit Random(uint64_t seed) {
        for (auto& s : state_) {
            seed += 0x9E3779B97F4A7C15ull;
            uint64_t z = seed;
            z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
            z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
            s = z ^ (z >> 31);
        }
    }
    uint64_t next() {
        const uint64_t result = rotl(state_[1] * 5, 7) * 9;
        const uint64_t t = state_[1] << 17;
        state_[2] ^= state_[0];
        state_[3] ^= state_[1];
        state_[1] ^= state_[2];
        state_[0] ^= state_[3];
        state_[2] ^= t;
        state_[3] = rotl(state_[3], 45);
        return result;
    }
    /// Uniform in [0, 1).
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// Standard normal, by Marsaglia and Tsang's ziggurat (128 layers): a table look-up and a
    /// multiply for 98% of draws, which keeps noise on millions of coordinates cheap.
    double normal() {
        const Ziggurat& z = ziggurat();
        for (;;) {
            const auto hz = static_cast<int32_t>(next() >> 32);
            const uint32_t iz = static_cast<uint32_t>(hz) & 127u;
            const double x = hz * z.w[iz];
            if (std::abs(static_cast<int64_t>(hz)) < z.k[iz]) return x;
            if (iz == 0) {  // the tail beyond r
                double tail, y;
                do {
                    tail = -std::log(1 - uniform()) / Ziggurat::r;
                    y = -std::log(1 - uniform());
                } while (y + y < tail * tail);
                return hz > 0 ? Ziggurat::r + tail : -Ziggurat::r - tail;
            }
            if (z.f[iz] + uniform() * (z.f[iz - 1] - z.f[iz]) < std::exp(-0.5 * x * x)) return x;
        }
    }
    double normal(double mean, double sd) { return mean + sd * normal(); }

private:
    struct Ziggurat {
        static constexpr double r = 3.442619855899;
        int64_t k[128];
        double w[128], f[128];
        Ziggurat() {
            const double m1 = 2147483648.0, v = 9.91256303526217e-3;
            double dn = r, tn = r;
            const double q = v / std::exp(-0.5 * dn * dn);
            k[0] = static_cast<int64_t>((dn / q) * m1);
            k[1] = 0;
            w[0] = q / m1;
            w[127] = dn / m1;
            f[0] = 1;
            f[127] = std::exp(-0.5 * dn * dn);
            for (int i = 126; i >= 1; --i) {
                dn = std::sqrt(-2 * std::log(v / dn + std::exp(-0.5 * dn * dn)));
                k[i + 1] = static_cast<int64_t>((dn / tn) * m1);
                tn = dn;
                f[i] = std::exp(-0.5 * dn * dn);
                w[i] = dn / m1;
            }
        }
    };
    static const Ziggurat& ziggurat() {
        static const Ziggurat table;
        return table;
    }
    static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    uint64_t state_[4];
};

}  // namespace apathy
