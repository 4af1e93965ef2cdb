// The dense multiply-add yardstick (dense_fma.h).
#include "dense_fma.h"

#include <immintrin.h>

#include <thread>
#include <vector>

namespace afm_bench {

namespace {

// A round is kSteps steps of kChains independent chains, each one vector
// wide, over 4 KiB that stays in L1: kSteps · kChains · lanes multiply-adds.
constexpr int kSteps = 8;
constexpr int kChains = 8;

// AVX2: 8 lanes.
__attribute__((target("avx2,fma"), noinline)) float dense_fma_1(uint64_t macs, const float *x) {
    __m256 acc[kChains];
    for (auto &a : acc)
        a = _mm256_setzero_ps();
    const __m256 w = _mm256_set1_ps(0.999f);
    const uint64_t rounds = macs / (kSteps * kChains * 8);
    for (uint64_t r = 0; r < rounds; ++r)
        for (int i = 0; i < kSteps; ++i)
            for (int a = 0; a < kChains; ++a)
                acc[a] = _mm256_fmadd_ps(w, _mm256_loadu_ps(x + 8 * (i * kChains + a)), acc[a]);
    __m256 s = acc[0];
    for (int a = 1; a < kChains; ++a)
        s = _mm256_add_ps(s, acc[a]);
    alignas(32) float lanes[8];
    _mm256_store_ps(lanes, s);
    return lanes[0];
}

// The same with 16-wide vectors where the CPU has AVX-512: the yardstick is
// the machine's peak, whichever instruction set reaches it (the scorer uses
// AVX-512 there too).
__attribute__((target("avx512f"), noinline)) float dense_fma_512(uint64_t macs, const float *x) {
    __m512 acc[kChains];
    for (auto &a : acc)
        a = _mm512_setzero_ps();
    const __m512 w = _mm512_set1_ps(0.999f);
    const uint64_t rounds = macs / (kSteps * kChains * 16);
    for (uint64_t r = 0; r < rounds; ++r)
        for (int i = 0; i < kSteps; ++i)
            for (int a = 0; a < kChains; ++a)
                acc[a] = _mm512_fmadd_ps(w, _mm512_loadu_ps(x + 16 * (i * kChains + a)), acc[a]);
    __m512 s = acc[0];
    for (int a = 1; a < kChains; ++a)
        s = _mm512_add_ps(s, acc[a]);
    alignas(64) float lanes[16]; // not _mm512_reduce_add_ps: GCC 12 warns inside it
    _mm512_store_ps(lanes, s);
    return lanes[0];
}

} // namespace

float dense_fma(uint64_t macs, int nthreads) {
    const int n = nthreads > 0 ? nthreads : static_cast<int>(std::thread::hardware_concurrency());
    std::vector<float> x(kSteps * kChains * 16, 0.5f), sink(n);
    std::vector<std::thread> pool;
    for (int t = 0; t < n; ++t)
        pool.emplace_back([&, t] {
            sink[t] = __builtin_cpu_supports("avx512f") ? dense_fma_512(macs / n, x.data())
                                                        : dense_fma_1(macs / n, x.data());
        });
    for (auto &th : pool)
        th.join();
    float s = 0;
    for (float v : sink)
        s += v;
    return s;
}

void dense_fma_benchmark(benchmark::State &state, uint64_t macs) {
    for (auto _ : state)
        benchmark::DoNotOptimize(dense_fma(macs, 0));
}

} // namespace afm_bench
