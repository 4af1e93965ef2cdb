// The AVX2 engine of afm_score_poses: blocks of sixteen poses of one row, two
// vectors of eight (the engine itself is score_simd.inc).
#include "score/score_impl.h"

#include <algorithm>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>

namespace afm {
namespace score {

bool avx2_available() {
    static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return ok;
}

// The engine's functions are compiled for the instruction set (GCC's pragma;
// clang ignores it and has its own); they run only where the CPU has it.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,fma"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif
namespace avx2_engine {
namespace {
using Vec = __m256;
constexpr int kVec = 8;
inline Vec vzero() { return _mm256_setzero_ps(); }
inline Vec vset1(float x) { return _mm256_set1_ps(x); }
inline Vec vload(const float *p) { return _mm256_loadu_ps(p); }
inline Vec vfma(Vec a, Vec b, Vec c) { return _mm256_fmadd_ps(a, b, c); }
inline Vec vadd(Vec a, Vec b) { return _mm256_add_ps(a, b); }
inline void vstore(float *p, Vec v) { _mm256_storeu_ps(p, v); }
#include "score/score_simd.inc"
} // namespace
int rows(const Row &r, int) {
    score_rows<1, 2>(r); // 2·4 accumulators of two vectors: half the 16 registers
    return 1;
}
} // namespace avx2_engine
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

int score_rows_avx2(const Row &r, int max_rows) { return avx2_engine::rows(r, max_rows); }

} // namespace score
} // namespace afm

#else // not x86-64: the portable engine only

namespace afm {
namespace score {
bool avx2_available() { return false; }
int score_rows_avx2(const Row &r, int) {
    score_row_portable(r);
    return 1;
}
} // namespace score
} // namespace afm

#endif
