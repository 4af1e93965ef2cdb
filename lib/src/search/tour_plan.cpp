// The object-search tour on the planning grid: path costs between the start
// and every reachable viewpoint (one Dijkstra per node, so each entry equals
// the A* cost, directed for the planner's cell reading), then the visiting
// order.
#include "afm/search.h"

#include "common/internal.h"
#include "plan/planner_impl.h"

#include <cmath>
#include <vector>

extern "C" int afm_search_tour(afm_planner_t *planner, const double start[2], const afm_viewpoint_t *vp, size_t n,
                               double w, const afm_tour_params_t *params, size_t *order, size_t *n_order,
                               double *total) {
    return afm::guard([&] {
        if (!planner || !start || (n > 0 && (!vp || !order)) || !n_order || !total)
            afm::fail(AFM_EINVAL, "afm_search_tour: NULL argument");
        afm_grid_t obst{};
        afm_planner_grids(planner, &obst, nullptr);
        // Viewpoints that can be entered at all.
        std::vector<size_t> kept;
        std::vector<double> xy;
        for (size_t i = 0; i < n; ++i) {
            int ix, iy;
            if (afm_grid_cell_of(&obst, vp[i].x, vp[i].y, &ix, &iy) != AFM_OK)
                continue;
            if (!afm::plan::cell_free(obst.cells[size_t(iy) * size_t(obst.nx) + size_t(ix)]))
                continue;
            kept.push_back(i);
            xy.push_back(vp[i].x);
            xy.push_back(vp[i].y);
        }
        std::vector<double> from_start(kept.size());
        int rc = afm_planner_costs(planner, start, xy.data(), kept.size(), w, from_start.data());
        if (rc != AFM_OK)
            afm::fail(rc, "%s", afm_error_detail());
        // Those reachable from the start; the grid is undirected, so they
        // reach each other too.
        std::vector<size_t> nodes;
        std::vector<double> nxy;
        for (size_t k = 0; k < kept.size(); ++k)
            if (std::isfinite(from_start[k])) {
                nodes.push_back(k);
                nxy.push_back(xy[2 * k]);
                nxy.push_back(xy[2 * k + 1]);
            }
        const size_t m = nodes.size() + 1;
        std::vector<double> cost(m * m, 0.0), row(m - 1);
        for (size_t a = 1; a < m; ++a)
            cost[a] = from_start[nodes[a - 1]];
        for (size_t a = 1; a < m; ++a) {
            rc = afm_planner_costs(planner, &nxy[2 * (a - 1)], nxy.data(), m - 1, w, row.data());
            if (rc != AFM_OK)
                afm::fail(rc, "%s", afm_error_detail());
            // Back to the start: never used by an open tour (and only the
            // line reading's costs are symmetric), so any finite value.
            cost[a * m] = from_start[nodes[a - 1]];
            for (size_t b = 1; b < m; ++b) {
                if (!std::isfinite(row[b - 1]))
                    afm::fail(AFM_EINTERNAL, "tour: viewpoints %zu and %zu reach the start but not each other",
                              kept[nodes[a - 1]], kept[nodes[b - 1]]);
                cost[a * m + b] = row[b - 1];
            }
        }
        std::vector<size_t> ord(m);
        double sum = 0;
        rc = afm_search_tour_order(cost.data(), m, params, ord.data(), &sum);
        if (rc != AFM_OK)
            afm::fail(rc, "%s", afm_error_detail());
        for (size_t i = 1; i < m; ++i)
            order[i - 1] = kept[nodes[ord[i] - 1]];
        *n_order = m - 1;
        *total = sum;
    });
}
