// afmd's latencies.
//
//   afmd/world_first_scan/office7   the first 50 k-point scan of a room:
//                                   OctoMap insertion, the scene, the whole map
//   afmd/world_new_view/office7     each later scan of the walk (new parts of
//                                   the room seen): insertion, scene, the map
//                                   updated where it changed
//   afmd/world_revisit/office7      the same scans again once the room is
//                                   mapped: what a robot pays in steady state
//   afmd/world_same_view/office7    one stop's scan again and again, once the
//                                   OctoMap has settled there: a robot that
//                                   stands and looks
//   afmd/world_*_octomap/office7    revisits and the same view under
//                                   OctoMap's sensor model (no surface
//                                   margin), beside afmd's
//   octree_insert/afm/office7       one scan of the walk into the OctoMap
//                                   (insert_scan, all cores, no hysteresis:
//                                   the same log-odds as OctoMap's own),
//                                   beside octree_insert/octomap/office7,
//                                   OctoMap's insertPointCloud (discretized,
//                                   lazy), and afm_1thread
//   afmd/scan_to_grid/office7       the revisits over udpm://: a scan
//                                   published until the first grid from it
//                                   arrives (what a robot waits)
//   lcm_rt/afmd_plan/<req>/<reply>  a plan request to afmd over udpm:// and
//                                   its reply, paired with the bare LCM echo
//                                   of the same sizes (lcm_rt/echo_udpm/...)
//
// The world cases time afmd's World (daemon/world.h) directly, with the
// parameters afmd runs with by default: scan in, map up to date; LCM's
// part is the echo's. udpm:// runs inside a private
// network namespace (bench/lcm/netns.h), entered before main.
#include "bench_util.h"

#include "lcm_echo.h"
#include "netns.h"

#include "daemon.h"
#include "lcm_subscribe.h"
#include "octree_insert.h"
#include "synth_scans.h"
#include "world.h"

#include "afm/afm.h"

#include <lcmtypes/afm.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

std::string g_netns_error = [] {
    std::string why;
    return afm_lcm::netns_enter(&why) ? std::string() : why;
}();

const char kModel[] = "data/models/default.afm";

// The walk through afm-synth's office seed 7, one scan per camera stop,
// thinned to 2 cm as the synthetic camera's reconstruction is (about 50 k
// points each).
const std::vector<afmd::Scan> &walk() {
    static const std::vector<afmd::Scan> scans = [] {
        afm_synth_params_t p;
        afm_synth_params_default(&p);
        p.seed = 7;
        try {
            return afmd::synth_scans(p);
        } catch (const std::exception &e) {
            afm_bench::die("%s", e.what());
        }
    }();
    return scans;
}

afm_model_t *model() {
    static afm_model_t *m = [] {
        afm_model_t *mm = nullptr;
        if (afm_model_load(kModel, &mm) != AFM_OK)
            afm_bench::die("model: %s (run from the repository's root)", afm_error_detail());
        return mm;
    }();
    return m;
}

double points_per_scan() {
    double n = 0;
    for (const auto &s : walk())
        n += s.xyz.size() / 3.0;
    return n / walk().size();
}

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void first_scan(benchmark::State &state) {
    for (auto _ : state) {
        afmd::World w(model(), afmd::world_params(afmd::Config()));
        const auto t0 = std::chrono::steady_clock::now();
        w.integrate(walk()[0]);
        state.SetIterationTime(ms_since(t0));
    }
    state.counters["points"] = walk()[0].xyz.size() / 3.0;
}

// afmd's parameters, with OctoMap's sensor model if asked (octree_insert.h).
afmd::WorldParams params(bool octomap_model) {
    afmd::Config c;
    if (octomap_model)
        c.surface_margin = 0;
    return afmd::world_params(c);
}

// One iteration per scan of the walk after the first; revisit: the walk
// is integrated once before timing starts.
void walk_scans(benchmark::State &state, bool revisit, bool octomap_model) {
    afmd::World w(model(), params(octomap_model));
    w.integrate(walk()[0]);
    if (revisit)
        for (size_t i = 1; i < walk().size(); ++i)
            w.integrate(walk()[i]);
    size_t next = 1, full = 0, unchanged = 0;
    double octree = 0, scene = 0, map = 0, rescored = 0, flips = 0, pca_reused = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        const afmd::Update u = w.integrate(walk()[next]);
        state.SetIterationTime(ms_since(t0));
        full += u.full;
        unchanged += !u.changed;
        octree += u.ms_octree, scene += u.ms_scene, map += u.ms_map;
        rescored += u.full ? 1.0 : u.rescored_fraction;
        flips += static_cast<double>(u.flips);
        pca_reused += u.pca_reused;
        next = next + 1 < walk().size() ? next + 1 : 1;
    }
    state.counters["points"] = points_per_scan();
    state.counters["full_updates"] = static_cast<double>(full);
    state.counters["unchanged"] = static_cast<double>(unchanged);
    // Where a scan's time goes (ms, mean per scan), the share of the
    // map's cells rescored, and of the scene's normals kept.
    const auto mean = [&](double v) { return benchmark::Counter(v, benchmark::Counter::kAvgIterations); };
    state.counters["octree_ms"] = mean(octree);
    state.counters["scene_ms"] = mean(scene);
    state.counters["map_ms"] = mean(map);
    state.counters["rescored"] = mean(rescored);
    state.counters["flips"] = mean(flips);
    state.counters["pca_reused"] = mean(pca_reused);
}

// The scan of one stop repeated: the first 10 settle the OctoMap (a voxel
// seen the same way each time only gains confidence), then every repeat is
// timed.
void same_view(benchmark::State &state, bool octomap_model) {
    afmd::World w(model(), params(octomap_model));
    for (const afmd::Scan &s : walk())
        w.integrate(s);
    const afmd::Scan &scan = walk()[walk().size() / 2];
    for (int i = 0; i < 10; ++i)
        w.integrate(scan);
    size_t unchanged = 0;
    double octree = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        const afmd::Update u = w.integrate(scan);
        state.SetIterationTime(ms_since(t0));
        unchanged += !u.changed;
        octree += u.ms_octree;
    }
    state.counters["points"] = scan.xyz.size() / 3.0;
    state.counters["unchanged"] = static_cast<double>(unchanged);
    state.counters["octree_ms"] = benchmark::Counter(octree, benchmark::Counter::kAvgIterations);
}

const char kUdpm[] = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";

// The walk's scan i as the message a robot sends.
afm::scan_t scan_message(size_t i, int64_t utime) {
    const afmd::Scan &s = walk()[i];
    afm::scan_t m{};
    m.utime = utime;
    m.frame = "map";
    for (int k = 0; k < 3; ++k)
        m.sensor_position[k] = s.origin[k];
    m.sensor_orientation[0] = 1;
    m.max_range = static_cast<float>(s.max_range);
    m.npoints = static_cast<int32_t>(s.xyz.size() / 3);
    for (size_t k = 0; k < s.xyz.size(); k += 3) {
        m.x.push_back(s.xyz[k]);
        m.y.push_back(s.xyz[k + 1]);
        m.z.push_back(s.xyz[k + 2]);
    }
    return m;
}

// An afmd running in this process (its own lcm_t and threads) on udpm://,
// and a client of it that has sent it the walk, as a robot would.
struct LiveDaemon {
    afmd::Config config;
    std::unique_ptr<afmd::Daemon> daemon;
    std::thread thread;
    lcm::LCM client{kUdpm};
    afmd::Subscriptions subs{client.getUnderlyingLCM()};

    LiveDaemon() {
        config.model = kModel;
        config.lcm_url = kUdpm;
        config.quiet = getenv("AFMD_LOUD") == nullptr;
        config.robot_radius = 0.1;
        daemon = std::make_unique<afmd::Daemon>(config);
        thread = std::thread([this] { daemon->run(); });
    }
    ~LiveDaemon() {
        afmd::Daemon::stop();
        thread.join();
    }
    void send_walk() {
        for (size_t i = 0; i < walk().size(); ++i) {
            const afm::scan_t m = scan_message(i, static_cast<int64_t>(i + 1));
            client.publish("AFM_SCAN", &m);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }
    // Handles messages until done() or timeout_ms; returns done().
    template <typename Fn> bool wait(Fn &&done, int timeout_ms) {
        const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
        while (!done() && std::chrono::steady_clock::now() < end)
            client.handleTimeout(10);
        return done();
    }
};

// A plan round trip to afmd over udpm://.
void plan_round_trip(benchmark::State &state) {
    if (!g_netns_error.empty()) {
        state.SkipWithError(("no private network namespace (" + g_netns_error + "): not measured").c_str());
        return;
    }
    LiveDaemon d;
    afm::plan_reply_t reply{};
    bool got = false;
    int64_t want = 0;
    d.subs.add<afm::plan_reply_t>("AFM_PLAN_REPLY", [&](const afm::plan_reply_t &m) {
        if (m.request_id == want) {
            reply = m;
            got = true;
        }
    });
    d.send_walk();
    const auto &a = walk().front().origin;
    afm::plan_request_t q{};
    q.frame = "map";
    q.start_x = a[0], q.start_y = a[1];
    q.strategy = afm::plan_request_t::STRATEGY_AUTO;
    q.w = -1, q.path_threshold = -1, q.robot_radius = -1;
    int64_t id = 1;
    auto ask = [&](int timeout_ms) {
        q.request_id = want = id++;
        got = false;
        d.client.publish("AFM_PLAN_REQUEST", &q);
        return d.wait([&] { return got; }, timeout_ms);
    };
    // Wait until the map is up, then take the farthest camera stop a path
    // reaches from the first (stops are free floor, but the robot's radius
    // may not fit at every one).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    bool ok = false;
    while (!ok && std::chrono::steady_clock::now() < deadline) {
        for (size_t k = walk().size() - 1; k > 0 && !ok; --k) {
            q.goal_x = walk()[k].origin[0], q.goal_y = walk()[k].origin[1];
            ok = ask(1000) && reply.status == afm::plan_reply_t::STATUS_OK;
        }
        if (!ok)
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    if (reply.status != afm::plan_reply_t::STATUS_OK) {
        state.SkipWithError(("no plan: " + reply.message).c_str());
        return;
    }
    for (auto _ : state)
        if (!ask(2000))
            state.SkipWithError("a reply timed out");
    state.counters["request_bytes"] = q.getEncodedSize();
    state.counters["reply_bytes"] = reply.getEncodedSize();
    state.counters["planning_ms"] = reply.planning_ms;
}

// What a robot sees: a scan published on udpm:// until the first
// affordance grid computed from it arrives (afmd publishes every grid once
// the map is up to date), the room already mapped (the walk again: the
// revisits of afmd/world_revisit, plus the message's encoding, transport,
// decoding, validation and the grids' publication).
void scan_to_grid(benchmark::State &state) {
    if (!g_netns_error.empty()) {
        state.SkipWithError(("no private network namespace (" + g_netns_error + "): not measured").c_str());
        return;
    }
    LiveDaemon d;
    int64_t last = 0; // the newest grid's utime, and when it came
    std::chrono::steady_clock::time_point last_at;
    size_t grid_bytes = 0;
    d.subs.add<afm::affordance_grid_t>("AFM_GRID_.*", [&](const afm::affordance_grid_t &g) {
        if (g.utime > last)
            last = g.utime, last_at = std::chrono::steady_clock::now();
        grid_bytes = static_cast<size_t>(g.getEncodedSize());
    });
    // Sends scan i of the walk as the n-th scan, and handles messages until
    // its first grid came or afmd was done with it without one (it changed
    // no occupied voxel). afmd publishes a scan's grids before it counts the
    // scan done, so once the count is seen a grid is already on its way.
    // Returns whether a grid came, and when it, or the count, was seen.
    const auto send = [&](size_t i, int64_t n, int timeout_ms, std::chrono::steady_clock::time_point &done) {
        const afm::scan_t m = scan_message(i, n);
        d.client.publish("AFM_SCAN", &m);
        d.wait([&] { return last >= n || d.daemon->scans_processed() >= n; }, timeout_ms);
        done = std::chrono::steady_clock::now();
        d.wait([&] { return last >= n; }, 20);
        if (last >= n)
            done = last_at;
        return last >= n;
    };
    // The walk once, each scan after the last one's (afmd's queue drops the
    // oldest scan when full: the room must be mapped as afmd/world_revisit
    // maps it before timing).
    std::chrono::steady_clock::time_point done;
    for (size_t i = 0; i < walk().size(); ++i)
        send(i, static_cast<int64_t>(i + 1), i == 0 ? 300000 : 30000, done);
    if (last == 0) {
        state.SkipWithError("no grid came from the walk");
        return;
    }
    size_t next = 0, unchanged = 0;
    double grid_ms = 0;
    int64_t n = static_cast<int64_t>(walk().size());
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        // A scan that changes no occupied voxel gets no grid: it is timed
        // until afmd was done with it, and counted.
        const bool grid = send(next, ++n, 30000, done);
        const double ms = std::chrono::duration<double, std::milli>(done - t0).count();
        state.SetIterationTime(ms / 1e3);
        unchanged += !grid;
        grid_ms += grid ? ms : 0;
        next = (next + 1) % walk().size();
    }
    const double with_grid = static_cast<double>(state.iterations()) - static_cast<double>(unchanged);
    state.counters["grid_ms"] = with_grid > 0 ? grid_ms / with_grid : 0; // mean over the scans that changed the map
    state.counters["points"] = points_per_scan();
    state.counters["scan_bytes"] = static_cast<double>(scan_message(0, 0).getEncodedSize());
    state.counters["grid_bytes"] = static_cast<double>(grid_bytes);
    state.counters["unchanged"] = static_cast<double>(unchanged);
}

// Scans of the walk in turn into one OctoMap, each timed with the inner
// nodes brought up to date after it; threads 0: OctoMap's insertPointCloud.
void octree_insert(benchmark::State &state, int threads) {
    octomap::OcTree tree(afmd::WorldParams().octree_resolution);
    size_t next = 0;
    for (auto _ : state) {
        const afmd::Scan &s = walk()[next];
        octomap::Pointcloud pc;
        if (threads == 0)
            for (size_t i = 0; i + 2 < s.xyz.size(); i += 3)
                pc.push_back(s.xyz[i], s.xyz[i + 1], s.xyz[i + 2]);
        const auto t0 = std::chrono::steady_clock::now();
        if (threads == 0) {
            const octomap::point3d o(static_cast<float>(s.origin[0]), static_cast<float>(s.origin[1]),
                                     static_cast<float>(s.origin[2]));
            tree.insertPointCloud(pc, o, s.max_range, true, true);
        } else {
            afmd::InsertParams p;
            p.max_range = s.max_range;
            p.threads = threads;
            afmd::insert_scan(tree, s.xyz, s.origin, p);
        }
        tree.updateInnerOccupancy();
        state.SetIterationTime(ms_since(t0));
        next = (next + 1) % walk().size();
    }
    state.counters["points"] = points_per_scan();
}

// The bare LCM echo of a request and reply of these sizes (bytes).
void echo_udpm(benchmark::State &state, size_t request, size_t reply) {
    if (!g_netns_error.empty()) {
        state.SkipWithError(("no private network namespace (" + g_netns_error + "): not measured").c_str());
        return;
    }
    const std::string url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";
    std::string error;
    auto echo = afm_lcm::Echo::start(url, afm_lcm::kPingChannel, afm_lcm::kPongChannel, reply, &error);
    auto p = echo ? afm_lcm::Pinger::create(url, afm_lcm::kPingChannel, afm_lcm::kPongChannel, false, 0, &error)
                  : nullptr;
    if (!p || !p->wait_for_echo(request, 5000)) {
        state.SkipWithError(p ? "the echo never answered" : error.c_str());
        return;
    }
    for (auto _ : state)
        if (p->round_trip(request, 2000) < 0)
            state.SkipWithError("a round trip timed out");
}

// The plan request and reply of this room are about 120 and 300 bytes: the
// echo runs at 128 / 512, a little more than either.
const bool registered = [] {
    benchmark::RegisterBenchmark("afmd/world_first_scan/office7", first_scan)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);
    benchmark::RegisterBenchmark("afmd/world_new_view/office7", walk_scans, false, false)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);
    benchmark::RegisterBenchmark("afmd/world_revisit/office7", walk_scans, true, false)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);
    benchmark::RegisterBenchmark("afmd/world_revisit_octomap/office7", walk_scans, true, true)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);
    afm_bench::peer("afmd/world_revisit/office7", "afmd/world_revisit_octomap/office7");
    benchmark::RegisterBenchmark("afmd/world_same_view/office7", same_view, false)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);
    benchmark::RegisterBenchmark("afmd/world_same_view_octomap/office7", same_view, true)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);
    afm_bench::peer("afmd/world_same_view/office7", "afmd/world_same_view_octomap/office7");
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    benchmark::RegisterBenchmark("octree_insert/afm/office7", octree_insert, cores)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(40);
    benchmark::RegisterBenchmark("octree_insert/afm_1thread/office7", octree_insert, 1)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(40);
    benchmark::RegisterBenchmark("octree_insert/octomap/office7", octree_insert, 0)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(40);
    afm_bench::peer("octree_insert/afm/office7", "octree_insert/octomap/office7");
    afm_bench::peer("octree_insert/afm_1thread/office7", "octree_insert/octomap/office7");
    benchmark::RegisterBenchmark("afmd/scan_to_grid/office7", scan_to_grid)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);
    // A scan of the walk is about 650 kB, a grid 22 kB.
    benchmark::RegisterBenchmark("lcm_rt/echo_udpm/655360/22528", echo_udpm, 655360, 22528)
        ->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(50);
    afm_bench::peer("afmd/scan_to_grid/office7", "lcm_rt/echo_udpm/655360/22528");
    benchmark::RegisterBenchmark("lcm_rt/afmd_plan/128/512", plan_round_trip)
        ->UseRealTime()->Unit(benchmark::kMicrosecond)->Iterations(200);
    benchmark::RegisterBenchmark("lcm_rt/echo_udpm/128/512", echo_udpm, 128, 512)
        ->UseRealTime()->Unit(benchmark::kMicrosecond)->Iterations(200);
    afm_bench::peer("lcm_rt/afmd_plan/128/512", "lcm_rt/echo_udpm/128/512");
    return true;
}();

} // namespace
