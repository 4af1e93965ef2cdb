// What the parts of afm-sim nav share: the strategies' tallies and table
// rows, planners and navigators on a cost, the measures of a path, the
// sweep (nav_sweep.cpp) and the picture (nav_picture.cpp).
#ifndef AFM_TOOLS_AFM_SIM_NAV_H
#define AFM_TOOLS_AFM_SIM_NAV_H

#include "sim.h"

#include "afm/navsim.h"

#include <cmath>
#include <string>
#include <vector>

namespace afm_sim {

const char *reading_name(int reading);
std::string num(double v); // %g

// The human-aware measures of one strategy, summed over tasks.
struct Tally {
    std::string name;
    double ratio = 0, personal_length = 0, personal_time = 0, min_distance = 0, worst_distance = INFINITY;
    size_t tasks = 0, with_people = 0, intrusions = 0;
    explicit Tally(std::string n = "") : name(std::move(n)) {}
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

void print_header(const char *first);
void print_row(const Tally &x);

// Exit with the library's detail on failure.
Planner planner_on(const afm_grid_t &obst, const afm_grid_t &cost, int reading);
Navigator navigator_on(const Options &o, const afm_grid_t &obst, const afm_grid_t &cost, double threshold);
afm_nav_measures_t measure(const afm_path_t &p, const std::vector<afm_map_skeleton_t> &people);
void plan_or_die(afm_planner_t *pl, const double s[2], const double g[2], double w, afm_path_t *out);
void simulate_or_die(afm_navigator_t *nav, const double s[2], const double g[2],
                     const std::vector<afm_map_skeleton_t> &people, int reveal, afm_path_t *out, int *mode,
                     size_t *replans);

// ---- the sweep (nav_sweep.cpp) ----

// The costs the sweep plans on: eq. 7.1's, eq. 7.1's spread over the
// personal space, the proxemic one, and an oracle that knows where people
// sit: AFM_PLAN_SOCIAL_MAX inside their personal space, 0 elsewhere, whose
// GPMD at a large w is about the least time in personal space any path of
// the task can spend.
constexpr int kCosts = 4;
constexpr int kOracle = 3;
constexpr int kAlg3Costs = 3; // Alg. 3 runs on the costs a robot could have

// The sweep's rows: the shortest path, GPMD on each cost × {line, cell} ×
// w, then Alg. 3 on the first kAlg3Costs costs × T_p, in the main reading
// and w. gpmd_rows: the index of the last GPMD row.
struct Sweep {
    std::vector<Tally> rows;
    size_t gpmd_rows = 0;
    explicit Sweep(const Options &o);
};

// One office's part of the sweep.
struct SweepOffice {
    GridOwner oracle;
    Planner pl[kCosts][2]; // [cost][reading]
    std::vector<Navigator> nav[kAlg3Costs];
    SweepOffice(const Options &o, const Office &of, const std::vector<afm_map_skeleton_t> &people);
    // Plans every row's path of one task and adds its measures.
    void task(const Options &o, Sweep &sw, const double s[2], const double g[2], const afm_path_t &shortest,
              const std::vector<afm_map_skeleton_t> &people);
};

// ---- the picture (nav_picture.cpp) ----

// True when neither end of a task lies in someone's personal space, so that
// a path could keep out of it.
bool avoidable(const double s[2], const double g[2], const std::vector<afm_map_skeleton_t> &people);

// The paths of the task drawn in the picture.
struct Drawn {
    struct Line {
        std::vector<double> xy;
        std::string label;
        unsigned char rgb[3];
        int width;
    };
    std::vector<Line> lines;
    double start[2] = {0, 0}, goal[2] = {0, 0}, score = -1;
    // Keeps a copy of p, labelled with its length.
    void add(const afm_path_t &p, const std::string &label, unsigned char r, unsigned char g, unsigned char b,
             int width);
};

// Writes o.picture: the office, eq. 7.1's cost, the people and the paths.
void draw(const Options &o, const Office &of, const Drawn &d, const std::vector<afm_map_skeleton_t> &people);

} // namespace afm_sim

#endif
