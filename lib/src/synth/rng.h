// afm's own random numbers for synthetic rooms: xoshiro256** seeded by
// splitmix64 (Blackman & Vigna). std:: distributions are implementation-
// defined, so a room made with them would differ between standard libraries;
// these give the same stream everywhere.
#ifndef AFM_SRC_SYNTH_RNG_H
#define AFM_SRC_SYNTH_RNG_H

#include "common/splitmix64.h"

#include <cmath>
#include <cstdint>

namespace afm {
namespace synth {

class Rng {
  public:
    // stream separates independent uses of one seed (layout, scan, ...), so
    // that changing how many numbers one stage draws leaves the others alone.
    explicit Rng(uint64_t seed, uint64_t stream = 0) {
        uint64_t x = seed ^ (stream * 0xd1b54a32d192ed03ull);
        for (auto &w : s_)
            w = afm::splitmix64(x);
    }
    uint64_t next() {
        const uint64_t result = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }
    // Uniform in [0, 1), 53 bits.
    double uniform() { return afm::unit53(next()); }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    // Uniform integer in [lo, hi] (hi - lo small; the modulo bias is < 2^-50).
    int range(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<uint64_t>(hi - lo + 1)); }
    bool chance(double p) { return uniform() < p; }
    // Standard normal by Box–Muller (one of the pair; simple beats fast here).
    double normal() {
        double u1 = uniform();
        if (u1 < 1e-300)
            u1 = 1e-300;
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * uniform());
    }

  private:
    static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    uint64_t s_[4];
};

} // namespace synth
} // namespace afm

#endif
