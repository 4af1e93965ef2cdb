// Scoring every pose of a 10 m × 10 m room for the three built-in
// affordances (the thesis's 1.89 M poses each, §3.2.6) with afm_score_poses,
// beside a dense reference kernel that does as many fused multiply-adds on
// data already in cache as the scorer does (it skips those of normal-cube
// cells in free air, which add nothing): their ratio says how close the
// scorer comes to the machine's multiply-add throughput (1.0 = as fast as
// arithmetic alone allows). A second reference does every multiply-add of
// the features' definition, 3 030 per pose, for scale. The _squares cases
// score the layout with squared features (6 045 per pose, afm/features.h).
#include "rooms.h"
#include "bench_util.h"
#include "dense_fma.h"

#include "afm/body.h"
#include "afm/features.h"
#include "afm/score.h"

#include "score/score_impl.h"

#include <cstdint>
#include <thread>
#include <vector>

namespace {

afm_bench::Room &room() {
    static afm_bench::Room r(10, 10);
    return r;
}

struct Job {
    std::vector<afm_pose_iter_t *> its;
    std::vector<std::vector<float>> w;
    std::vector<std::vector<float>> out;
    uint64_t poses = 0, macs = 0, executed = 0; // multiply-adds: the definition's, the scorer's
    explicit Job(int squares) {
        afm_feature_layout_t l;
        afm_feature_layout_default(&l);
        afm_feature_layout_set_squares(&l, squares);
        for (int k = 0; k < afm_skeleton_builtin_count(); ++k) {
            afm_skeleton_t sk;
            afm_skeleton_builtin(k, &sk);
            afm_pose_iter_t *it = afm_pose_iter_create(room().scene, &sk, &l, nullptr);
            if (!it)
                afm_bench::die("iterator: %s", afm_error_detail());
            const int nf = afm_pose_iter_layout(it)->n_features;
            std::vector<float> wk(nf);
            for (int i = 0; i < nf; ++i)
                wk[i] = static_cast<float>((i * 2654435761u) % 1000) / 1000.0f - 0.5f;
            its.push_back(it);
            w.push_back(wk);
            out.emplace_back(afm_pose_iter_count(it));
            poses += afm_pose_iter_count(it);
            macs += afm_pose_iter_count(it) * static_cast<uint64_t>(nf);
        }
        // What the engine does on this room: one counted run (the count is
        // a function of the scene and the engine, not of timing).
        std::vector<afm::score::Job> jobs;
        for (size_t k = 0; k < its.size(); ++k)
            jobs.push_back({its[k], w[k].data(), 0.0f, out[k].data()});
        afm::score::score_jobs(*room().scene, jobs, 0, &executed);
    }
    ~Job() {
        for (afm_pose_iter_t *it : its)
            afm_pose_iter_destroy(it);
    }
};

Job &job(int squares) {
    static Job raw(0), with_squares(1);
    return squares ? with_squares : raw;
}

void score_room(benchmark::State &state, int nthreads, int squares) {
    Job &j = job(squares);
    for (auto _ : state)
        for (size_t k = 0; k < j.its.size(); ++k)
            if (afm_score_poses(j.its[k], j.w[k].data(), 0.0f, nthreads, j.out[k].data()) != AFM_OK)
                afm_bench::die("score: %s", afm_error_detail());
    afm_bench::rate(state, "poses/s", static_cast<double>(j.poses));
    state.SetLabel(afm_score_engine());
}

void dense_reference(benchmark::State &state, bool executed, int squares) {
    const Job &j = job(squares);
    afm_bench::dense_fma_benchmark(state, executed ? j.executed : j.macs);
    state.counters["share_done"] = static_cast<double>(j.executed) / static_cast<double>(j.macs);
}

const bool registered = [] {
    benchmark::RegisterBenchmark("score/afm_1thread/room10x10", score_room, 1, 0)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
    benchmark::RegisterBenchmark("score/afm_allthreads/room10x10", score_room, 0, 0)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
    benchmark::RegisterBenchmark("score/dense_fma_reference/room10x10", dense_reference, true, 0)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    benchmark::RegisterBenchmark("score/dense_fma_definition/room10x10", dense_reference, false, 0)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    benchmark::RegisterBenchmark("score/afm_allthreads_squares/room10x10", score_room, 0, 1)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
    benchmark::RegisterBenchmark("score/dense_fma_reference_squares/room10x10", dense_reference, true, 1)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    afm_bench::peer("score/afm_allthreads/room10x10", "score/dense_fma_reference/room10x10");
    afm_bench::peer("score/afm_allthreads_squares/room10x10", "score/dense_fma_reference_squares/room10x10");
    return true;
}();

} // namespace
