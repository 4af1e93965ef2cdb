// Conventions shared by every afm benchmark program (bench/bench_*.cpp).
//
// Building. `make bench` builds each bench/bench_*.cpp into its own program,
// linked with the other bench/*.cpp files (bench_main.cpp provides main())
// and with libafm.a and Google Benchmark. So a bench file registers
// benchmarks (BENCHMARK(...) or benchmark::RegisterBenchmark) and must NOT
// use BENCHMARK_MAIN(). bench/run then runs every program and prints a
// summary of the results file.
//
// Names. "<topic>/<implementation>/<case>", e.g. "edt/afm_1thread/room" and
// "edt/dynamicEDT3D/room". Arguments and Google Benchmark's thread suffix
// stay in the name; "/real_time" and "/manual_time" are dropped.
//
// Time. Each benchmark gives one result line: its wall time per iteration
// in the benchmark's time unit (set ->Unit(benchmark::kMillisecond) for
// anything slower than a few µs). Use ->UseRealTime(), or ->UseManualTime()
// with state.SetIterationTime() to leave set-up out of the measurement, so
// that the value is wall time even when the code under test starts threads.
//
// Peers. To compare afm with another library on the same work, register
// both benchmarks and pair them once, before main runs:
//     static const bool paired = afm_bench::peer("edt/afm_1thread/room", "edt/dynamicEDT3D/room");
// Several afm benchmarks may share one peer. The afm line then also carries
// "peer", "peer_value" and "ratio"; ratio > 1 always means afm is better
// (peer time / afm time for times; afm rate / peer rate for rates).
//
// Custom metrics. Every user counter of a benchmark becomes one more result
// line with the same name; its unit is the counter's key. For a throughput,
// call afm_bench::rate(), e.g. for features plus a dot product per pose:
//     for (auto _ : state) { ...evaluate kPoses poses... }
//     afm_bench::rate(state, "poses/s", kPoses);   // kPoses per iteration
// gives {"name": "features/afm/room", "value": 1.2e6, "unit": "poses/s"}.
// A counter whose flags include kIsRate (and not kInvert), whose key ends
// in "/s", or whose key starts with "f1" (a learner's F1) counts as
// higher-is-better when a ratio is formed; pair two benchmarks with
// afm_bench::peer() and their counters with the same key are paired too.
//
// Output. Besides the console table, each program appends one JSON object
// per result line to $AFM_BENCH_OUT (default $BUILD/bench/results.jsonl,
// BUILD defaulting to "build"):
//     {"name": ..., "value": ..., "unit": "ms", "peer": ..., "peer_value": ...,
//      "ratio": ..., "time": "2025-01-31T12:00:00Z",
//      "host": {"nproc": 2, "cpu": "Intel(R) Xeon(R) Processor"}}
// With --benchmark_repetitions=N the median of the repetitions is recorded.
#ifndef AFM_BENCH_UTIL_H
#define AFM_BENCH_UTIL_H

#include <benchmark/benchmark.h>

#include <string>

namespace afm_bench {

// Pairs the afm benchmark afm_name with peer_name, the same work done by
// another library. Returns true, so that it can initialise a static.
bool peer(const std::string &afm_name, const std::string &peer_name);

// Reports `per_iteration` items done by each iteration as a rate in items
// per second of wall time, under the unit `unit` (e.g. "poses/s").
inline void rate(benchmark::State &state, const std::string &unit, double per_iteration) {
    state.counters[unit] = benchmark::Counter(per_iteration, benchmark::Counter::kIsIterationInvariantRate);
}

// Prints "bench: <message>" to stderr and exits with status 2: for a
// benchmark whose inputs or cross-checks are wrong, so that no misleading
// number is recorded.
[[noreturn]] void die(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

} // namespace afm_bench

#endif
