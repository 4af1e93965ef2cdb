// FNV-1a 64: the checksum of afm's own file formats (models, grids). Not
// cryptographic; it catches truncation and flipped bytes, which is its job.
#ifndef AFM_SRC_COMMON_CHECKSUM_H
#define AFM_SRC_COMMON_CHECKSUM_H

#include <cstddef>
#include <cstdint>

namespace afm {

inline uint64_t fnv1a64(const char *p, size_t n, uint64_t h = 0xcbf29ce484222325ull) {
    for (size_t i = 0; i < n; ++i) {
        h ^= static_cast<unsigned char>(p[i]);
        h *= 0x100000001b3ull;
    }
    return h;
}

} // namespace afm

#endif
