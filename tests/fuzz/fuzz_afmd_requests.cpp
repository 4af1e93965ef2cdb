// libFuzzer harness for afmd's request handlers (issue #6): arbitrary bytes
// through exactly what afmd does with a buffer received on AFM_PLAN_REQUEST,
// AFM_SEARCH_REQUEST or AFM_HUMANS — afm_lcm_check, the generated C++
// decoder, then afmd::Requests (daemon/requests.h) — against no map (a null
// View) and against a View of a small synthetic office (afm_synth, a 3 m
// room, its map inferred with data/models/default.afm, read relative to the
// repository root, where tests/fuzz/run runs this).
//
// An input is a sequence of records (fuzz_afmd_common.h), each one message:
// its first byte says on which channel it arrived (& 3: 0 plan, 1 search, 2
// human detection, 3 any afm type: the buffer is checked and decoded as each
// of the nine types, the check's own invariants only), the rest is the LCM
// buffer. The records of one input go to two fresh Requests, one without a
// map and one with the office, planning with afmd's proxemic social cost or,
// when bit 2 (kEq71) of the input's first byte is set, with eq. 7.1's; so a
// detection can replan a task an earlier record planned (Alg. 3) and the
// task table's eviction is reachable (kMaxTasks), and every input
// reproduces alone.
//
// Invariants, beyond no crash, leak or UB: a buffer afm_lcm_check passes
// decodes (C++ and C) and re-encodes to itself; every request gets a reply
// with its request_id, a status its reply type declares and a message that
// is not empty; without a map nothing is STATUS_OK; an OK plan has a finite
// path inside the map, an OK search a tour of distinct viewpoints; and each
// reply encodes to a buffer afm_lcm_check passes, as the client receives it.
//
//   AFM_FUZZ_WRITE_SEEDS=tests/fuzz/seeds/afmd_requests build/fuzz/fuzz_afmd_requests
// writes the seeds (valid requests encoded with the generated C++ types) and
// exits; AFM_FUZZ_VERBOSE=1 prints each record's reply statuses, and
// AFM_FUZZ_STRICT=0 leaves out the strategy contract (below).
#include "fuzz_afmd_common.h"

#include "../lcm/lcmtypes_samples.h"

#include "requests.h"
#include "view.h"

#include "afm/afm.h"

#include <cmath>
#include <memory>
#include <set>
#include <string>

namespace {

using afmd_fuzz::die;

const char *const kModel = "data/models/default.afm";
const char *const kFrame = "map";
constexpr double kRobotRadius = 0.3; // afmd's --robot-radius default
// At most kMaxRecords messages per input, into Requests that remember
// kMaxTasks tasks (afmd: 16), so that eviction takes a few plans, not 17:
// an input's cost is its plans, and long inputs had cut a long run's rate
// to a quarter of a fresh corpus's (issue #21).
constexpr size_t kMaxRecords = 8;
constexpr size_t kMaxTasks = 3;

// The synthetic office, built once: its View, and two points joined by a
// free path, for the seeds.
struct Office {
    std::shared_ptr<const afmd::View> view;
    double a[2] = {0, 0}, b[2] = {0, 0};
};

const Office *g_office = nullptr;

// AFM_FUZZ_VERBOSE=1: the office's size, and each record's replies on
// stderr (to see what a seed or a crash input reaches).
bool g_verbose = false;

Office *make_office() {
    // The default model on 8 headings and one torso height: the map's
    // likelihoods are the handlers' input, not what they test, and the
    // full pose grid took 6 s of a 20 s run to infer under the sanitizers.
    afm_model_t *model = afmd_fuzz::coarse_model(kModel, 8, "fuzz_afmd_requests");
    afm_synth_params_t sp;
    afm_synth_params_default(&sp);
    sp.kind = AFM_ROOM_OFFICE;
    sp.seed = 3;
    sp.room_min = sp.room_max = 3.0;
    afm_synth_room_t *room = afm_synth_room_create(&sp);
    // A margin of 0.2 m round the room (the smallest afm_synth allows is
    // 3 m), not the library's 1 m: the planner's work grows with the grid's
    // cells, and the fuzzer's speed with it (37 x 37 cells instead of 53 x 53).
    afm_scene_params_t scp;
    afm_scene_params_default(&scp);
    scp.margin = 0.2;
    afm_scene_t *scene = room ? afm_scene_create(afm_synth_room_cloud(room), &scp) : nullptr;
    afm_map_params_t mp;
    afm_map_params_default(&mp);
    mp.nthreads = 1;
    afm_map_t *map = nullptr;
    if (!scene || afm_map_infer(model, scene, nullptr, nullptr, &mp, &map) != AFM_OK) {
        std::fprintf(stderr, "fuzz_afmd_requests: the synthetic office: %s\n", afm_error_detail());
        std::exit(1);
    }
    auto *o = new Office;
    o->view = afmd::make_view(map, scene, kRobotRadius, 1);
    // Two free cells joined by a free path, as far apart as the largest
    // free region allows (cells 4-connected; the robot radius leaves few
    // of the camera stops free in so small a room).
    const afm_grid_t &g = o->view->obstacles.g;
    const int nx = g.nx, ny = g.ny;
    std::vector<int> region(static_cast<size_t>(nx) * ny, -1);
    size_t best_size = 0;
    int best_far = -1, best_start = -1;
    for (int c0 = 0; c0 < nx * ny; ++c0) {
        if (g.cells[c0] >= 0.5f || region[c0] >= 0)
            continue;
        std::vector<int> queue{c0};
        region[c0] = c0;
        for (size_t q = 0; q < queue.size(); ++q) {
            const int c = queue[q], x = c % nx, y = c / nx;
            const int next[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
            for (const auto &xy : next) {
                if (xy[0] < 0 || xy[1] < 0 || xy[0] >= nx || xy[1] >= ny)
                    continue;
                const int d = xy[1] * nx + xy[0];
                if (g.cells[d] >= 0.5f || region[d] >= 0)
                    continue;
                region[d] = c0;
                queue.push_back(d);
            }
        }
        if (queue.size() > best_size)
            best_size = queue.size(), best_start = c0, best_far = queue.back(); // BFS: the last is farthest
    }
    if (best_size < 2) {
        std::fprintf(stderr, "fuzz_afmd_requests: the synthetic office has no free path (%dx%d cells)\n", nx, ny);
        std::exit(1);
    }
    if (g_verbose)
        std::fprintf(stderr, "office: %d x %d cells of %g m, a free region of %zu cells\n", nx, ny, g.resolution,
                     best_size);
    o->a[0] = g.origin_x + (best_start % nx + 0.5) * g.resolution;
    o->a[1] = g.origin_y + (best_start / nx + 0.5) * g.resolution;
    o->b[0] = g.origin_x + (best_far % nx + 0.5) * g.resolution;
    o->b[1] = g.origin_y + (best_far / nx + 0.5) * g.resolution;
    afm_map_destroy(map);
    afm_scene_destroy(scene);
    afm_synth_room_destroy(room);
    afm_model_destroy(model);
    return o;
}

// ---- the reply checks --------------------------------------------------------

bool plan_status_declared(int32_t s) {
    using R = afm::plan_reply_t;
    switch (s) {
    case R::STATUS_OK: case R::STATUS_BAD_REQUEST: case R::STATUS_UNKNOWN_AFFORDANCE: case R::STATUS_START_OUTSIDE:
    case R::STATUS_GOAL_OUTSIDE: case R::STATUS_START_BLOCKED: case R::STATUS_GOAL_BLOCKED: case R::STATUS_NO_PATH:
    case R::STATUS_NO_MAP: case R::STATUS_WRONG_FRAME: case R::STATUS_UNKNOWN_PLAN: case R::STATUS_BUSY:
    case R::STATUS_INTERNAL:
        return true;
    default:
        return false;
    }
}

bool search_status_declared(int32_t s) {
    using R = afm::search_reply_t;
    switch (s) {
    case R::STATUS_OK: case R::STATUS_BAD_REQUEST: case R::STATUS_UNKNOWN_AFFORDANCE: case R::STATUS_START_OUTSIDE:
    case R::STATUS_START_BLOCKED: case R::STATUS_NO_MAP: case R::STATUS_WRONG_FRAME: case R::STATUS_BUSY:
    case R::STATUS_INTERNAL: case R::STATUS_UNKNOWN_OBJECT: case R::STATUS_NO_VIEWPOINT:
        return true;
    default:
        return false;
    }
}

bool inside(const afmd::View &v, float x, float y) {
    int ix, iy;
    return afm_grid_cell_of(&v.obstacles.g, x, y, &ix, &iy) == AFM_OK;
}

// Also checked: what plan_reply_t.lcm says of strategy: -1 when status !=
// STATUS_OK, else STRATEGY_SHORTEST or STRATEGY_MIN_DISTRACTION.
// AFM_FUZZ_STRICT=0 turns it off.
bool g_strict = true;

void check_plan_reply(const afmd::View *view, int64_t id, const afm::plan_reply_t &r) {
    if (g_strict && (r.status == afm::plan_reply_t::STATUS_OK
                         ? r.strategy != afm::plan_request_t::STRATEGY_SHORTEST &&
                               r.strategy != afm::plan_request_t::STRATEGY_MIN_DISTRACTION
                         : r.strategy != -1))
        die("a plan reply's strategy is not what plan_reply_t.lcm says",
            "status " + std::to_string(r.status) + ", strategy " + std::to_string(r.strategy));
    if (r.request_id != id)
        die("a plan reply carries another request_id", std::to_string(r.request_id) + " for " + std::to_string(id));
    if (!plan_status_declared(r.status))
        die("a plan reply's status is not one plan_reply_t declares", std::to_string(r.status));
    if (r.message.empty())
        die("a plan reply's message is empty", std::to_string(r.status));
    if (!view && r.status == afm::plan_reply_t::STATUS_OK)
        die("a plan reply is STATUS_OK without a map");
    if (r.status == afm::plan_reply_t::STATUS_OK) {
        if (r.npoints < 1 || r.path_x.size() != static_cast<size_t>(r.npoints) ||
            r.path_y.size() != static_cast<size_t>(r.npoints))
            die("an OK plan reply's path is empty or its arrays disagree with npoints");
        for (int32_t i = 0; i < r.npoints; ++i)
            if (!std::isfinite(r.path_x[size_t(i)]) || !std::isfinite(r.path_y[size_t(i)]) ||
                !inside(*view, r.path_x[size_t(i)], r.path_y[size_t(i)]))
                die("an OK plan reply's path leaves the map");
        if (!(r.length >= 0) || !std::isfinite(r.cost))
            die("an OK plan reply's length or cost is not a finite number >= 0");
    }
    afmd_fuzz::check_outgoing("afm.plan_reply_t", r);
}

void check_search_reply(const afmd::View *view, const afm::search_request_t &q, const afm::search_reply_t &r) {
    if (r.request_id != q.request_id)
        die("a search reply carries another request_id",
            std::to_string(r.request_id) + " for " + std::to_string(q.request_id));
    if (!search_status_declared(r.status))
        die("a search reply's status is not one search_reply_t declares", std::to_string(r.status));
    if (r.message.empty())
        die("a search reply's message is empty", std::to_string(r.status));
    if (!view && r.status == afm::search_reply_t::STATUS_OK)
        die("a search reply is STATUS_OK without a map");
    if (r.status == afm::search_reply_t::STATUS_OK) {
        const size_t n = static_cast<size_t>(r.nviewpoints);
        const size_t most = q.max_viewpoints > 0 ? static_cast<size_t>(q.max_viewpoints) : 20;
        if (r.nviewpoints < 1 || n > most || r.x.size() != n || r.y.size() != n || r.heading.size() != n ||
            r.likelihood.size() != n)
            die("an OK search reply's viewpoints are empty, too many, or disagree with nviewpoints");
        for (size_t i = 0; i < n; ++i)
            if (!inside(*view, r.x[i], r.y[i]) || !std::isfinite(r.heading[i]) || !std::isfinite(r.likelihood[i]))
                die("an OK search reply has a viewpoint outside the map or a non-finite one");
        if (r.ntour < 1 || static_cast<size_t>(r.ntour) > n || r.tour.size() != static_cast<size_t>(r.ntour))
            die("an OK search reply's tour is empty, too long, or disagrees with ntour");
        std::set<int32_t> seen;
        for (int32_t t : r.tour)
            if (t < 0 || static_cast<size_t>(t) >= n || !seen.insert(t).second)
                die("an OK search reply's tour names a viewpoint twice or one that does not exist");
        if (!std::isfinite(r.tour_cost) || r.tour_cost < 0)
            die("an OK search reply's tour cost is not a finite number >= 0");
    }
    afmd_fuzz::check_outgoing("afm.search_reply_t", r);
}

// ---- every type's check (records of kind 3) ---------------------------------

template <class M> void any(const char *type, const uint8_t *d, size_t n) {
    M m;
    if (afmd_fuzz::receive(type, d, n, m)) {
        const char *t = afm_lcm_type_of(d, n);
        if (!t || std::strcmp(t, type) != 0)
            die("afm_lcm_type_of names another type than the one afm_lcm_check passed", type);
    }
}

void every_type(const uint8_t *d, size_t n) {
    any<afm::scan_t>("afm.scan_t", d, n);
    any<afm::affordance_grid_t>("afm.affordance_grid_t", d, n);
    any<afm::skeleton_map_t>("afm.skeleton_map_t", d, n);
    any<afm::plan_request_t>("afm.plan_request_t", d, n);
    any<afm::plan_reply_t>("afm.plan_reply_t", d, n);
    any<afm::search_request_t>("afm.search_request_t", d, n);
    any<afm::search_reply_t>("afm.search_reply_t", d, n);
    any<afm::human_detection_t>("afm.human_detection_t", d, n);
    any<afm::status_t>("afm.status_t", d, n);
    any<afm::obstacle_grid_t>("afm.obstacle_grid_t", d, n);
}

// ---- seeds -------------------------------------------------------------------

enum : uint8_t { kPlan = 0, kSearch = 1, kHumans = 2, kAny = 3 };
constexpr uint8_t kEq71 = 4; // in an input's first byte: the office plans with eq. 7.1's cost

template <class M> std::vector<uint8_t> record(uint8_t kind, const M &m) {
    std::vector<uint8_t> r{kind};
    const std::vector<uint8_t> b = afmd_fuzz::encode(m);
    r.insert(r.end(), b.begin(), b.end());
    return r;
}

afm::plan_request_t plan(int64_t id, const double s[2], const double g[2]) {
    afm::plan_request_t r{};
    r.utime = 1;
    r.request_id = id;
    r.frame = kFrame;
    r.start_x = s[0], r.start_y = s[1], r.goal_x = g[0], r.goal_y = g[1];
    r.strategy = afm::plan_request_t::STRATEGY_AUTO;
    r.combine = afm::plan_request_t::COMBINE_MAX;
    r.w = -1, r.path_threshold = -1, r.robot_radius = -1;
    return r;
}

afm::search_request_t search(int64_t id, const double s[2]) {
    afm::search_request_t r{};
    r.utime = 1;
    r.request_id = id;
    r.frame = kFrame;
    r.affordance = "sitting-working";
    r.object = "monitor";
    r.max_viewpoints = 5;
    r.min_separation = -1, r.min_relative = -1, r.w = -1;
    r.start_x = s[0], r.start_y = s[1];
    return r;
}

afm::human_detection_t humans(int64_t id, int64_t task, const double robot[2], const double person[2]) {
    afm::human_detection_t d{};
    d.utime = 2;
    d.request_id = id;
    d.plan_request_id = task;
    d.frame = kFrame;
    d.robot_x = robot[0], d.robot_y = robot[1];
    d.sensor_range = -1;
    d.center = person ? afm::human_detection_t::CENTER_PERSONS : afm::human_detection_t::CENTER_ROBOT;
    if (person) {
        d.npersons = 1;
        d.person_x = {static_cast<float>(person[0])};
        d.person_y = {static_cast<float>(person[1])};
        d.person_heading = {NAN};
        d.confidence = {0.9f};
    }
    return d;
}

// A seed, and its twin with kEq71 set: the same records planned with
// eq. 7.1's social cost.
void write_seed(const char *dir, const std::string &name, std::vector<uint8_t> input) {
    afmd_fuzz::write_seed(dir, name, input);
    input[0] |= kEq71;
    afmd_fuzz::write_seed(dir, name + "_eq71", input);
}

void write_seeds(const char *dir) {
    const Office &o = *g_office;
    using afmd_fuzz::append;
    std::vector<uint8_t> in;
    write_seed(dir, "plan_auto", record(kPlan, plan(1, o.a, o.b)));
    afm::plan_request_t p = plan(2, o.b, o.a);
    p.strategy = afm::plan_request_t::STRATEGY_MIN_DISTRACTION;
    p.combine = afm::plan_request_t::COMBINE_SUM;
    p.affordances = {"sitting-working", "standing-working"};
    p.naffordances = 2;
    p.w = 2;
    p.robot_radius = static_cast<float>(kRobotRadius);
    write_seed(dir, "plan_min_distraction_sum", record(kPlan, p));
    // Alg. 3 follows the shortest path (w so high that the GPMD is longer
    // than T_p = 0 allows), and detections reveal the social cost.
    p = plan(3, o.a, o.b);
    p.w = 1e6f;
    p.path_threshold = 0;
    in.clear();
    append(in, record(kPlan, p));
    append(in, record(kHumans, humans(4, 3, o.a, nullptr)));
    append(in, record(kHumans, humans(5, 3, o.a, o.b)));
    append(in, record(kHumans, humans(0, 3, o.b, o.a)));
    write_seed(dir, "plan_shortest_then_humans", in);
    // Alg. 3 follows the GPMD: a detection replans it from the robot.
    in.clear();
    append(in, record(kPlan, plan(10, o.b, o.a)));
    append(in, record(kHumans, humans(11, 10, o.b, o.a)));
    write_seed(dir, "plan_gpmd_then_humans", in);
    write_seed(dir, "humans_unknown_plan", record(kHumans, humans(6, 99, o.a, nullptr)));
    write_seed(dir, "search_monitor", record(kSearch, search(7, o.a)));
    afm::search_request_t s = search(8, o.b);
    s.affordance = "";
    s.object = "";
    s.max_viewpoints = 0;
    s.min_separation = 0.5f, s.min_relative = 0.2f, s.w = 1;
    write_seed(dir, "search_defaults", record(kSearch, s));
    p = plan(9, o.a, o.b);
    p.frame = "odom";
    in.clear();
    append(in, record(kPlan, p));
    s = search(0, o.a);
    append(in, record(kSearch, s));
    write_seed(dir, "bad_requests", in);
    in.clear();
    afm_samples::for_each_encoded([&](const std::string &, const std::vector<uint8_t> &b) {
        std::vector<uint8_t> r{kAny};
        r.insert(r.end(), b.begin(), b.end());
        append(in, r);
        return true;
    });
    write_seed(dir, "every_type_samples", in);
}



template <class Reply> void say(size_t i, const char *what, bool eq71, const Reply &none, const Reply &office) {
    if (g_verbose)
        std::fprintf(stderr, "record %zu: %s %lld: no map %d, office (%s cost) %d (%s)\n", i, what,
                     static_cast<long long>(office.request_id), none.status, eq71 ? "eq. 7.1" : "proxemic",
                     office.status, office.message.c_str());
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    g_verbose = std::getenv("AFM_FUZZ_VERBOSE") != nullptr;
    g_strict = !(std::getenv("AFM_FUZZ_STRICT") && std::string(std::getenv("AFM_FUZZ_STRICT")) == "0");
    g_office = make_office();
    if (const char *dir = std::getenv("AFM_FUZZ_WRITE_SEEDS")) {
        write_seeds(dir);
        std::exit(0);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const afmd::View *view = g_office->view.get();
    // afmd's two social costs (--social-cost): proxemic, the default, and
    // affordance (eq. 7.1), chosen per input by bit kEq71 of its first byte
    // (one office handler per input, not both: half the planning work);
    // without a map they answer alike.
    const bool eq71 = size > 0 && (data[0] & kEq71);
    afmd::Requests none(kFrame, true, kMaxTasks), office(kFrame, !eq71, kMaxTasks);
    const std::vector<afmd_fuzz::Record> records = afmd_fuzz::split(data, size, kMaxRecords);
    for (size_t i = 0; i < records.size(); ++i) {
        if (records[i].size == 0)
            continue;
        const uint8_t *d = records[i].data + 1;
        const size_t n = records[i].size - 1;
        const int kind = records[i].data[0] & 3;
        bool received = true;
        if (kind == kPlan) {
            afm::plan_request_t q;
            if ((received = afmd_fuzz::receive("afm.plan_request_t", d, n, q))) {
                const afm::plan_reply_t r0 = none.plan(nullptr, q), r1 = office.plan(view, q);
                check_plan_reply(nullptr, q.request_id, r0);
                check_plan_reply(view, q.request_id, r1);
                say(i, "plan", eq71, r0, r1);
            }
        } else if (kind == kSearch) {
            afm::search_request_t q;
            if ((received = afmd_fuzz::receive("afm.search_request_t", d, n, q))) {
                const afm::search_reply_t r0 = none.search(nullptr, q), r1 = office.search(view, q);
                check_search_reply(nullptr, q, r0);
                check_search_reply(view, q, r1);
                say(i, "search", eq71, r0, r1);
            }
        } else if (kind == kHumans) {
            afm::human_detection_t q;
            if ((received = afmd_fuzz::receive("afm.human_detection_t", d, n, q))) {
                // afmd drops the reply of a detection without request_id,
                // but the handler makes one all the same.
                const afm::plan_reply_t r0 = none.humans(nullptr, q), r1 = office.humans(view, q);
                check_plan_reply(nullptr, q.request_id, r0);
                check_plan_reply(view, q.request_id, r1);
                say(i, "humans", eq71, r0, r1);
            }
        } else {
            every_type(d, n);
        }
        if (!received && g_verbose)
            std::fprintf(stderr, "record %zu: refused by afm_lcm_check\n", i);
    }
    return 0;
}
