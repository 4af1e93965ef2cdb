// afm-sim nav's shared pieces: table rows, planners and navigators on a
// cost, the measures of a path.
#include "nav.h"

#include "../common/cli.h"

#include <algorithm>
#include <cstdio>

namespace afm_sim {

using afm_tools::die_detail;

const char *reading_name(int r) { return r == AFM_PLAN_COST_CELL ? "cell" : "line"; }

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

void print_header(const char *first) {
    std::printf("%-40s %9s %10s %10s %10s %9s %8s\n", first, "len/short", "personal m", "personal s", "min dist m",
                "worst min", "intrude");
}

void print_row(const Tally &x) {
    const double n = x.tasks ? double(x.tasks) : 1.0;
    std::printf("%-40s %9.3f %10.2f %10.2f %10.2f %9.2f %7.0f%%\n", x.name.c_str(), x.ratio / n,
                x.personal_length / n, x.personal_time / n,
                x.with_people ? x.min_distance / double(x.with_people) : 0.0,
                std::isfinite(x.worst_distance) ? x.worst_distance : 0, 100.0 * double(x.intrusions) / n);
}

Planner planner_on(const afm_grid_t &obst, const afm_grid_t &cost, int reading) {
    Planner p(afm_planner_create(&obst, &cost));
    if (!p || afm_planner_set_reading(p.get(), reading) != AFM_OK)
        die_detail("planner");
    return p;
}

Navigator navigator_on(const Options &o, const afm_grid_t &obst, const afm_grid_t &cost, double threshold) {
    afm_navigator_params_t np;
    afm_navigator_params_default(&np);
    np.path_threshold = threshold;
    np.sensor_range = o.range;
    np.w = o.weight;
    np.reading = o.reading;
    Navigator n(afm_navigator_create(&obst, &cost, &np));
    if (!n)
        die_detail("navigator");
    return n;
}

afm_nav_measures_t measure(const afm_path_t &p, const std::vector<afm_map_skeleton_t> &people) {
    afm_nav_measures_t m;
    if (afm_nav_measure(&p, people.data(), people.size(), nullptr, &m) != AFM_OK)
        die_detail("measures");
    return m;
}

void plan_or_die(afm_planner_t *pl, const double s[2], const double g[2], double w, afm_path_t *out) {
    if (afm_planner_plan(pl, s, g, w, out) != AFM_OK)
        die_detail("planning");
}

void simulate_or_die(afm_navigator_t *nav, const double s[2], const double g[2],
                     const std::vector<afm_map_skeleton_t> &people, int reveal, afm_path_t *out, int *mode,
                     size_t *replans) {
    if (afm_navigator_simulate(nav, s, g, people.data(), people.size(), reveal, out, mode, replans) != AFM_OK)
        die_detail("Alg. 3");
}

} // namespace afm_sim
