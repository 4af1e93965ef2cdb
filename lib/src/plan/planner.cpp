// afm_planner_t: the C entry points of the A* planner (afm/plan.h).
#include "afm/plan.h"

#include "common/internal.h"
#include "plan/planner_impl.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

struct afm_planner {
    explicit afm_planner(const afm_grid_t &obstacles, const afm_grid_t *social) : engine(obstacles, social) {}
    afm::plan::Engine engine;
};

namespace {

void check_weight(double w) {
    if (!(w >= 0) || !std::isfinite(w))
        afm::fail(AFM_EINVAL, "planner: social weight w = %g, expected a finite value >= 0", w);
}

} // namespace

extern "C" afm_planner_t *afm_planner_create(const afm_grid_t *obstacles, const afm_grid_t *social) {
    return afm::guard_ptr<afm_planner_t>([&] {
        afm::plan::check_grid(obstacles, "obstacle");
        return new afm_planner(*obstacles, social);
    });
}

extern "C" void afm_planner_destroy(afm_planner_t *planner) { delete planner; }

extern "C" int afm_planner_set_social(afm_planner_t *planner, const afm_grid_t *social) {
    return afm::guard([&] {
        if (!planner)
            afm::fail(AFM_EINVAL, "afm_planner_set_social: planner is NULL");
        planner->engine.set_social(social);
    });
}

extern "C" int afm_planner_set_reading(afm_planner_t *planner, int reading) {
    return afm::guard([&] {
        if (!planner)
            afm::fail(AFM_EINVAL, "afm_planner_set_reading: planner is NULL");
        planner->engine.set_reading(reading);
    });
}

extern "C" int afm_planner_reading(const afm_planner_t *planner) {
    return planner ? planner->engine.reading() : -1;
}

extern "C" int afm_planner_grids(const afm_planner_t *planner, afm_grid_t *obstacles, afm_grid_t *social) {
    return afm::guard([&] {
        if (!planner)
            afm::fail(AFM_EINVAL, "afm_planner_grids: planner is NULL");
        if (obstacles)
            *obstacles = planner->engine.obstacles();
        if (social)
            *social = planner->engine.social();
    });
}

extern "C" int afm_planner_plan(afm_planner_t *planner, const double start[2], const double goal[2], double w,
                                afm_path_t *out) {
    return afm::guard([&] {
        if (!planner || !start || !goal || !out)
            afm::fail(AFM_EINVAL, "afm_planner_plan: NULL argument");
        check_weight(w);
        const uint32_t s = planner->engine.node_of(start, "start");
        const uint32_t t = planner->engine.node_of(goal, "goal");
        afm_path_t path{};
        if (!planner->engine.plan(s, t, w, &path))
            afm::fail(AFM_ENOTFOUND, "no path from (%g, %g) to (%g, %g): the goal is not reachable", start[0],
                      start[1], goal[0], goal[1]);
        *out = path;
    });
}

extern "C" int afm_planner_costs(afm_planner_t *planner, const double start[2], const double *targets, size_t n,
                                 double w, double *costs) {
    return afm::guard([&] {
        if (!planner || !start || (n > 0 && (!targets || !costs)))
            afm::fail(AFM_EINVAL, "afm_planner_costs: NULL argument");
        check_weight(w);
        const uint32_t s = planner->engine.node_of(start, "start");
        std::vector<uint32_t> nodes(n);
        for (size_t i = 0; i < n; ++i)
            nodes[i] = planner->engine.node_of(&targets[2 * i], ("target " + std::to_string(i)).c_str());
        std::vector<double> out(n);
        planner->engine.costs(s, nodes.data(), n, w, out.data());
        for (size_t i = 0; i < n; ++i)
            costs[i] = out[i];
    });
}

extern "C" size_t afm_planner_expanded(const afm_planner_t *planner) {
    return planner ? planner->engine.expanded() : 0;
}
