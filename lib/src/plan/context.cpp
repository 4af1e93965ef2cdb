// The context-aware strategy of Alg. 3 (thesis §7.4.3): follow the Global
// Path with Minimal Distractions when it is at most T_p longer than the
// shortest path; otherwise follow the shortest path and, on every human
// detection, give the cells within the detector's range their affordance
// cost and replan.
#include "afm/plan.h"

#include "common/internal.h"
#include "plan/planner_impl.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

struct afm_navigator {
    afm_navigator(const afm_grid_t &obstacles, const afm_grid_t *social, const afm_navigator_params_t &p)
        : params(p), engine(obstacles, nullptr) {
        engine.set_reading(p.reading);
        const afm_grid_t &g = engine.obstacles();
        full.assign(size_t(g.nx) * size_t(g.ny), 0.0f);
        if (social) {
            engine.set_social(social); // validates it
            const afm_grid_t &s = engine.social();
            full.assign(s.cells, s.cells + full.size());
            engine.set_social(nullptr);
        }
    }
    afm_navigator_params_t params;
    afm::plan::Engine engine;
    std::vector<float> full;     // the affordance social cost g_S
    std::vector<float> revealed; // g_S where detections revealed it, else 0
    bool started = false;
    int mode = AFM_NAV_GPMD;
    uint32_t goal = 0;
    double goal_xy[2] = {0, 0};

    void use(const std::vector<float> &cells) {
        afm_grid_t g = engine.obstacles();
        g.cells = const_cast<float *>(cells.data());
        engine.set_social(&g);
    }
};

extern "C" void afm_navigator_params_default(afm_navigator_params_t *p) {
    if (!p)
        return;
    p->w = 1.0;
    p->path_threshold = 0.25;
    p->sensor_range = 3.0;
    p->reading = AFM_PLAN_COST_LINE;
}

namespace {

void check_params(const afm_navigator_params_t &p) {
    if (!(p.w >= 0) || !(p.w <= 1e6))
        afm::fail(AFM_EINVAL, "navigator: w = %g, expected a value in [0, 1e6]", p.w);
    if (!(p.path_threshold >= 0) || !(p.path_threshold <= 1e6))
        afm::fail(AFM_EINVAL, "navigator: path_threshold = %g, expected a value in [0, 1e6]", p.path_threshold);
    if (!(p.sensor_range > 0) || !(p.sensor_range <= 1e3))
        afm::fail(AFM_EINVAL, "navigator: sensor_range = %g m, expected a value in (0, 1000]", p.sensor_range);
    if (p.reading != AFM_PLAN_COST_LINE && p.reading != AFM_PLAN_COST_CELL)
        afm::fail(AFM_EINVAL, "navigator: reading = %d, expected AFM_PLAN_COST_LINE (0) or AFM_PLAN_COST_CELL (1)",
                  p.reading);
}

// Takes ownership of a path filled by the engine until released.
struct PathOwner {
    afm_path_t p{};
    ~PathOwner() { afm_path_free(&p); }
    afm_path_t release() {
        afm_path_t r = p;
        p = afm_path_t{};
        return r;
    }
};

void plan_or_fail(afm::plan::Engine &e, uint32_t s, uint32_t t, double w, const double *from, const double *to,
                  afm_path_t *out) {
    if (!e.plan(s, t, w, out))
        afm::fail(AFM_ENOTFOUND, "no path from (%g, %g) to (%g, %g): the goal is not reachable", from[0], from[1],
                  to[0], to[1]);
}

} // namespace

extern "C" afm_navigator_t *afm_navigator_create(const afm_grid_t *obstacles, const afm_grid_t *social,
                                                 const afm_navigator_params_t *params) {
    return afm::guard_ptr<afm_navigator_t>([&] {
        afm::plan::check_grid(obstacles, "obstacle");
        afm_navigator_params_t p;
        afm_navigator_params_default(&p);
        if (params)
            p = *params;
        check_params(p);
        return new afm_navigator(*obstacles, social, p);
    });
}

extern "C" void afm_navigator_destroy(afm_navigator_t *nav) { delete nav; }

extern "C" int afm_navigator_get_params(const afm_navigator_t *nav, afm_navigator_params_t *out) {
    return afm::guard([&] {
        if (!nav || !out)
            afm::fail(AFM_EINVAL, "afm_navigator_get_params: NULL argument");
        *out = nav->params;
    });
}

extern "C" int afm_navigator_start(afm_navigator_t *nav, const double start[2], const double goal[2], int *mode,
                                   afm_path_t *path, afm_path_t *shortest, afm_path_t *gpmd) {
    return afm::guard([&] {
        if (!nav || !start || !goal || !mode || !path)
            afm::fail(AFM_EINVAL, "afm_navigator_start: NULL argument");
        afm::plan::Engine &e = nav->engine;
        const uint32_t s = e.node_of(start, "start"), t = e.node_of(goal, "goal");
        nav->started = false;
        // Line 1: P_S, the shortest path (the social cost plays no part at w = 0).
        PathOwner ps, pa;
        nav->use(nav->full);
        plan_or_fail(e, s, t, 0.0, start, goal, &ps.p);
        // Line 2: P_A, the GPMD on the affordance map.
        plan_or_fail(e, s, t, nav->params.w, start, goal, &pa.p);
        // Line 4, as (len(P_A) − len(P_S)) <= T_p·len(P_S) so that a zero-length
        // task (start and goal in one cell) needs no division.
        const bool follow_gpmd = pa.p.length - ps.p.length <= nav->params.path_threshold * ps.p.length;
        nav->revealed.assign(nav->full.size(), 0.0f);
        if (!follow_gpmd)
            nav->use(nav->revealed);
        // Copy whichever path is followed before handing the originals out.
        const afm_path_t &chosen = follow_gpmd ? pa.p : ps.p;
        PathOwner copy;
        copy.p = chosen;
        copy.p.xy = static_cast<double *>(std::malloc(chosen.n * 2 * sizeof(double)));
        if (!copy.p.xy)
            throw std::bad_alloc();
        std::copy(chosen.xy, chosen.xy + 2 * chosen.n, copy.p.xy);
        nav->started = true;
        nav->mode = follow_gpmd ? AFM_NAV_GPMD : AFM_NAV_SHORTEST;
        nav->goal = t;
        nav->goal_xy[0] = goal[0];
        nav->goal_xy[1] = goal[1];
        *mode = nav->mode;
        *path = copy.release();
        if (shortest)
            *shortest = ps.release();
        if (gpmd)
            *gpmd = pa.release();
    });
}

extern "C" int afm_navigator_detect(afm_navigator_t *nav, const double robot[2], const double center[2],
                                    afm_path_t *path) {
    return afm_navigator_detect_within(nav, robot, center, 0.0, path);
}

extern "C" int afm_navigator_detect_within(afm_navigator_t *nav, const double robot[2], const double center[2],
                                           double range, afm_path_t *path) {
    return afm::guard([&] {
        if (!nav || !robot || !path)
            afm::fail(AFM_EINVAL, "afm_navigator_detect: NULL argument");
        if (!nav->started)
            afm::fail(AFM_EINVAL, "afm_navigator_detect: no task started (call afm_navigator_start first)");
        if (std::isnan(range) || range > 1e3)
            afm::fail(AFM_EINVAL, "afm_navigator_detect: sensor range %g m, expected a value <= 1000 (<= 0: the "
                                  "navigator's own)",
                      range);
        if (!center)
            center = robot;
        if (!std::isfinite(center[0]) || !std::isfinite(center[1]))
            afm::fail(AFM_EINVAL, "afm_navigator_detect: detection centre is not finite");
        afm::plan::Engine &e = nav->engine;
        const uint32_t s = e.node_of(robot, "robot");
        if (nav->mode == AFM_NAV_SHORTEST) {
            // Line 10: the affordance cost of every cell within sensor range.
            const afm_grid_t &g = e.obstacles();
            const double r = range > 0 ? range : nav->params.sensor_range, r2 = r * r;
            const double fx0 = std::floor((center[0] - r - g.origin_x) / g.resolution);
            const double fy0 = std::floor((center[1] - r - g.origin_y) / g.resolution);
            const int x0 = int(std::max(0.0, std::min(double(g.nx), fx0)));
            const int y0 = int(std::max(0.0, std::min(double(g.ny), fy0)));
            const int x1 = int(std::max(-1.0, std::min(double(g.nx - 1), fx0 + 2 * r / g.resolution + 2)));
            const int y1 = int(std::max(-1.0, std::min(double(g.ny - 1), fy0 + 2 * r / g.resolution + 2)));
            std::vector<float> next = nav->revealed;
            for (int iy = y0; iy <= y1; ++iy)
                for (int ix = x0; ix <= x1; ++ix) {
                    const double dx = g.origin_x + (ix + 0.5) * g.resolution - center[0];
                    const double dy = g.origin_y + (iy + 0.5) * g.resolution - center[1];
                    if (dx * dx + dy * dy <= r2) {
                        const size_t i = size_t(iy) * size_t(g.nx) + size_t(ix);
                        next[i] = nav->full[i];
                    }
                }
            nav->use(next);
            nav->revealed.swap(next);
        }
        // Lines 11–12: the new path from where the robot stands.
        PathOwner p;
        plan_or_fail(e, s, nav->goal, nav->params.w, robot, nav->goal_xy, &p.p);
        *path = p.release();
    });
}

extern "C" int afm_navigator_cost(const afm_navigator_t *nav, afm_grid_t *out) {
    return afm::guard([&] {
        if (!nav || !out)
            afm::fail(AFM_EINVAL, "afm_navigator_cost: NULL argument");
        *out = nav->engine.social();
    });
}
