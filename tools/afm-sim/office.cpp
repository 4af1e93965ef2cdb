// afm-sim's offices: a synthetic room, its scan and map, and the grids the
// planners and the search use.
#include "sim.h"

#include "afm/navsim.h"

#include "../common/cli.h"

#include <chrono>
#include <cmath>

namespace afm_sim {

using afm_tools::die_detail;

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
    afm_nav_measure_params_t nm;
    afm_nav_measure_params_default(&nm);
    if (afm_plan_social_spread(&of.social.g, nm.personal_radius, &of.spread.g) != AFM_OK)
        die_detail("spread social cost of office " + std::to_string(seed));
    size_t a = 0;
    while (a < afm_map_count(of.map.get()) && o.affordance != afm_map_name(of.map.get(), a))
        ++a;
    const afm_map_skeleton_t *sk = nullptr;
    size_t ns = 0;
    if (afm_map_skeletons(of.map.get(), a, &sk, &ns) != AFM_OK)
        die_detail("skeletons of office " + std::to_string(seed));
    of.skeletons.assign(sk, sk + ns);
    of.affordance = a;
    if (afm_plan_proxemic_cost(of.skeletons.data(), ns, nullptr, &of.obstacles.g, &of.proxemic.g) != AFM_OK)
        die_detail("proxemic cost of office " + std::to_string(seed));
}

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

} // namespace afm_sim
