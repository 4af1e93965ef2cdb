// afm-sim nav --sweep: the GPMD at every w in both readings of eq. 7.2 on
// every cost, and Alg. 3 at every T_p.
#include "nav.h"

#include "../common/cli.h"

namespace afm_sim {

using afm_tools::die_detail;

namespace {

const char *const kCostNames[kCosts] = {"eq. 7.1", "eq. 7.1 spread", "proxemic", "oracle"};

// The oracle's cost: AFM_PLAN_SOCIAL_MAX within the personal radius of a
// person, 0 elsewhere.
void personal_space_cost(const afm_grid_t &geometry, const std::vector<afm_map_skeleton_t> &people,
                         GridOwner *out) {
    afm_nav_measure_params_t mp;
    afm_nav_measure_params_default(&mp);
    if (afm_grid_create(&out->g, geometry.nx, geometry.ny, geometry.resolution, geometry.origin_x,
                        geometry.origin_y, 0.0f) != AFM_OK)
        die_detail("oracle cost");
    const double r2 = mp.personal_radius * mp.personal_radius;
    for (int iy = 0; iy < geometry.ny; ++iy)
        for (int ix = 0; ix < geometry.nx; ++ix) {
            const double x = geometry.origin_x + (ix + 0.5) * geometry.resolution;
            const double y = geometry.origin_y + (iy + 0.5) * geometry.resolution;
            for (const afm_map_skeleton_t &k : people)
                if ((x - k.x) * (x - k.x) + (y - k.y) * (y - k.y) <= r2)
                    out->g.cells[size_t(iy) * size_t(geometry.nx) + size_t(ix)] = float(AFM_PLAN_SOCIAL_MAX);
        }
}

} // namespace

Sweep::Sweep(const Options &o) {
    rows.emplace_back("shortest path (w = 0)");
    for (const char *cost : kCostNames)
        for (int r : {AFM_PLAN_COST_LINE, AFM_PLAN_COST_CELL})
            for (double w : o.sweep_w)
                rows.emplace_back(std::string("GPMD ") + cost + ", " + reading_name(r) + ", w = " + num(w));
    gpmd_rows = rows.size() - 1;
    for (int c = 0; c < kAlg3Costs; ++c)
        for (double tp : o.sweep_tp)
            rows.emplace_back(std::string("Alg. 3 ") + kCostNames[c] + ", T_p = " + num(tp));
}

SweepOffice::SweepOffice(const Options &o, const Office &of, const std::vector<afm_map_skeleton_t> &people) {
    personal_space_cost(of.obstacles.g, people, &oracle);
    const afm_grid_t *cost[kCosts] = {&of.social.g, &of.spread.g, &of.proxemic.g, &oracle.g};
    for (int c = 0; c < kCosts; ++c)
        for (int r = 0; r < 2; ++r)
            pl[c][r] = planner_on(of.obstacles.g, *cost[c], r);
    for (int c = 0; c < kAlg3Costs; ++c)
        for (double tp : o.sweep_tp)
            nav[c].push_back(navigator_on(o, of.obstacles.g, *cost[c], tp));
}

void SweepOffice::task(const Options &o, Sweep &sw, const double s[2], const double g[2], const afm_path_t &shortest,
                       const std::vector<afm_map_skeleton_t> &people) {
    size_t row = 0;
    sw.rows[row++].add(measure(shortest, people), shortest.length);
    for (int c = 0; c < kCosts; ++c)
        for (int r = 0; r < 2; ++r)
            for (double w : o.sweep_w) {
                PathOwner p;
                plan_or_die(pl[c][r].get(), s, g, w, &p.p);
                sw.rows[row++].add(measure(p.p, people), shortest.length);
            }
    // Eq. 7.1's costs revealed round the robot (the thesis), the proxemic
    // one round the person seen.
    for (int c = 0; c < kAlg3Costs; ++c)
        for (Navigator &n : nav[c]) {
            PathOwner p;
            int mode = 0;
            size_t d = 0;
            simulate_or_die(n.get(), s, g, people, c < 2 ? AFM_NAV_REVEAL_ROBOT : AFM_NAV_REVEAL_PERSON, &p.p, &mode,
                            &d);
            sw.rows[row++].add(measure(p.p, people), shortest.length);
        }
}

} // namespace afm_sim
