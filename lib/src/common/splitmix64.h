// splitmix64 (Steele, Lea & Flood 2014), the library's one seeded generator:
// wherever a result must be the same on every platform for a given seed
// (std::mt19937 is, but the standard's distributions are not specified bit
// for bit), the random numbers come from here.
#ifndef AFM_SRC_COMMON_SPLITMIX64_H
#define AFM_SRC_COMMON_SPLITMIX64_H

#include <cstdint>

namespace afm {

// Advances state and returns the next 64 random bits.
inline uint64_t splitmix64(uint64_t &state) {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// Uniform in [0, 1): the top 53 bits of x as a double's mantissa.
inline double unit53(uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

} // namespace afm

#endif
