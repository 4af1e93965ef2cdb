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

namespace afm_sim {

using afm_tools::die_detail;

int run_search(const Options &o, const afm_model_t *model) {
    struct Sum {
        size_t objects = 0, views = 0, with = 0, seen = 0;
        double tour = 0;
    } aff, base;
    afm_search_params_t sp;
    afm_search_params_default(&sp);
    for (int seed = o.seed0; seed < o.seed1; ++seed) {
        Office of;
        build_office(o, model, seed, of);
        // The robot enters by the door: of the stops of the scan's walk, the
        // one that reaches the most floor; everything is judged on the floor
        // reachable from there.
        size_t ncam = 0;
        const double *cam = afm_synth_room_camera_path(of.room.get(), &ncam);
        double start[2] = {0, 0};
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
            die_detail("office " + std::to_string(seed) + ": no stop of the walk is on free floor");
        GridOwner floor;
        reachable(of.obstacles.g, start, &floor);
        GridOwner L, H;
        if (afm_search_likelihood(of.skeletons.data(), of.skeletons.size(), &floor.g, &sp, &L.g, &H.g) != AFM_OK)
            die_detail("likelihood of office " + std::to_string(seed));
        afm_viewpoint_params_t vpp;
        afm_viewpoint_params_default(&vpp);
        std::vector<afm_viewpoint_t> vp(vpp.max_count), cov(vpp.max_count);
        size_t nv = 0, nc = 0;
        if (afm_search_viewpoints(&L.g, &H.g, &vpp, vp.data(), &nv) != AFM_OK)
            die_detail("viewpoints");
        if (nv > 0 && afm_search_coverage_viewpoints(&floor.g, &of.raw.g, nv, 0.5, nullptr, cov.data(),
                                                     &nc) != AFM_OK)
            die_detail("coverage views");
        afm_search_eval_t ea{}, eb{};
        if (afm_search_eval_synth(of.room.get(), AFM_ITEM_MONITOR, vp.data(), nv, nullptr, &ea, nullptr) != AFM_OK ||
            afm_search_eval_synth(of.room.get(), AFM_ITEM_MONITOR, cov.data(), nc, nullptr, &eb, nullptr) != AFM_OK)
            die_detail("evaluation");
        Planner pl(afm_planner_create(&floor.g, nullptr));
        std::vector<size_t> order(std::max(nv, nc) + 1);
        size_t no = 0;
        double ta = 0, tb = 0;
        // Every view stands on the reachable floor, so every view is toured.
        size_t no2 = 0;
        if (afm_search_tour(pl.get(), start, vp.data(), nv, 0.0, nullptr, order.data(), &no, &ta) != AFM_OK ||
            afm_search_tour(pl.get(), start, cov.data(), nc, 0.0, nullptr, order.data(), &no2, &tb) != AFM_OK)
            die_detail("tours");
        if (no != nv || no2 != nc)
            die_detail("office " + std::to_string(seed) + ": a view is unreachable");
        aff.objects += ea.n_objects, aff.views += ea.n_views, aff.with += ea.views_with_object,
            aff.seen += ea.objects_seen, aff.tour += ta;
        base.objects += eb.n_objects, base.views += eb.n_views, base.with += eb.views_with_object,
            base.seen += eb.objects_seen, base.tour += tb;
        if (!o.quiet)
            std::printf("office %d: %zu monitors, %zu skeletons; eq. 6.4: %zu views, %zu with a monitor, %zu "
                        "monitors seen, tour %.1f m; coverage: %zu views, %zu with, %zu seen, tour %.1f m\n",
                        seed, ea.n_objects, of.skeletons.size(), ea.n_views, ea.views_with_object, ea.objects_seen,
                        ta, eb.n_views, eb.views_with_object, eb.objects_seen, tb);

    }
    std::printf("\nActive search for monitors in synthetic offices %d..%d (afm-sim search; cf. Table 6.1)\n", o.seed0,
                o.seed1 - 1);
    std::printf("%-36s %14s %14s\n", "measure", "eq. 6.4 views", "even coverage");
    std::printf("%-36s %14zu %14zu\n", "monitors in the offices", aff.objects, base.objects);
    std::printf("%-36s %14zu %14zu\n", "snaps taken", aff.views, base.views);
    std::printf("%-36s %14zu %14zu\n", "snaps with a monitor in view", aff.with, base.with);
    std::printf("%-36s %14zu %14zu\n", "monitors seen", aff.seen, base.seen);
    std::printf("%-36s %13.0f%% %13.0f%%\n", "share of monitors seen",
                aff.objects ? 100.0 * double(aff.seen) / double(aff.objects) : 0.0,
                base.objects ? 100.0 * double(base.seen) / double(base.objects) : 0.0);
    std::printf("%-36s %13.0f%% %13.0f%%\n", "share of snaps with a monitor",
                aff.views ? 100.0 * double(aff.with) / double(aff.views) : 0.0,
                base.views ? 100.0 * double(base.with) / double(base.views) : 0.0);
    std::printf("%-36s %14.1f %14.1f\n", "tour length, m", aff.tour, base.tour);
    return 0;
}


} // namespace afm_sim
