// The AVX-512 engine of afm_score_poses: blocks of sixteen poses in each of
// four rows (the engine itself is score_simd.inc). The same bits as AVX2.
#include "score/score_impl.h"

#include <algorithm>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>

namespace afm {
namespace score {

bool avx512_available() {
    static const bool ok = __builtin_cpu_supports("avx512f");
    return ok;
}

// The engine's functions are compiled for the instruction set (GCC's pragma;
// clang ignores it and has its own); they run only where the CPU has it.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f")
#endif
namespace avx512_engine {
namespace {
using Vec = __m512;
constexpr int kVec = 16;
inline Vec vzero() { return _mm512_setzero_ps(); }
inline Vec vset1(float x) { return _mm512_set1_ps(x); }
inline Vec vload(const float *p) { return _mm512_loadu_ps(p); }
inline Vec vfma(Vec a, Vec b, Vec c) { return _mm512_fmadd_ps(a, b, c); }
inline Vec vadd(Vec a, Vec b) { return _mm512_add_ps(a, b); }
inline void vstore(float *p, Vec v) { _mm512_storeu_ps(p, v); }
#include "score/score_simd.inc"
} // namespace
// Four rows of sixteen: 16 of the 32 registers accumulate, and each cache
// line of the scene serves four rows.
int rows(const Row &r, int max_rows) {
    switch (max_rows >= 4 ? 4 : max_rows) {
    case 4: score_rows<4, 1>(r); return 4;
    case 3: score_rows<3, 1>(r); return 3;
    case 2: score_rows<2, 1>(r); return 2;
    default: score_rows<1, 2>(r); return 1;
    }
}
} // namespace avx512_engine
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

int score_rows_avx512(const Row &r, int max_rows) { return avx512_engine::rows(r, max_rows); }

} // namespace score
} // namespace afm

#else

namespace afm {
namespace score {
bool avx512_available() { return false; }
int score_rows_avx512(const Row &r, int) {
    score_row_portable(r);
    return 1;
}
} // namespace score
} // namespace afm

#endif
