// splitmix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014), the library's one seeded generator: wherever a
// result must be the same on every platform for a given seed (std::mt19937
// is, but the standard's distributions are not specified bit for bit), the
// random numbers come from here. synth::Rng (synth/rng.h) seeds its
// xoshiro256** state with it; every other stream in lib/src is a SplitMix64.
#ifndef AFM_SRC_COMMON_SPLITMIX64_H
#define AFM_SRC_COMMON_SPLITMIX64_H

#include <cstddef>
#include <cstdint>

namespace afm {

// Advances state and returns the next 64 random bits.
inline uint64_t splitmix64(uint64_t &state) {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// splitmix64 as a hash: the bits the generator would return from state x,
// x itself left alone.
inline uint64_t splitmix64_mix(uint64_t x) { return splitmix64(x); }

// Uniform in [0, 1): the top 53 bits of x as a double's mantissa.
inline double unit53(uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

// A splitmix64 stream: the state starts at seed.
struct SplitMix64 {
    uint64_t state;
    explicit SplitMix64(uint64_t seed) : state(seed) {}
    uint64_t next() { return splitmix64(state); }
    // Uniform in [0, 1), 53 random bits.
    double uniform() { return unit53(next()); }
    // Uniform in [0, n) by the modulo (n small: the bias is below n / 2^64).
    size_t below(size_t n) { return static_cast<size_t>(next() % n); }
};

} // namespace afm

#endif
