// The machine's multiply-add throughput as a yardstick: a dense kernel that
// does a given number of fused multiply-adds on data already in L1, on every
// core, with the widest vectors the CPU has (AVX-512, else AVX2). A benchmark that does the same number of multiply-adds pairs with it
// as its peer; the ratio is the share of peak arithmetic it reaches.
#ifndef AFM_BENCH_DENSE_FMA_H
#define AFM_BENCH_DENSE_FMA_H

#include <benchmark/benchmark.h>

#include <cstdint>

namespace afm_bench {

// Runs `macs` multiply-adds split over nthreads threads (<= 0: every core)
// and returns a value that depends on all of them.
float dense_fma(uint64_t macs, int nthreads);

// A benchmark body: dense_fma(macs, 0) per iteration.
void dense_fma_benchmark(benchmark::State &state, uint64_t macs);

} // namespace afm_bench

#endif
