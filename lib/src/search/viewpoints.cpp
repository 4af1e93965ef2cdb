// Picking viewpoints from the likelihood of eq. 6.4 (thesis §6.2.2: "locations
// with highest likelihood values … are selected"): greedy non-maximum
// suppression, so that two picks are never within the suppression radius.
#include "afm/search.h"

#include "common/internal.h"
#include "plan/planner_impl.h"

#include <algorithm>
#include <cmath>
#include <vector>

extern "C" void afm_viewpoint_params_default(afm_viewpoint_params_t *p) {
    if (!p)
        return;
    p->max_count = 20;
    p->radius = 1.0;
    p->min_relative = 0.05;
}

extern "C" int afm_search_viewpoints(const afm_grid_t *likelihood, const afm_grid_t *heading,
                                     const afm_viewpoint_params_t *params, afm_viewpoint_t *out, size_t *n) {
    return afm::guard([&] {
        afm::plan::check_grid(likelihood, "likelihood");
        if (!out || !n)
            afm::fail(AFM_EINVAL, "afm_search_viewpoints: NULL argument");
        afm_viewpoint_params_t p;
        afm_viewpoint_params_default(&p);
        if (params)
            p = *params;
        if (p.max_count < 1 || p.max_count > 100000)
            afm::fail(AFM_EINVAL, "viewpoints: max_count = %zu, expected 1..100000", p.max_count);
        if (!(p.radius >= 0) || !(p.radius <= 1000))
            afm::fail(AFM_EINVAL, "viewpoints: radius = %g m, expected a value in [0, 1000]", p.radius);
        if (!(p.min_relative >= 0) || !(p.min_relative <= 1))
            afm::fail(AFM_EINVAL, "viewpoints: min_relative = %g, expected a value in [0, 1]", p.min_relative);
        if (heading) {
            afm::plan::check_grid(heading, "heading");
            if (!afm::plan::same_geometry(*heading, *likelihood))
                afm::fail(AFM_EMISMATCH, "viewpoints: the heading grid's geometry differs from the likelihood's");
        }
        const afm_grid_t &G = *likelihood;
        const size_t cells = size_t(G.nx) * size_t(G.ny);
        float best = 0;
        for (size_t i = 0; i < cells; ++i)
            if (G.cells[i] > best) // NaN never wins
                best = G.cells[i];
        std::vector<uint32_t> order;
        if (best > 0) {
            const float floor_v = float(p.min_relative * double(best));
            for (size_t i = 0; i < cells; ++i)
                if (G.cells[i] > 0 && G.cells[i] >= floor_v)
                    order.push_back(uint32_t(i));
        }
        std::stable_sort(order.begin(), order.end(),
                         [&](uint32_t a, uint32_t b) { return G.cells[a] > G.cells[b]; });
        const double r2 = p.radius * p.radius;
        std::vector<afm_viewpoint_t> picked;
        for (uint32_t i : order) {
            if (picked.size() == p.max_count)
                break;
            const double x = G.origin_x + (double(i % uint32_t(G.nx)) + 0.5) * G.resolution;
            const double y = G.origin_y + (double(i / uint32_t(G.nx)) + 0.5) * G.resolution;
            bool clear = true;
            for (const afm_viewpoint_t &v : picked)
                if ((v.x - x) * (v.x - x) + (v.y - y) * (v.y - y) <= r2) {
                    clear = false;
                    break;
                }
            if (!clear)
                continue;
            double th = heading ? double(heading->cells[i]) : 0.0;
            if (!std::isfinite(th))
                th = 0;
            th = std::fmod(th, 2 * M_PI);
            if (th < 0)
                th += 2 * M_PI;
            picked.push_back({x, y, th, double(G.cells[i])});
        }
        std::copy(picked.begin(), picked.end(), out);
        *n = picked.size();
    });
}
