// Building a scene (voxels, PCA normals, floor, distance transform) from a
// cloud that changes a little between builds, as a robot's map does:
//
//   scene/create/office10x10_box     afm_scene_create of a 10 m × 10 m
//                                    office, a 0.5 m box on the floor in
//                                    every other build
//   scene/builder/office10x10_box    the same clouds through one
//                                    afm_scene_builder_t (the same scenes,
//                                    bit for bit; PCAs kept where nothing
//                                    near them changed), paired with the
//                                    line above
#include "rooms.h"
#include "bench_util.h"

#include "afm/cloud.h"
#include "afm/scene.h"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

// The office without and with the box (cloud 0 and 1).
afm_cloud_t *office(int with_box) {
    static afm_cloud_t *clouds[2] = {nullptr, nullptr};
    if (!clouds[with_box]) {
        std::vector<float> xyz = afm_bench::office_points(10, 10);
        if (with_box)
            afm_bench::box_points(xyz, 4.73, 4.73, 0.0, 5.23, 5.23, 0.45);
        clouds[with_box] = afm_cloud_create(xyz.data(), nullptr, xyz.size() / 3);
        if (!clouds[with_box])
            afm_bench::die("cloud: %s", afm_error_detail());
    }
    return clouds[with_box];
}

void create(benchmark::State &state) {
    int k = 0;
    for (auto _ : state) {
        afm_scene_t *s = afm_scene_create(office(k ^= 1), nullptr);
        if (!s)
            afm_bench::die("scene: %s", afm_error_detail());
        afm_scene_destroy(s);
    }
    state.counters["points"] = static_cast<double>(afm_cloud_size(office(1)));
}

void builder(benchmark::State &state) {
    afm_scene_builder_t *b = afm_scene_builder_create(nullptr);
    if (!b)
        afm_bench::die("builder: out of memory");
    afm_scene_destroy(afm_scene_builder_build(b, office(0))); // the room mapped before
    int k = 0;
    double reused = 0;
    for (auto _ : state) {
        afm_scene_t *s = afm_scene_builder_build(b, office(k ^= 1));
        if (!s)
            afm_bench::die("scene: %s", afm_error_detail());
        afm_scene_destroy(s);
        size_t c = 0, r = 0;
        afm_scene_builder_counts(b, &c, &r);
        reused += static_cast<double>(r) / static_cast<double>(c + r);
    }
    state.counters["points"] = static_cast<double>(afm_cloud_size(office(1)));
    state.counters["pca_reused"] = benchmark::Counter(reused, benchmark::Counter::kAvgIterations);
    afm_scene_builder_destroy(b);
}

const bool registered = [] {
    benchmark::RegisterBenchmark("scene/create/office10x10_box", create)->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark("scene/builder/office10x10_box", builder)->Unit(benchmark::kMillisecond)->UseRealTime();
    afm_bench::peer("scene/builder/office10x10_box", "scene/create/office10x10_box");
    return true;
}();

} // namespace
