// afm-sim nav: context-aware path planning among seated people (thesis
// §7.5, Alg. 3): the human-aware measures of every strategy, a sweep of w
// over both readings of eq. 7.2 and of Alg. 3's T_p, and a picture of one
// task.
#include "sim.h"

#include "afm/navsim.h"
#include "afm/render.h"
#include "afm/synth.h"
#include "../common/cli.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace afm_sim {

using afm_tools::die_detail;

namespace {

const char *reading_name(int r) { return r == AFM_PLAN_COST_CELL ? "cell" : "line"; }

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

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

// Where a social cost lies: its peak on blocked and on free cells, and how
// many free cells hold at least 1.
struct CostReach {
    double peak_blocked = 0, peak_free = 0;
    size_t free_above_1 = 0, free = 0;
};

CostReach cost_reach(const afm_grid_t &obstacles, const afm_grid_t &cost) {
    CostReach r;
    for (size_t i = 0; i < size_t(obstacles.nx) * size_t(obstacles.ny); ++i) {
        const double c = cost.cells[i];
        if (obstacles.cells[i] == 0.0f) {
            r.peak_free = std::max(r.peak_free, c);
            r.free_above_1 += c >= 1.0;
            ++r.free;
        } else {
            r.peak_blocked = std::max(r.peak_blocked, c);
        }
    }
    return r;
}

// Where people may sit: the predicted skeletons, or the office chairs
// pushed to a desk, facing it.
std::vector<afm_map_skeleton_t> places_of(const Options &o, const Office &of) {
    if (o.people != "chairs")
        return of.skeletons;
    std::vector<afm_map_skeleton_t> places;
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
    return places;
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

// The costs the sweep plans on: eq. 7.1's, eq. 7.1's spread over the
// personal space, the proxemic one, and an oracle that knows where people
// sit: AFM_PLAN_SOCIAL_MAX inside their personal space, 0 elsewhere, whose
// GPMD at a large w is about the least time in personal space any path of
// the task can spend.
constexpr int kCosts = 4;
const char *const kCostNames[kCosts] = {"eq. 7.1", "eq. 7.1 spread", "proxemic", "oracle"};
constexpr int kAlg3Costs = 3; // Alg. 3 runs on the costs a robot could have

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

// The sweep's rows: GPMD on each cost × {line, cell} × w, then Alg. 3 on
// eq. 7.1's and the proxemic cost × T_p, in the main reading and w.
struct Sweep {
    std::vector<Tally> rows;
    size_t gpmd_rows = 0;
    Sweep(const Options &o) {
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
};

// One office's part of the sweep: every row's paths of one task.
struct SweepOffice {
    GridOwner oracle;
    Planner pl[kCosts][2]; // [cost][reading]
    std::vector<Navigator> nav[kAlg3Costs];
    SweepOffice(const Options &o, const Office &of, const std::vector<afm_map_skeleton_t> &people) {
        personal_space_cost(of.obstacles.g, people, &oracle);
        const afm_grid_t *cost[kCosts] = {&of.social.g, &of.spread.g, &of.proxemic.g, &oracle.g};
        for (int c = 0; c < kCosts; ++c)
            for (int r = 0; r < 2; ++r)
                pl[c][r] = planner_on(of.obstacles.g, *cost[c], r);
        for (int c = 0; c < kAlg3Costs; ++c)
            for (double tp : o.sweep_tp)
                nav[c].push_back(navigator_on(o, of.obstacles.g, *cost[c], tp));
    }
    void task(const Options &o, Sweep &sw, const double s[2], const double g[2], const afm_path_t &shortest,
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
        for (int c = 0; c < kAlg3Costs; ++c)
            for (Navigator &n : nav[c]) {
                PathOwner p;
                int mode = 0;
                size_t d = 0;
                simulate_or_die(n.get(), s, g, people, c < 2 ? AFM_NAV_REVEAL_ROBOT : AFM_NAV_REVEAL_PERSON, &p.p,
                                &mode, &d);
                sw.rows[row++].add(measure(p.p, people), shortest.length);
            }
    }
};

// True when neither end of a task lies in someone's personal space, so that
// a path could keep out of it.
bool avoidable(const double s[2], const double g[2], const std::vector<afm_map_skeleton_t> &people) {
    afm_nav_measure_params_t mp;
    afm_nav_measure_params_default(&mp);
    for (const afm_map_skeleton_t &k : people)
        if (std::hypot(s[0] - k.x, s[1] - k.y) <= mp.personal_radius ||
            std::hypot(g[0] - k.x, g[1] - k.y) <= mp.personal_radius)
            return false;
    return true;
}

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
    void add(const afm_path_t &p, const std::string &label, unsigned char r, unsigned char g, unsigned char b,
             int width) {
        lines.push_back(Line{std::vector<double>(p.xy, p.xy + 2 * p.n),
                             label + " (" + num(std::round(p.length * 100) / 100) + " m)", {r, g, b}, width});
    }
};

void draw(const Options &o, const Office &of, const Drawn &d, const std::vector<afm_map_skeleton_t> &people) {
    std::vector<afm_render_line_t> lines;
    for (const Drawn::Line &l : d.lines)
        lines.push_back(afm_render_line_t{l.xy.data(), l.xy.size() / 2, {l.rgb[0], l.rgb[1], l.rgb[2]}, l.width,
                                          l.label.c_str()});
    const std::string title = "afm-sim nav, office " + std::to_string(of.seed);
    const std::string people_label = "people (" + std::to_string(people.size()) + ")";
    afm_render_overlay_t ov{};
    ov.title = title.c_str();
    ov.blocked = &of.obstacles.g;
    ov.blocked_label = "robot cannot stand";
    ov.heat = &of.social.g;
    ov.heat_lo = 0;
    ov.heat_hi = AFM_PLAN_SOCIAL_MAX;
    ov.heat_label = "eq. 7.1 g_S";
    ov.lines = lines.data();
    ov.n_lines = lines.size();
    ov.skeletons = people.data();
    ov.n_skeletons = people.size();
    ov.skeleton_affordance = o.affordance.c_str();
    ov.skeleton_label = people_label.c_str();
    ov.start = d.start;
    ov.goal = d.goal;
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    if (afm_render_plan_png(of.scene.get(), &ov, &rp, o.picture.c_str()) != AFM_OK)
        die_detail(o.picture);
}

} // namespace

int run_nav(const Options &o, const afm_model_t *model) {
    enum { kShortest, kGpmd, kSpread, kProxemic, kAlg3, kAlg3Person, kAlg3Spread, kAlg3Proxemic, kCount };
    const std::string rw = std::string(reading_name(o.reading)) + ", w = " + num(o.weight);
    Tally t[kCount] = {Tally("shortest path (w = 0)"),
                       Tally("GPMD, affordance cost (eq. 7.1)"),
                       Tally("GPMD, eq. 7.1 spread over 1.2 m"),
                       Tally("GPMD, proxemic cost"),
                       Tally("Alg. 3, cost round the robot"),
                       Tally("Alg. 3, cost round the person"),
                       Tally("Alg. 3 on eq. 7.1 spread"),
                       Tally("Alg. 3 on the proxemic cost")};
    Sweep sweep(o);
    size_t chose_gpmd = 0, chose_shortest = 0, replans = 0, people_total = 0, spread_gpmd = 0, proxemic_gpmd = 0;
    for (int seed = o.seed0; seed < o.seed1; ++seed) {
        Office of;
        build_office(o, model, seed, of);
        Rng rng(0x5eed0000ull + uint64_t(seed));
        const std::vector<afm_map_skeleton_t> places = places_of(o, of);
        std::vector<afm_map_skeleton_t> people;
        for (const afm_map_skeleton_t &s : places)
            if (rng.unit() < o.occupancy)
                people.push_back(s);
        people_total += people.size();
        Navigator nav = navigator_on(o, of.obstacles.g, of.social.g, o.threshold);
        Navigator navp = navigator_on(o, of.obstacles.g, of.proxemic.g, o.threshold);
        Navigator navs = navigator_on(o, of.obstacles.g, of.spread.g, o.threshold);
        Planner pls = planner_on(of.obstacles.g, of.spread.g, o.reading);
        Planner pl = planner_on(of.obstacles.g, of.social.g, o.reading);
        Planner plp = planner_on(of.obstacles.g, of.proxemic.g, o.reading);
        Planner line = planner_on(of.obstacles.g, of.social.g, AFM_PLAN_COST_LINE);
        std::unique_ptr<SweepOffice> so(o.sweep ? new SweepOffice(o, of, people) : nullptr);
        Drawn drawn;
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
            PathOwner pa, pw, pp, e1, e2, e4, e3;
            int mode = 0, m2 = 0, m3 = 0, m4 = 0;
            size_t d1 = 0, d2 = 0, d3 = 0, d4 = 0;
            plan_or_die(pl.get(), s, g, o.weight, &pa.p);
            plan_or_die(pls.get(), s, g, o.weight, &pw.p);
            plan_or_die(plp.get(), s, g, o.weight, &pp.p);
            simulate_or_die(nav.get(), s, g, people, AFM_NAV_REVEAL_ROBOT, &e1.p, &mode, &d1);
            simulate_or_die(nav.get(), s, g, people, AFM_NAV_REVEAL_PERSON, &e2.p, &m2, &d2);
            simulate_or_die(navs.get(), s, g, people, AFM_NAV_REVEAL_ROBOT, &e4.p, &m4, &d4);
            simulate_or_die(navp.get(), s, g, people, AFM_NAV_REVEAL_PERSON, &e3.p, &m3, &d3);
            const afm_path_t *paths[kCount] = {&ps.p, &pa.p, &pw.p, &pp.p, &e1.p, &e2.p, &e4.p, &e3.p};
            for (int k = 0; k < kCount; ++k)
                t[k].add(measure(*paths[k], people), ps.p.length);
            if (so)
                so->task(o, sweep, s, g, ps.p, people);
            const double intrusion = measure(ps.p, people).personal_length;
            if (!o.picture.empty() && seed == o.seed0 && intrusion > drawn.score && avoidable(s, g, people)) {
                drawn = Drawn();
                drawn.score = intrusion;
                std::copy(s, s + 2, drawn.start);
                std::copy(g, g + 2, drawn.goal);
                drawn.add(ps.p, "shortest path", 0, 150, 255, 6);
                if (o.reading != AFM_PLAN_COST_LINE || o.weight != 1.0) {
                    PathOwner p1;
                    plan_or_die(line.get(), s, g, 1.0, &p1.p);
                    drawn.add(p1.p, "GPMD eq. 7.1, line, w = 1", 255, 200, 0, 4);
                }
                drawn.add(pa.p, "GPMD eq. 7.1, " + rw, 20, 200, 60, 3);
                drawn.add(pw.p, "GPMD eq. 7.1 spread, " + rw, 0, 110, 40, 3);
                drawn.add(pp.p, "GPMD proxemic, " + rw, 230, 0, 230, 3);
                if (so) { // the oracle's GPMD: the least personal space the task allows
                    PathOwner po;
                    plan_or_die(so->pl[3][AFM_PLAN_COST_LINE].get(), s, g, 30.0, &po.p);
                    drawn.add(po.p, "GPMD oracle, line, w = 30", 120, 120, 120, 2);
                }
                drawn.add(e4.p, "Alg. 3 eq. 7.1 spread, T_p = " + num(o.threshold), 200, 30, 30, 1);
            }
            (mode == AFM_NAV_GPMD ? chose_gpmd : chose_shortest)++;
            replans += d1;
            spread_gpmd += m4 == AFM_NAV_GPMD;
            proxemic_gpmd += m3 == AFM_NAV_GPMD;
            ++done;
        }
        if (!drawn.lines.empty())
            draw(o, of, drawn, people);
        if (!o.quiet) {
            const CostReach cr = cost_reach(of.obstacles.g, of.social.g);
            std::printf("office %d: %zu skeletons, %zu places, %zu people, %d tasks, map %.1f s; eq. 7.1 g_S: peak "
                        "%.2f on blocked cells, %.2f on free ones, >= 1 on %zu free cells of %zu\n",
                        seed, of.skeletons.size(), places.size(), people.size(), done, of.map_seconds,
                        cr.peak_blocked, cr.peak_free, cr.free_above_1, cr.free);
        }
    }
    std::printf("\nContext-aware path planning in synthetic offices %d..%d (afm-sim nav)\n", o.seed0, o.seed1 - 1);
    std::printf("people at %.0f %% of the %s (%zu in all); GPMD and Alg. 3: %s reading, w = %g, T_p = %.2f,\n"
                "detector range %.1f m, robot radius %.2f m; personal space 1.2 m, speed 0.5 m/s; means over %zu "
                "tasks\n\n",
                100 * o.occupancy,
                o.people == "chairs" ? "office chairs at desks" : ("predicted " + o.affordance + " skeletons").c_str(),
                people_total, reading_name(o.reading), o.weight, o.threshold, o.range, o.radius, t[0].tasks);
    std::printf("len/short: length over the shortest path's; personal m, s: inside 1.2 m of a person;\n"
                "min dist: mean over tasks with people of the least distance to one; worst: the least of all;\n"
                "intrude: share of tasks that enter someone's personal space\n\n");
    print_header("strategy");
    for (const Tally &x : t)
        print_row(x);
    std::printf("\nAlg. 3 chose the GPMD in %zu tasks and the shortest path in %zu (%zu replans on detections);\n"
                "on eq. 7.1 spread it chose the GPMD in %zu tasks, on the proxemic cost in %zu.\n",
                chose_gpmd, chose_shortest, replans, spread_gpmd, proxemic_gpmd);
    if (o.sweep) {
        std::printf("\nSweep: the GPMD at each w in both readings of eq. 7.2 (line: l(1 + w mean g_S) per step;\n"
                    "cell: l + w g_S(v) per step into v), and Alg. 3 (%s reading, w = %g; eq. 7.1's cost revealed\n"
                    "round the robot, the proxemic cost round the person) at each T_p\n\n",
                    reading_name(o.reading), o.weight);
        print_header("strategy");
        for (size_t i = 0; i < sweep.rows.size(); ++i) {
            if (i == 1 || i == sweep.gpmd_rows + 1)
                std::printf("\n");
            print_row(sweep.rows[i]);
        }
    }
    if (!o.picture.empty())
        std::printf("\nwrote %s\n", o.picture.c_str());
    return 0;
}

} // namespace afm_sim
