// Pose features plus a dot product with a weight vector, per pose: the inner
// loop of training and of naive inference (thesis §3.2.5), over every pose of
// a furnished synthetic room. No peer: the thesis's code is not public.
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

void plane(std::vector<float> &xyz, int axis, double at, double u0, double v0, double u1, double v1, double step) {
    const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
    for (double a = u0; a <= u1; a += step)
        for (double b = v0; b <= v1; b += step) {
            float p[3];
            p[axis] = static_cast<float>(at);
            p[u] = static_cast<float>(a);
            p[v] = static_cast<float>(b);
            xyz.insert(xyz.end(), p, p + 3);
        }
}

void box(std::vector<float> &xyz, double x0, double y0, double z0, double x1, double y1, double z1) {
    const double s = 0.02;
    plane(xyz, 2, z1, x0, y0, x1, y1, s);
    plane(xyz, 0, x0, y0, z0, y1, z1, s);
    plane(xyz, 0, x1, y0, z0, y1, z1, s);
    plane(xyz, 1, y0, x0, z0, x1, z1, s);
    plane(xyz, 1, y1, x0, z0, x1, z1, s);
}

// A 6 m × 5 m office: floor, walls, two desks, four chair seats, a cabinet.
struct Room {
    afm_cloud_t *cloud = nullptr;
    afm_scene_t *scene = nullptr;
    Room() {
        std::vector<float> xyz;
        plane(xyz, 2, 0.01, 0.01, 0.01, 5.99, 4.99, 0.02);
        plane(xyz, 0, 0.01, 0.01, 0.01, 4.99, 2.6, 0.02);
        plane(xyz, 0, 5.99, 0.01, 0.01, 4.99, 2.6, 0.02);
        plane(xyz, 1, 0.01, 0.01, 0.01, 5.99, 2.6, 0.02);
        plane(xyz, 1, 4.99, 0.01, 0.01, 5.99, 2.6, 0.02);
        box(xyz, 0.5, 0.3, 0.70, 2.1, 1.1, 0.74);
        box(xyz, 3.5, 0.3, 0.70, 5.1, 1.1, 0.74);
        for (double x : {0.9, 1.6, 3.9, 4.6})
            box(xyz, x, 1.4, 0.42, x + 0.45, 1.85, 0.46);
        box(xyz, 0.3, 4.2, 0.01, 1.5, 4.8, 1.2);
        cloud = afm_cloud_create(xyz.data(), nullptr, xyz.size() / 3);
        if (!cloud)
            afm_bench::die("cloud: %s", afm_error_detail());
        scene = afm_scene_create(cloud, nullptr);
        if (!scene)
            afm_bench::die("scene: %s", afm_error_detail());
    }
    ~Room() {
        afm_scene_destroy(scene);
        afm_cloud_destroy(cloud);
    }
};

Room &room() {
    static Room r;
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
