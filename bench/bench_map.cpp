// The affordance map of a 10 m x 10 m room at the thesis's defaults (63
// headings, 3 torso levels: 1.89 M poses per affordance, three affordances)
// with afm_map_infer, beside the dense multiply-add yardstick doing as many
// multiply-adds as the scorer does (it skips the normal-cube cells in free
// air; ratio = share of peak arithmetic); and the update after a 1 m x 1 m
// change: the square itself, the square grown by the skeleton's reach
// (every pose whose features can see the change), and a table put down
// (only the poses that read a changed voxel); and two changes far apart,
// rescored in tiles round each or in one box round both; and the same room
// with bar stools, whose raised seats add a torso level to the seated
// affordances, beside the room without.
#include "bench_util.h"
#include "dense_fma.h"
#include "rooms.h"

#include "afm/map.h"
#include "afm/model.h"

#include "score/score_impl.h"

#include <cstdint>
#include <vector>

namespace {

afm_bench::Room &room() {
    static afm_bench::Room r(10, 10);
    return r;
}

// The same room with four bar stools (seats 0.75 m high) along its free
// strip beyond the last desks (x > 8.1 m): one raised seat level more for
// sitting-working (the pose grid's seat levels, docs/features.md), what afm
// pays for seats at any height.
afm_bench::Room &stool_room() {
    static afm_bench::Room r(10, 10, [] {
        std::vector<float> xyz;
        for (int k = 0; k < 4; ++k)
            afm_bench::box_points(xyz, 9.02, 1.02 + k, 0.01, 9.38, 1.38 + k, 0.75);
        return xyz;
    }());
    return r;
}

// The three built-in skeletons with fixed pseudo-random weights; the
// threshold passes few poses, as a trained model does. With squares, over
// the layout with squared features (afm/features.h).
afm_model_t *model(int squares = 0) {
    static afm_model_t *models[2] = {nullptr, nullptr};
    afm_model_t *&m = models[squares];
    if (!m) {
        afm_model_t *mm = afm_model_create();
        for (int k = 0; k < afm_skeleton_builtin_count(); ++k) {
            afm_model_affordance_t a{};
            afm_skeleton_builtin(k, &a.skeleton);
            afm_feature_layout_default(&a.layout);
            afm_feature_layout_set_squares(&a.layout, squares);
            a.theta_steps = 63;
            a.z_levels = 1;
            std::vector<float> w(static_cast<size_t>(a.layout.n_features));
            for (size_t i = 0; i < w.size(); ++i)
                w[i] = static_cast<float>((i * 2654435761u) % 1000) / 20000.0f - 0.025f;
            a.weights = w.data();
            a.threshold = 2.0f;
            a.platt_a = -1;
            a.valid_f1 = 0;
            if (afm_model_add(mm, &a) != AFM_OK)
                afm_bench::die("model: %s", afm_error_detail());
        }
        m = mm;
    }
    return m;
}

// The map's poses; *macs: the multiply-adds of the features' definition,
// *executed: those the scorer does (it skips normal-cube cells in free
// air), counted in one run of the map's own scoring.
uint64_t poses_and_macs(uint64_t *macs, uint64_t *executed = nullptr, int squares = 0,
                        const afm_scene_t *scene = room().scene) {
    uint64_t poses = 0;
    std::vector<afm_pose_iter_t *> its;
    std::vector<std::vector<float>> out;
    std::vector<afm::score::Job> jobs;
    out.reserve(afm_model_count(model(squares)));
    for (size_t k = 0; k < afm_model_count(model(squares)); ++k) {
        afm_model_affordance_t a;
        afm_model_get(model(squares), k, &a);
        afm_pose_grid_t g;
        afm_pose_grid_default(&g);
        afm_pose_iter_t *it = afm_pose_iter_create(scene, &a.skeleton, &a.layout, &g);
        poses += afm_pose_iter_count(it);
        *macs += afm_pose_iter_count(it) * static_cast<uint64_t>(a.layout.n_features);
        its.push_back(it);
        out.emplace_back(afm_pose_iter_count(it));
        jobs.push_back({it, a.weights, a.bias, out.back().data()});
    }
    if (executed)
        afm::score::score_jobs(*scene, jobs, 0, executed);
    for (afm_pose_iter_t *it : its)
        afm_pose_iter_destroy(it);
    return poses;
}

void infer_room(benchmark::State &state, int nthreads, int squares, bool stools) {
    afm_map_params_t p;
    afm_map_params_default(&p);
    p.nthreads = nthreads;
    uint64_t macs = 0;
    const afm_scene_t *scene = stools ? stool_room().scene : room().scene;
    const uint64_t poses = poses_and_macs(&macs, nullptr, squares, scene);
    for (auto _ : state) {
        afm_map_t *m = nullptr;
        if (afm_map_infer(model(squares), scene, nullptr, nullptr, &p, &m) != AFM_OK)
            afm_bench::die("infer: %s", afm_error_detail());
        afm_map_destroy(m);
    }
    afm_bench::rate(state, "poses/s", static_cast<double>(poses));
}

void dense_reference(benchmark::State &state, int squares) {
    uint64_t macs = 0, executed = 0;
    poses_and_macs(&macs, &executed, squares);
    afm_bench::dense_fma_benchmark(state, executed);
    state.counters["share_done"] = static_cast<double>(executed) / static_cast<double>(macs);
}

// The update of a square of side 1 m at the room's centre; grown: the
// square grown by the reach of every feature (afm_map_dirty_region).
void update_square(benchmark::State &state, bool grown) {
    static afm_map_t *m = [] {
        afm_map_t *mm = nullptr;
        if (afm_map_infer(model(), room().scene, nullptr, nullptr, nullptr, &mm) != AFM_OK)
            afm_bench::die("infer: %s", afm_error_detail());
        return mm;
    }();
    double lo[2] = {4.5, 4.5}, hi[2] = {5.5, 5.5};
    if (grown && afm_map_dirty_region(m, lo, hi, lo, hi) != AFM_OK)
        afm_bench::die("dirty region: %s", afm_error_detail());
    for (auto _ : state)
        if (afm_map_update(m, room().scene, lo, hi) != AFM_OK)
            afm_bench::die("update: %s", afm_error_detail());
    state.SetLabel(grown ? "poses within the features' reach of the square" : "poses in the square");
}

// Two changes of 0.5 m x 0.5 m at opposite corners of the room (two chairs
// moved): one box round both grown by the reach (afm_map_update, what afmd
// did before), against the tiles round each (afm_map_update_columns).
void update_two_corners(benchmark::State &state, bool columns) {
    static afm_map_t *m = [] {
        afm_map_t *mm = nullptr;
        if (afm_map_infer(model(), room().scene, nullptr, nullptr, nullptr, &mm) != AFM_OK)
            afm_bench::die("infer: %s", afm_error_detail());
        return mm;
    }();
    afm_scene_info_t g;
    afm_scene_info(room().scene, &g);
    std::vector<uint8_t> mask(static_cast<size_t>(g.nx) * static_cast<size_t>(g.ny), 0);
    const double squares[2][2] = {{1.5, 1.5}, {8.0, 8.0}}; // lower-left corners, metres
    for (const auto &sq : squares)
        for (int y = 0; y < g.ny; ++y)
            for (int x = 0; x < g.nx; ++x) {
                const double cx = g.origin[0] + (x + 0.5) * g.resolution, cy = g.origin[1] + (y + 0.5) * g.resolution;
                if (cx >= sq[0] && cx < sq[0] + 0.5 && cy >= sq[1] && cy < sq[1] + 0.5)
                    mask[static_cast<size_t>(y) * static_cast<size_t>(g.nx) + static_cast<size_t>(x)] = 1;
            }
    double lo[2] = {1.5, 1.5}, hi[2] = {8.5, 8.5};
    if (afm_map_dirty_region(m, lo, hi, lo, hi) != AFM_OK)
        afm_bench::die("dirty region: %s", afm_error_detail());
    size_t rescored = 0;
    for (auto _ : state) {
        const int rc = columns ? afm_map_update_columns(m, room().scene, mask.data(), &rescored)
                               : afm_map_update(m, room().scene, lo, hi);
        if (rc != AFM_OK)
            afm_bench::die("update: %s", afm_error_detail());
    }
    state.SetLabel(columns ? "tiles round each change" : "one box round both");
}

// The room with a 1 m x 1 m low table (0.45 m) at its centre, where the
// map_update cases change it.
afm_bench::Room &room_with_table() {
    static afm_bench::Room r = [] {
        std::vector<float> table;
        afm_bench::box_points(table, 4.5, 4.5, 0.01, 5.5, 5.5, 0.45);
        return afm_bench::Room(10, 10, table);
    }();
    return r;
}

// The table put down and taken away in turn, each change brought into the
// map by afm_map_update_scene: only the poses that read a voxel whose
// features changed are rescored (the `rescored` share of the map's
// (x, y, θ)), found by comparing the scenes.
void update_scene(benchmark::State &state, int squares) {
    afm_scene_t *scenes[2] = {room().scene, room_with_table().scene};
    afm_map_t *m = nullptr;
    if (afm_map_infer(model(squares), scenes[0], nullptr, nullptr, nullptr, &m) != AFM_OK)
        afm_bench::die("infer: %s", afm_error_detail());
    size_t cells = 0;
    for (size_t a = 0; a < afm_map_count(m); ++a) {
        int d[3];
        afm_map_volume(m, a, d);
        cells += static_cast<size_t>(d[0]) * d[1] * d[2];
    }
    int cur = 0;
    double rescored = 0;
    for (auto _ : state) {
        size_t n = 0;
        if (afm_map_update_scene(m, scenes[cur], scenes[1 - cur], &n) != AFM_OK)
            afm_bench::die("update: %s", afm_error_detail());
        rescored += static_cast<double>(n) / static_cast<double>(cells);
        cur = 1 - cur;
    }
    afm_map_destroy(m);
    state.counters["rescored"] = benchmark::Counter(rescored, benchmark::Counter::kAvgIterations);
    state.SetLabel("a 1 m x 1 m table put down or taken away");
}

const bool registered = [] {
    benchmark::RegisterBenchmark("map/afm_1thread/room10x10", infer_room, 1, 0, false)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
    benchmark::RegisterBenchmark("map/afm_allthreads/room10x10", infer_room, 0, 0, false)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
    benchmark::RegisterBenchmark("map/dense_fma_reference/room10x10", dense_reference, 0)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    afm_bench::peer("map/afm_allthreads/room10x10", "map/dense_fma_reference/room10x10");
    benchmark::RegisterBenchmark("map/afm_allthreads/room10x10_bar_stools", infer_room, 0, 0, true)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
    afm_bench::peer("map/afm_allthreads/room10x10_bar_stools", "map/afm_allthreads/room10x10");
    benchmark::RegisterBenchmark("map/afm_allthreads_squares/room10x10", infer_room, 0, 1, false)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
    benchmark::RegisterBenchmark("map/dense_fma_reference_squares/room10x10", dense_reference, 1)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    afm_bench::peer("map/afm_allthreads_squares/room10x10", "map/dense_fma_reference_squares/room10x10");
    benchmark::RegisterBenchmark("map_update/afm/square1m", update_square, false)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    benchmark::RegisterBenchmark("map_update/afm/square1m_with_reach", update_square, true)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    benchmark::RegisterBenchmark("map_update/afm_scene/table1m", update_scene, 0)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    benchmark::RegisterBenchmark("map_update/afm_scene_squares/table1m", update_scene, 1)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    benchmark::RegisterBenchmark("map_update/afm_columns/two_corners", update_two_corners, true)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    benchmark::RegisterBenchmark("map_update/afm_box/two_corners", update_two_corners, false)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    afm_bench::peer("map_update/afm_columns/two_corners", "map_update/afm_box/two_corners");
    return true;
}();

} // namespace
