// afm-sim nav: context-aware path planning among seated people (thesis
// §7.5, Alg. 3): the human-aware measures of every strategy over random
// tasks in each office, with the sweep (nav_sweep.cpp) and the picture
// (nav_picture.cpp) when asked.
#include "nav.h"

#include "afm/navsim.h"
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
                    plan_or_die(so->pl[kOracle][AFM_PLAN_COST_LINE].get(), s, g, 30.0, &po.p);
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
