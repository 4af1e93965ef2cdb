// afm-sim search: active object search for monitors (thesis §6.2.2, Table
// 6.1) from the viewpoints of eq. 6.4, against as many views covering the
// reachable floor evenly.
#include "sim.h"

#include "afm/search.h"
#include "afm/search_eval.h"
#include "../common/cli.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace afm_sim {

using afm_tools::die_detail;

namespace {

// One column pair of the table: eq. 6.4's views from one pose source, and as
// many views covering the floor evenly.
struct Sum {
    size_t objects = 0, views = 0, with = 0, seen = 0;
    double tour = 0;
    void add(const afm_search_eval_t &e, double t) {
        objects += e.n_objects, views += e.n_views, with += e.views_with_object, seen += e.objects_seen;
        tour += t;
    }
};

const char *source_name(int source) {
    switch (source) {
    case AFM_SEARCH_POSES_POSITIVES: return "positives";
    case AFM_SEARCH_POSES_LIKELIHOOD: return "likelihood";
    default: return "skeletons";
    }
}

// The robot enters by the door: of the stops of the scan's walk, the one
// that reaches the most floor.
void entry(const Office &of, double start[2]) {
    size_t ncam = 0;
    const double *cam = afm_synth_room_camera_path(of.room.get(), &ncam);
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
        die_detail("office " + std::to_string(of.seed) + ": no stop of the walk is on free floor");
}

// What a sitting-working map can lead to: the room's work places (office
// chairs facing an item), and its monitors standing on an item a work place
// faces. A view aimed at a work place without a monitor sees none, and a
// monitor no chair faces has no worker for the map to predict.
struct WorkPlaces {
    size_t places = 0, facing_monitor = 0, monitors_faced = 0;
};

void work_places(const Office &of, WorkPlaces *w) {
    afm_synth_info_t info;
    afm_synth_room_info(of.room.get(), &info);
    std::vector<afm_synth_item_t> items(info.n_items);
    for (size_t i = 0; i < info.n_items; ++i)
        afm_synth_room_item(of.room.get(), i, &items[i]);
    std::vector<int> faced(items.size(), 0), monitors(items.size(), 0);
    for (const afm_synth_item_t &m : items)
        if (m.kind == AFM_ITEM_MONITOR && m.on_item >= 0 && size_t(m.on_item) < items.size())
            ++monitors[size_t(m.on_item)];
    for (const afm_synth_item_t &it : items)
        if (it.kind == AFM_ITEM_OFFICE_CHAIR && it.faces_item >= 0 && size_t(it.faces_item) < items.size()) {
            ++w->places;
            w->facing_monitor += monitors[size_t(it.faces_item)] > 0;
            faced[size_t(it.faces_item)] = 1;
        }
    for (size_t i = 0; i < items.size(); ++i)
        if (faced[i])
            w->monitors_faced += size_t(monitors[i]);
}

// The tour's length through n views from start; every view stands on the
// reachable floor, so every view is toured.
double tour(afm_planner_t *pl, const double start[2], const std::vector<afm_viewpoint_t> &v, size_t n, int seed) {
    std::vector<size_t> order(n + 1);
    size_t no = 0;
    double t = 0;
    if (afm_search_tour(pl, start, v.data(), n, 0.0, nullptr, order.data(), &no, &t) != AFM_OK)
        die_detail("tours");
    if (no != n)
        die_detail("office " + std::to_string(seed) + ": a view is unreachable");
    return t;
}

struct Column {
    int source;
    Sum views, cover;
    size_t poses = 0;
};

void print_row(const char *what, const std::vector<Column> &cols, double (*get)(const Sum &), const char *f) {
    std::printf("%-30s", what);
    for (const Column &c : cols) {
        std::printf(f, get(c.views));
        std::printf(f, get(c.cover));
    }
    std::printf("\n");
}

} // namespace

int run_search(const Options &o, const afm_model_t *model) {
    std::vector<Column> cols;
    for (int src : o.sources)
        cols.push_back(Column{src, {}, {}, 0});
    afm_search_params_t sp;
    afm_search_params_default(&sp);
    afm_viewpoint_params_t vpp;
    afm_viewpoint_params_default(&vpp);
    WorkPlaces wp;
    for (int seed = o.seed0; seed < o.seed1; ++seed) {
        Office of;
        build_office(o, model, seed, of);
        // Everything is judged on the floor reachable from the door.
        double start[2] = {0, 0};
        entry(of, start);
        GridOwner floor;
        reachable(of.obstacles.g, start, &floor);
        Planner pl(afm_planner_create(&floor.g, nullptr));
        if (!pl)
            die_detail("planner");
        work_places(of, &wp);
        std::string line;
        for (Column &c : cols) {
            afm_map_skeleton_t *poses = nullptr;
            size_t np = 0;
            if (afm_search_poses_from_map(of.map.get(), of.affordance, c.source, o.min_probability, &poses, &np) !=
                AFM_OK)
                die_detail("poses of office " + std::to_string(seed));
            std::unique_ptr<afm_map_skeleton_t, decltype(&std::free)> own(poses, &std::free);
            GridOwner L, H;
            if (afm_search_likelihood(poses, np, &floor.g, &sp, &L.g, &H.g) != AFM_OK)
                die_detail("likelihood of office " + std::to_string(seed));
            std::vector<afm_viewpoint_t> vp(vpp.max_count), cov(vpp.max_count);
            size_t nv = 0, nc = 0;
            if (afm_search_viewpoints(&L.g, &H.g, &vpp, vp.data(), &nv) != AFM_OK)
                die_detail("viewpoints");
            if (nv > 0 && afm_search_coverage_viewpoints(&floor.g, &of.raw.g, nv, 0.5, nullptr, cov.data(), &nc) !=
                              AFM_OK)
                die_detail("coverage views");
            afm_search_eval_t ea{}, eb{};
            if (afm_search_eval_synth(of.room.get(), AFM_ITEM_MONITOR, vp.data(), nv, nullptr, &ea, nullptr) !=
                    AFM_OK ||
                afm_search_eval_synth(of.room.get(), AFM_ITEM_MONITOR, cov.data(), nc, nullptr, &eb, nullptr) !=
                    AFM_OK)
                die_detail("evaluation");
            const double ta = tour(pl.get(), start, vp, nv, seed), tb = tour(pl.get(), start, cov, nc, seed);
            c.views.add(ea, ta);
            c.cover.add(eb, tb);
            c.poses += np;
            char b[256];
            std::snprintf(b, sizeof b,
                          "; %s: %zu poses, %zu views, %zu with a monitor, %zu seen, tour %.1f m (coverage %zu, "
                          "%zu, %zu, %.1f m)",
                          source_name(c.source), np, ea.n_views, ea.views_with_object, ea.objects_seen, ta,
                          eb.n_views, eb.views_with_object, eb.objects_seen, tb);
            line += b;
            if (&c == &cols.front())
                line = std::to_string(ea.n_objects) + " monitors" + line;
        }
        if (!o.quiet)
            std::printf("office %d: %s\n", seed, line.c_str());
    }
    std::printf("\nActive search for monitors in synthetic offices %d..%d (afm-sim search; cf. Table 6.1)\n", o.seed0,
                o.seed1 - 1);
    std::printf("eq. 6.4 summed over the poses named, and as many views covering the floor evenly\n");
    if (o.min_probability > 0)
        std::printf("(likelihood: the cells with P(%s) >= %g, at their best pose)\n\n", o.affordance.c_str(),
                    o.min_probability);
    else
        std::printf("(likelihood: every cell with P(%s) > 0, at its best pose)\n\n", o.affordance.c_str());
    // The rows naming each pair's source and its poses fill the pair's
    // first column only.
    std::string sources = "poses eq. 6.4 sums over", poses = "poses in the offices";
    sources.resize(30, ' ');
    poses.resize(30, ' ');
    for (const Column &c : cols) {
        char b[64];
        std::snprintf(b, sizeof b, " %13s %13s", source_name(c.source), "");
        sources += b;
        std::snprintf(b, sizeof b, " %13zu %13s", c.poses, "");
        poses += b;
    }
    for (std::string *l : {&sources, &poses})
        l->erase(l->find_last_not_of(' ') + 1);
    std::printf("%s\n%-30s", sources.c_str(), "views");
    for (size_t i = 0; i < cols.size(); ++i)
        std::printf(" %13s %13s", "eq. 6.4", "even cover");
    std::printf("\n%s\n", poses.c_str());
    print_row("monitors in the offices", cols, [](const Sum &x) { return double(x.objects); }, " %13.0f");
    print_row("snaps taken", cols, [](const Sum &x) { return double(x.views); }, " %13.0f");
    print_row("snaps with a monitor in view", cols, [](const Sum &x) { return double(x.with); }, " %13.0f");
    print_row("monitors seen", cols, [](const Sum &x) { return double(x.seen); }, " %13.0f");
    print_row("share of monitors seen", cols,
              [](const Sum &x) { return x.objects ? 100.0 * double(x.seen) / double(x.objects) : 0.0; }, " %12.0f%%");
    print_row("share of snaps with a monitor", cols,
              [](const Sum &x) { return x.views ? 100.0 * double(x.with) / double(x.views) : 0.0; }, " %12.0f%%");
    print_row("tour length, m", cols, [](const Sum &x) { return x.tour; }, " %13.1f");
    std::printf("\n%zu work places (office chairs facing a desk or table), %zu of them facing a monitor;\n"
                "%zu monitors on what they face\n",
                wp.places, wp.facing_monitor, wp.monitors_faced);
    return 0;
}

} // namespace afm_sim
