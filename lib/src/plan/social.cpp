// The social cost of eq. 7.1: g_S proportional to the affordance
// likelihood, in [0, 10] (§7.5), resampled onto the planning grid.
#include "afm/plan.h"

#include "common/internal.h"
#include "plan/planner_impl.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

// Index along one axis of the likelihood grid's cell holding coordinate c,
// or -1 outside.
int cell_index(double c, double origin, double res, int n) {
    const double f = std::floor((c - origin) / res);
    return (f >= 0 && f < n) ? int(f) : -1;
}

} // namespace

extern "C" int afm_plan_social_cost(const afm_grid_t *likelihoods, size_t n, int combine, double scale,
                                    const afm_grid_t *geometry, afm_grid_t *out) {
    return afm::guard([&] {
        afm::plan::check_grid(geometry, "geometry");
        if (!out || (n > 0 && !likelihoods))
            afm::fail(AFM_EINVAL, "afm_plan_social_cost: NULL argument");
        if (combine != AFM_PLAN_COMBINE_MAX && combine != AFM_PLAN_COMBINE_SUM)
            afm::fail(AFM_EINVAL, "afm_plan_social_cost: combine = %d, expected AFM_PLAN_COMBINE_MAX or _SUM",
                      combine);
        if (!(scale >= 0) || !std::isfinite(scale))
            afm::fail(AFM_EINVAL, "afm_plan_social_cost: scale %g, expected a finite value >= 0", scale);
        for (size_t a = 0; a < n; ++a)
            afm::plan::check_grid(&likelihoods[a], ("likelihood " + std::to_string(a)).c_str());
        const afm_grid_t &G = *geometry;
        std::vector<float> acc(size_t(G.nx) * size_t(G.ny), 0.0f);
        std::vector<int> col(size_t(G.nx));
        for (size_t a = 0; a < n; ++a) {
            const afm_grid_t &L = likelihoods[a];
            for (int ix = 0; ix < G.nx; ++ix)
                col[size_t(ix)] = cell_index(G.origin_x + (ix + 0.5) * G.resolution, L.origin_x, L.resolution, L.nx);
            for (int iy = 0; iy < G.ny; ++iy) {
                const int ly = cell_index(G.origin_y + (iy + 0.5) * G.resolution, L.origin_y, L.resolution, L.ny);
                if (ly < 0)
                    continue;
                float *row = &acc[size_t(iy) * size_t(G.nx)];
                const float *lrow = &L.cells[size_t(ly) * size_t(L.nx)];
                for (int ix = 0; ix < G.nx; ++ix) {
                    const int lx = col[size_t(ix)];
                    if (lx < 0)
                        continue;
                    float v = lrow[lx];
                    if (!std::isfinite(v) || v < 0.0f)
                        v = 0.0f;
                    row[ix] = combine == AFM_PLAN_COMBINE_MAX ? std::max(row[ix], v) : row[ix] + v;
                }
            }
        }
        afm_grid_t g{};
        afm::plan::create_like(G, 0.0f, &g);
        for (size_t i = 0; i < acc.size(); ++i)
            g.cells[i] = float(std::min(AFM_PLAN_SOCIAL_MAX, std::max(0.0, scale * double(acc[i]))));
        *out = g;
    });
}
