// afm-sim: the two applications of the affordance map, simulated in
// synthetic offices — context-aware path planning (thesis §7.5, Alg. 3) and
// active object search for monitors (§6.2.2, Table 6.1).
#include "afm/afm.h"
#include "afm/map.h"
#include "afm/navsim.h"
#include "afm/plan.h"
#include "afm/search.h"
#include "afm/search_eval.h"
#include "../common/cli.h"

#include <getopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

using afm_tools::usage_error;
using afm_tools::die_detail;
using afm_tools::number;

namespace {

const char kUsage[] =
    "usage: afm-sim nav|search [options]\n"
    "\n"
    "Builds synthetic offices (afm/synth.h), scans them, infers their affordance\n"
    "map with MODEL, and simulates one application of the map in each:\n"
    "\n"
    "  nav     context-aware path planning (thesis §7.5). People sit at a share of\n"
    "          the predicted sitting-working skeletons; random tasks (start and goal\n"
    "          at least 3 m apart) are planned by: the shortest path; the GPMD on\n"
    "          the affordance cost of eq. 7.1; the GPMD on a proxemic cost around\n"
    "          the predicted skeletons (ROS social_navigation_layers); and Alg. 3\n"
    "          run among the people with a detector (cost raised around the robot,\n"
    "          as the thesis, or around the person seen). Prints the path length\n"
    "          against the shortest, length and time inside personal space (1.2 m)\n"
    "          and the least distance to a person.\n"
    "  search  active object search for monitors (§6.2.2): viewpoints from eq. 6.4\n"
    "          against as many views covering the free floor evenly; prints the\n"
    "          analogue of Table 6.1 (monitors, snaps, snaps with a monitor,\n"
    "          monitors seen, tour length).\n"
    "\n"
    "options:\n"
    "  -m, --model FILE      the model (default data/models/default.afm)\n"
    "      --seeds A:B       office seeds A..B-1 (default 0:4)\n"
    "      --affordance NAME the affordance of people at desks (default sitting-working)\n"
    "      --radius M        robot radius, metres (default 0.25)\n"
    "      --people WHERE    nav: where people sit: 'predicted' skeletons (default) or\n"
    "                        the office 'chairs' at desks (the truth the map predicts)\n"
    "      --occupancy F     nav: share of those places with a person (default 0.5)\n"
    "      --tasks N         nav: tasks per office (default 12)\n"
    "      --threshold T     nav: T_p of Alg. 3 (default 0.25)\n"
    "      --range M         nav: the detector's range, metres (default 3)\n"
    "  -j, --threads N       threads for the map (default: every core)\n"
    "  -q, --quiet           print only the summary\n"
    "  -h, --help            show this help\n"
    "\n"
    "exit status: 0 on success, 1 when an input cannot be used, 2 on bad usage.\n";

struct Options {
    std::string mode, model = "data/models/default.afm", affordance = "sitting-working", people = "predicted";
    int seed0 = 0, seed1 = 4, tasks = 12, threads = 0;
    double radius = 0.25, occupancy = 0.5, threshold = 0.25, range = 3.0;
    bool quiet = false;
};

// splitmix64, for the tool's own random choices (tasks, who sits where).
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed) {}
    uint64_t next() {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
};

struct GridOwner {
    afm_grid_t g{};
    ~GridOwner() { afm_grid_free(&g); }
};
struct PathOwner {
    afm_path_t p{};
    ~PathOwner() { afm_path_free(&p); }
};
template <typename T, void (*F)(T *)> struct Deleter {
    void operator()(T *p) const { F(p); }
};
using Room = std::unique_ptr<afm_synth_room_t, Deleter<afm_synth_room_t, afm_synth_room_destroy>>;
using Scene = std::unique_ptr<afm_scene_t, Deleter<afm_scene_t, afm_scene_destroy>>;
using Map = std::unique_ptr<afm_map_t, Deleter<afm_map_t, afm_map_destroy>>;
using Planner = std::unique_ptr<afm_planner_t, Deleter<afm_planner_t, afm_planner_destroy>>;
using Navigator = std::unique_ptr<afm_navigator_t, Deleter<afm_navigator_t, afm_navigator_destroy>>;

// One office with its map and planning grids.
struct Office {
    int seed = 0;
    Room room;
    Scene scene;
    Map map;
    GridOwner raw, obstacles, social, proxemic;
    std::vector<afm_map_skeleton_t> skeletons;
    double map_seconds = 0;
};

void build_office(const Options &o, const afm_model_t *model, int seed, Office &of) {
    of.seed = seed;
    afm_synth_params_t sp;
    afm_synth_params_default(&sp);
    sp.kind = AFM_ROOM_OFFICE;
    sp.seed = uint64_t(seed);
    of.room.reset(afm_synth_room_create(&sp));
    if (!of.room)
        die_detail("office " + std::to_string(seed));
    of.scene.reset(afm_scene_create(afm_synth_room_cloud(of.room.get()), nullptr));
    if (!of.scene)
        die_detail("scene of office " + std::to_string(seed));
    afm_map_params_t mp;
    afm_map_params_default(&mp);
    mp.nthreads = o.threads;
    afm_map_t *map = nullptr;
    const auto t0 = std::chrono::steady_clock::now();
    if (afm_map_infer(model, of.scene.get(), nullptr, nullptr, &mp, &map) != AFM_OK)
        die_detail("map of office " + std::to_string(seed));
    of.map_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    of.map.reset(map);
    if (afm_plan_occupancy(of.scene.get(), nullptr, &of.raw.g) != AFM_OK ||
        afm_plan_inflate(&of.raw.g, o.radius, &of.obstacles.g) != AFM_OK)
        die_detail("obstacles of office " + std::to_string(seed));
    const char *names[1] = {o.affordance.c_str()};
    if (afm_plan_social_from_map(of.map.get(), names, 1, AFM_PLAN_COMBINE_MAX, AFM_PLAN_SOCIAL_MAX, &of.obstacles.g,
                                 &of.social.g) != AFM_OK)
        die_detail("social cost of office " + std::to_string(seed));
    size_t a = 0;
    while (a < afm_map_count(of.map.get()) && o.affordance != afm_map_name(of.map.get(), a))
        ++a;
    const afm_map_skeleton_t *sk = nullptr;
    size_t ns = 0;
    if (afm_map_skeletons(of.map.get(), a, &sk, &ns) != AFM_OK)
        die_detail("skeletons of office " + std::to_string(seed));
    of.skeletons.assign(sk, sk + ns);
    if (afm_plan_proxemic_cost(of.skeletons.data(), ns, nullptr, &of.obstacles.g, &of.proxemic.g) != AFM_OK)
        die_detail("proxemic cost of office " + std::to_string(seed));
}

// A free cell's centre, drawn uniformly.
bool random_free(Rng &rng, const afm_grid_t &g, double xy[2]) {
    for (int tries = 0; tries < 10000; ++tries) {
        const int ix = int(rng.next() % uint64_t(g.nx)), iy = int(rng.next() % uint64_t(g.ny));
        if (g.cells[size_t(iy) * size_t(g.nx) + size_t(ix)] == 0.0f) {
            xy[0] = g.origin_x + (ix + 0.5) * g.resolution;
            xy[1] = g.origin_y + (iy + 0.5) * g.resolution;
            return true;
        }
    }
    return false;
}

// The free cells reachable from a point, as an obstacle grid (everything
// else blocked), and how many there are.
size_t reachable(const afm_grid_t &obst, const double from[2], GridOwner *out) {
    Planner pl(afm_planner_create(&obst, nullptr));
    std::vector<double> xy;
    std::vector<size_t> idx;
    for (int iy = 0; iy < obst.ny; ++iy)
        for (int ix = 0; ix < obst.nx; ++ix)
            if (obst.cells[size_t(iy) * size_t(obst.nx) + size_t(ix)] == 0.0f) {
                xy.push_back(obst.origin_x + (ix + 0.5) * obst.resolution);
                xy.push_back(obst.origin_y + (iy + 0.5) * obst.resolution);
                idx.push_back(size_t(iy) * size_t(obst.nx) + size_t(ix));
            }
    std::vector<double> cost(idx.size());
    if (!pl || afm_planner_costs(pl.get(), from, xy.data(), idx.size(), 0.0, cost.data()) != AFM_OK)
        return 0;
    size_t n = 0;
    if (out && afm_grid_create(&out->g, obst.nx, obst.ny, obst.resolution, obst.origin_x, obst.origin_y, 1.0f) !=
                   AFM_OK)
        die_detail("reachable grid");
    for (size_t k = 0; k < idx.size(); ++k)
        if (std::isfinite(cost[k])) {
            ++n;
            if (out)
                out->g.cells[idx[k]] = 0.0f;
        }
    return n;
}

// ---- nav ---------------------------------------------------------------------

struct Tally {
    const char *name;
    double ratio = 0, personal_length = 0, personal_time = 0, min_distance = 0, worst_distance = INFINITY;
    size_t tasks = 0, with_people = 0, intrusions = 0;
    void add(const afm_nav_measures_t &m, double shortest) {
        ratio += shortest > 0 ? m.length / shortest : 1.0;
        personal_length += m.personal_length;
        personal_time += m.personal_time;
        if (std::isfinite(m.min_distance)) { // only tasks among people
            min_distance += m.min_distance;
            ++with_people;
        }
        worst_distance = std::min(worst_distance, m.min_distance);
        intrusions += m.personal_length > 0;
        ++tasks;
    }
};

int run_nav(const Options &o, const afm_model_t *model) {
    enum { kShortest, kGpmd, kProxemic, kAlg3, kAlg3Person, kAlg3Proxemic, kCount };
    Tally t[kCount] = {{"shortest path (w = 0)"},
                       {"GPMD, affordance cost (eq. 7.1)"},
                       {"GPMD, proxemic cost"},
                       {"Alg. 3, cost round the robot"},
                       {"Alg. 3, cost round the person"},
                       {"Alg. 3 on the proxemic cost"}};
    size_t chose_gpmd = 0, chose_shortest = 0, replans = 0, people_total = 0;
    for (int seed = o.seed0; seed < o.seed1; ++seed) {
        Office of;
        build_office(o, model, seed, of);
        Rng rng(0x5eed0000ull + uint64_t(seed));
        std::vector<afm_map_skeleton_t> places = of.skeletons;
        if (o.people == "chairs") { // office chairs pushed to a desk, facing it
            places.clear();
            afm_synth_info_t info;
            afm_synth_room_info(of.room.get(), &info);
            for (size_t i = 0; i < info.n_items; ++i) {
                afm_synth_item_t it;
                afm_synth_room_item(of.room.get(), i, &it);
                if (it.kind == AFM_ITEM_OFFICE_CHAIR && it.faces_item >= 0) {
                    afm_map_skeleton_t s{};
                    s.x = float(it.cx);
                    s.y = float(it.cy);
                    s.theta = float(it.yaw);
                    s.probability = 1;
                    places.push_back(s);
                }
            }
        }
        std::vector<afm_map_skeleton_t> people;
        for (const afm_map_skeleton_t &s : places)
            if (rng.unit() < o.occupancy)
                people.push_back(s);
        people_total += people.size();
        afm_navigator_params_t np;
        afm_navigator_params_default(&np);
        np.path_threshold = o.threshold;
        np.sensor_range = o.range;
        Navigator nav(afm_navigator_create(&of.obstacles.g, &of.social.g, &np));
        Navigator navp(afm_navigator_create(&of.obstacles.g, &of.proxemic.g, &np));
        Planner pl(afm_planner_create(&of.obstacles.g, &of.social.g));
        Planner plp(afm_planner_create(&of.obstacles.g, &of.proxemic.g));
        if (!nav || !navp || !pl || !plp)
            die_detail("planners of office " + std::to_string(seed));
        int done = 0;
        for (int attempt = 0; done < o.tasks && attempt < 100 * o.tasks; ++attempt) {
            double s[2], g[2];
            if (!random_free(rng, of.obstacles.g, s) || !random_free(rng, of.obstacles.g, g))
                break;
            if (std::hypot(g[0] - s[0], g[1] - s[1]) < 3.0)
                continue;
            PathOwner ps;
            if (afm_planner_plan(pl.get(), s, g, 0.0, &ps.p) != AFM_OK)
                continue; // not connected
            PathOwner pa, pp, e1, e2, e3;
            int mode = 0, m2 = 0, m3 = 0;
            size_t d1 = 0, d2 = 0, d3 = 0;
            if (afm_planner_plan(pl.get(), s, g, 1.0, &pa.p) != AFM_OK ||
                afm_planner_plan(plp.get(), s, g, 1.0, &pp.p) != AFM_OK ||
                afm_navigator_simulate(nav.get(), s, g, people.data(), people.size(), AFM_NAV_REVEAL_ROBOT, &e1.p,
                                       &mode, &d1) != AFM_OK ||
                afm_navigator_simulate(nav.get(), s, g, people.data(), people.size(), AFM_NAV_REVEAL_PERSON, &e2.p,
                                       &m2, &d2) != AFM_OK ||
                afm_navigator_simulate(navp.get(), s, g, people.data(), people.size(), AFM_NAV_REVEAL_PERSON,
                                       &e3.p, &m3, &d3) != AFM_OK)
                die_detail("task in office " + std::to_string(seed));
            const afm_path_t *paths[kCount] = {&ps.p, &pa.p, &pp.p, &e1.p, &e2.p, &e3.p};
            for (int k = 0; k < kCount; ++k) {
                afm_nav_measures_t m;
                if (afm_nav_measure(paths[k], people.data(), people.size(), nullptr, &m) != AFM_OK)
                    die_detail("measures");
                t[k].add(m, ps.p.length);
            }
            (mode == AFM_NAV_GPMD ? chose_gpmd : chose_shortest)++;
            replans += d1;
            ++done;
        }
        if (!o.quiet)
            std::printf("office %d: %zu skeletons, %zu places, %zu people, %d tasks, map %.1f s\n", seed,
                        of.skeletons.size(), places.size(), people.size(), done, of.map_seconds);
    }
    std::printf("\nContext-aware path planning in synthetic offices %d..%d (afm-sim nav)\n", o.seed0, o.seed1 - 1);
    std::printf("people at %.0f %% of the %s (%zu in all); T_p = %.2f, detector range %.1f m,\n"
                "robot radius %.2f m; personal space 1.2 m, speed 0.5 m/s; means over %zu tasks\n\n",
                100 * o.occupancy,
                o.people == "chairs" ? "office chairs at desks" : ("predicted " + o.affordance + " skeletons").c_str(),
                people_total, o.threshold, o.range, o.radius, t[0].tasks);
    std::printf("len/short: length over the shortest path's; personal m, s: inside 1.2 m of a person;\n"
                "min dist: mean over tasks with people of the least distance to one; worst: the least of all;\n"
                "intrude: share of tasks that enter someone's personal space\n\n");
    std::printf("%-34s %9s %12s %10s %11s %11s %9s\n", "strategy", "len/short", "personal m", "personal s",
                "min dist m", "worst min", "intrude");
    for (const Tally &x : t) {
        const double n = x.tasks ? double(x.tasks) : 1.0;
        std::printf("%-34s %9.3f %12.2f %10.2f %11.2f %11.2f %8.0f%%\n", x.name, x.ratio / n, x.personal_length / n,
                    x.personal_time / n, x.with_people ? x.min_distance / double(x.with_people) : 0.0,
                    std::isfinite(x.worst_distance) ? x.worst_distance : 0, 100.0 * double(x.intrusions) / n);
    }
    std::printf("\nAlg. 3 chose the GPMD in %zu tasks and the shortest path in %zu (%zu replans on detections).\n",
                chose_gpmd, chose_shortest, replans);
    return 0;
}

// ---- search ------------------------------------------------------------------

int run_search(const Options &o, const afm_model_t *model) {
    struct Sum {
        size_t objects = 0, views = 0, with = 0, seen = 0;
        double tour = 0;
    } aff, base;
    afm_search_params_t sp;
    afm_search_params_default(&sp);
    for (int seed = o.seed0; seed < o.seed1; ++seed) {
        Office of;
        build_office(o, model, seed, of);
        // The robot enters by the door: of the stops of the scan's walk, the
        // one that reaches the most floor; everything is judged on the floor
        // reachable from there.
        size_t ncam = 0;
        const double *cam = afm_synth_room_camera_path(of.room.get(), &ncam);
        double start[2] = {0, 0};
        size_t best = 0;
        for (size_t i = 0; i < ncam; ++i) {
            const double p[2] = {cam[3 * i], cam[3 * i + 1]};
            const size_t r = reachable(of.obstacles.g, p, nullptr);
            if (r > best) {
                best = r;
                start[0] = p[0];
                start[1] = p[1];
            }
        }
        if (best == 0)
            die_detail("office " + std::to_string(seed) + ": no stop of the walk is on free floor");
        GridOwner floor;
        reachable(of.obstacles.g, start, &floor);
        GridOwner L, H;
        if (afm_search_likelihood(of.skeletons.data(), of.skeletons.size(), &floor.g, &sp, &L.g, &H.g) != AFM_OK)
            die_detail("likelihood of office " + std::to_string(seed));
        afm_viewpoint_params_t vpp;
        afm_viewpoint_params_default(&vpp);
        std::vector<afm_viewpoint_t> vp(vpp.max_count), cov(vpp.max_count);
        size_t nv = 0, nc = 0;
        if (afm_search_viewpoints(&L.g, &H.g, &vpp, vp.data(), &nv) != AFM_OK)
            die_detail("viewpoints");
        if (nv > 0 && afm_search_coverage_viewpoints(&floor.g, &of.raw.g, nv, 0.5, nullptr, cov.data(),
                                                     &nc) != AFM_OK)
            die_detail("coverage views");
        afm_search_eval_t ea{}, eb{};
        if (afm_search_eval_synth(of.room.get(), AFM_ITEM_MONITOR, vp.data(), nv, nullptr, &ea, nullptr) != AFM_OK ||
            afm_search_eval_synth(of.room.get(), AFM_ITEM_MONITOR, cov.data(), nc, nullptr, &eb, nullptr) != AFM_OK)
            die_detail("evaluation");
        Planner pl(afm_planner_create(&floor.g, nullptr));
        std::vector<size_t> order(std::max(nv, nc) + 1);
        size_t no = 0;
        double ta = 0, tb = 0;
        // Every view stands on the reachable floor, so every view is toured.
        size_t no2 = 0;
        if (afm_search_tour(pl.get(), start, vp.data(), nv, 0.0, nullptr, order.data(), &no, &ta) != AFM_OK ||
            afm_search_tour(pl.get(), start, cov.data(), nc, 0.0, nullptr, order.data(), &no2, &tb) != AFM_OK)
            die_detail("tours");
        if (no != nv || no2 != nc)
            die_detail("office " + std::to_string(seed) + ": a view is unreachable");
        aff.objects += ea.n_objects, aff.views += ea.n_views, aff.with += ea.views_with_object,
            aff.seen += ea.objects_seen, aff.tour += ta;
        base.objects += eb.n_objects, base.views += eb.n_views, base.with += eb.views_with_object,
            base.seen += eb.objects_seen, base.tour += tb;
        if (!o.quiet)
            std::printf("office %d: %zu monitors, %zu skeletons; eq. 6.4: %zu views, %zu with a monitor, %zu "
                        "monitors seen, tour %.1f m; coverage: %zu views, %zu with, %zu seen, tour %.1f m\n",
                        seed, ea.n_objects, of.skeletons.size(), ea.n_views, ea.views_with_object, ea.objects_seen,
                        ta, eb.n_views, eb.views_with_object, eb.objects_seen, tb);

    }
    std::printf("\nActive search for monitors in synthetic offices %d..%d (afm-sim search; cf. Table 6.1)\n", o.seed0,
                o.seed1 - 1);
    std::printf("%-36s %14s %14s\n", "measure", "eq. 6.4 views", "even coverage");
    std::printf("%-36s %14zu %14zu\n", "monitors in the offices", aff.objects, base.objects);
    std::printf("%-36s %14zu %14zu\n", "snaps taken", aff.views, base.views);
    std::printf("%-36s %14zu %14zu\n", "snaps with a monitor in view", aff.with, base.with);
    std::printf("%-36s %14zu %14zu\n", "monitors seen", aff.seen, base.seen);
    std::printf("%-36s %13.0f%% %13.0f%%\n", "share of monitors seen",
                aff.objects ? 100.0 * double(aff.seen) / double(aff.objects) : 0.0,
                base.objects ? 100.0 * double(base.seen) / double(base.objects) : 0.0);
    std::printf("%-36s %13.0f%% %13.0f%%\n", "share of snaps with a monitor",
                aff.views ? 100.0 * double(aff.with) / double(aff.views) : 0.0,
                base.views ? 100.0 * double(base.with) / double(base.views) : 0.0);
    std::printf("%-36s %14.1f %14.1f\n", "tour length, m", aff.tour, base.tour);
    return 0;
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-sim";
    Options o;
    static const option longs[] = {{"model", required_argument, nullptr, 'm'},
                                   {"seeds", required_argument, nullptr, 1},
                                   {"affordance", required_argument, nullptr, 2},
                                   {"radius", required_argument, nullptr, 3},
                                   {"occupancy", required_argument, nullptr, 4},
                                   {"tasks", required_argument, nullptr, 5},
                                   {"threshold", required_argument, nullptr, 6},
                                   {"range", required_argument, nullptr, 7},
                                   {"people", required_argument, nullptr, 8},
                                   {"threads", required_argument, nullptr, 'j'},
                                   {"quiet", no_argument, nullptr, 'q'},
                                   {"help", no_argument, nullptr, 'h'},
                                   {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "m:j:qh", longs, nullptr)) != -1) {
        switch (c) {
        case 'm': o.model = optarg; break;
        case 1: {
            const char *colon = std::strchr(optarg, ':');
            if (!colon)
                usage_error("--seeds: expected A:B");
            o.seed0 = int(number(std::string(optarg, size_t(colon - optarg)).c_str(), "--seeds"));
            o.seed1 = int(number(colon + 1, "--seeds"));
            if (o.seed0 < 0 || o.seed1 <= o.seed0)
                usage_error("--seeds: expected 0 <= A < B");
            break;
        }
        case 2: o.affordance = optarg; break;
        case 3: o.radius = number(optarg, "--radius"); break;
        case 4: o.occupancy = number(optarg, "--occupancy"); break;
        case 5: o.tasks = int(number(optarg, "--tasks")); break;
        case 6: o.threshold = number(optarg, "--threshold"); break;
        case 7: o.range = number(optarg, "--range"); break;
        case 8:
            o.people = optarg;
            if (o.people != "predicted" && o.people != "chairs")
                usage_error("--people: expected predicted or chairs");
            break;
        case 'j': o.threads = int(number(optarg, "--threads")); break;
        case 'q': o.quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: usage_error("unknown option");
        }
    }
    if (optind + 1 != argc)
        usage_error("expected one mode, nav or search");
    o.mode = argv[optind];
    if (o.mode != "nav" && o.mode != "search")
        usage_error("unknown mode '" + o.mode + "'");
    if (!(o.radius >= 0 && o.radius <= 2) || !(o.occupancy >= 0 && o.occupancy <= 1) || o.tasks < 1)
        usage_error("--radius, --occupancy or --tasks out of range");
    afm_model_t *model = nullptr;
    if (afm_model_load(o.model.c_str(), &model) != AFM_OK)
        die_detail(o.model);
    std::unique_ptr<afm_model_t, Deleter<afm_model_t, afm_model_destroy>> owner(model);
    if (afm_model_find(model, o.affordance.c_str()) < 0) {
        std::fprintf(stderr, "afm-sim: the model has no affordance '%s'\n", o.affordance.c_str());
        return 1;
    }
    return o.mode == "nav" ? run_nav(o, model) : run_search(o, model);
}
