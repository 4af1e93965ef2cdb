// Pose features plus a dot product with a weight vector, per pose: the inner
// loop of training and of naive inference (thesis §3.2.5), over every pose of
// a furnished synthetic room. No peer: the thesis's code is not public.
#include "rooms.h"
#include "bench_util.h"

#include "afm/body.h"
#include "afm/cloud.h"
#include "afm/features.h"
#include "afm/scene.h"

#include <algorithm>
#include <cstdint>
#include <thread>
#include <vector>

namespace {

afm_bench::Room &room() {
    static afm_bench::Room r(6, 5);
    return r;
}

// Scores poses [begin, end) of it against w; returns a checksum so the work
// cannot be optimised away.
double score_range(const afm_pose_iter_t *it, const std::vector<float> &w, uint64_t begin, uint64_t end) {
    std::vector<float> f(w.size());
    double acc = 0;
    for (uint64_t i = begin; i < end; ++i) {
        afm_pose_iter_get(it, i, nullptr, f.data());
        // Eight partial sums: one chain of 3030 dependent adds would measure
        // the adder's latency, not the features.
        float s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        size_t k = 0;
        for (; k + 8 <= f.size(); k += 8)
            for (int u = 0; u < 8; ++u)
                s[u] += w[k + u] * f[k + u];
        for (; k < f.size(); ++k)
            s[0] += w[k] * f[k];
        acc += ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
    }
    return acc;
}

void features_dot(benchmark::State &state, int nthreads) {
    afm_skeleton_t sk;
    if (afm_skeleton_builtin(0, &sk) != AFM_OK)
        afm_bench::die("no built-in skeleton: %s", afm_error_detail());
    afm_pose_iter_t *it = afm_pose_iter_create(room().scene, &sk, nullptr, nullptr);
    if (!it)
        afm_bench::die("iterator: %s", afm_error_detail());
    std::vector<float> w(afm_pose_iter_layout(it)->n_features);
    uint64_t seed = 42;
    for (float &x : w) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        x = static_cast<float>((seed >> 40) & 0xffff) / 65536.0f - 0.5f;
    }
    const uint64_t n = afm_pose_iter_count(it);
    for (auto _ : state) {
        std::vector<double> part(nthreads, 0.0);
        std::vector<std::thread> pool;
        for (int t = 0; t < nthreads; ++t)
            pool.emplace_back([&, t] { part[t] = score_range(it, w, n * t / nthreads, n * (t + 1) / nthreads); });
        for (auto &th : pool)
            th.join();
        benchmark::DoNotOptimize(part);
    }
    afm_bench::rate(state, "poses/s", static_cast<double>(n));
    afm_pose_iter_destroy(it);
}

} // namespace

static const bool registered = [] {
    for (int nthreads : {1, 2})
        benchmark::RegisterBenchmark(nthreads == 1 ? "features+dot/afm_1thread/office6x5" : "features+dot/afm_2threads/office6x5",
                                     features_dot, nthreads)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->Iterations(1);
    return true;
}();
