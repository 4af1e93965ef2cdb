// What the parts of afm-sim share: the options, the offices (room, scan,
// map, planning grids), random tasks and the floor reachable from a point.
#ifndef AFM_TOOLS_AFM_SIM_SIM_H
#define AFM_TOOLS_AFM_SIM_SIM_H

#include "afm/afm.h"
#include "afm/map.h"
#include "afm/plan.h"
#include "../common/plan_common.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace afm_sim {

struct Options {
    std::string mode, model = "data/models/default.afm", affordance = "sitting-working", people = "predicted";
    int seed0 = 0, seed1 = 4, tasks = 12, threads = 0;
    double radius = 0.25, occupancy = 0.5, range = 3.0;
    // nav: the GPMD's and Alg. 3's reading, weight and T_p (the navigator's
    // defaults unless given), the sweeps, the picture.
    int reading = AFM_PLAN_COST_LINE;
    double weight = 1.0, threshold = 0.25;
    bool sweep = false;
    std::vector<double> sweep_w, sweep_tp;
    std::string picture;
    // search: the pose sources eq. 6.4 sums over (AFM_SEARCH_POSES_*), and
    // the least P of the likelihood source's cells.
    std::vector<int> sources;
    double min_probability = 0;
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

using afmtool::Deleter;
using afmtool::GridOwner;
using afmtool::Map;
using afmtool::PathOwner;
using afmtool::Planner;
using afmtool::Scene;
using Room = std::unique_ptr<afm_synth_room_t, Deleter<afm_synth_room_t, afm_synth_room_destroy>>;
using Navigator = std::unique_ptr<afm_navigator_t, Deleter<afm_navigator_t, afm_navigator_destroy>>;

// One office with its map and planning grids.
struct Office {
    int seed = 0;
    Room room;
    Scene scene;
    Map map;
    GridOwner raw, obstacles, social, spread, proxemic; // spread: social over the personal space
    size_t affordance = 0; // o.affordance's index in the map
    std::vector<afm_map_skeleton_t> skeletons;
    double map_seconds = 0;
};

// Builds office `seed`: the synthetic room, its scan, the map of o.affordance,
// the inflated obstacles, eq. 7.1's cost, that cost spread over the
// personal space (afm_nav_measure_params_t's radius) and the proxemic cost.
// Exits on failure.
void build_office(const Options &o, const afm_model_t *model, int seed, Office &of);

// A free cell's centre, drawn uniformly; false after 10000 misses.
bool random_free(Rng &rng, const afm_grid_t &g, double xy[2]);

// The free cells reachable from a point, as an obstacle grid in *out (when
// not NULL; everything else blocked), and how many there are.
size_t reachable(const afm_grid_t &obst, const double from[2], GridOwner *out);

int run_nav(const Options &o, const afm_model_t *model);
int run_search(const Options &o, const afm_model_t *model);

} // namespace afm_sim

#endif
