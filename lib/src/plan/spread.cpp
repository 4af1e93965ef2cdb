// A social cost spread over a disc: every cell takes the highest cost within
// the radius (a grey-scale dilation). Eq. 7.1's likelihood sits at the
// torso's cell, which the chair blocks; spread over the personal space it
// reaches the cells the robot passes.
//
// The disc is a stack of row spans, one half-width per row offset. Each input
// row is dilated along x once per half-width (each a dilation of the last by
// one cell, O(nx)), and each output row takes the max of the input rows'
// dilations at its offsets: O(nx·ny·k) for a radius of k cells.
#include "afm/plan.h"

#include "common/internal.h"
#include "plan/planner_impl.h"

#include <algorithm>
#include <cmath>
#include <vector>

extern "C" int afm_plan_social_spread(const afm_grid_t *social, double radius, afm_grid_t *out) {
    return afm::guard([&] {
        afm::plan::check_grid(social, "social cost");
        if (!out)
            afm::fail(AFM_EINVAL, "afm_plan_social_spread: NULL argument");
        if (!(radius >= 0 && radius <= 1000))
            afm::fail(AFM_EINVAL, "afm_plan_social_spread: radius %g m, expected a value in [0, 1000]", radius);
        const afm_grid_t &G = *social;
        const int nx = G.nx, ny = G.ny;
        const double res = G.resolution, lim = radius * radius * (1 + 1e-9);
        // The disc's half-width at each row offset dy = 0 … k (cell centres
        // within the radius, inclusive); no row offset can reach beyond the grid.
        const int k = int(std::min(double(std::max(nx, ny)), std::floor(radius / res)));
        std::vector<int> half(size_t(k) + 1, -1);
        int kmax = 0;
        for (int dy = 0; dy <= k; ++dy)
            for (int h = k; h >= 0; --h)
                if ((double(h) * h + double(dy) * dy) * res * res <= lim) {
                    half[size_t(dy)] = h;
                    kmax = std::max(kmax, h);
                    break;
                }
        afm_grid_t g{};
        afm::plan::create_like(G, 0.0f, &g);
        std::vector<float> R((size_t(kmax) + 1) * size_t(nx));
        for (int yi = 0; yi < ny; ++yi) {
            float *r0 = R.data();
            const float *in = &G.cells[size_t(yi) * size_t(nx)];
            for (int x = 0; x < nx; ++x)
                r0[x] = std::isfinite(in[x]) && in[x] > 0.0f ? in[x] : 0.0f; // as afm_plan_social_cost
            for (int h = 1; h <= kmax; ++h) {
                const float *p = &R[size_t(h - 1) * size_t(nx)];
                float *q = &R[size_t(h) * size_t(nx)];
                for (int x = 0; x < nx; ++x)
                    q[x] = std::max({p[x], p[std::max(0, x - 1)], p[std::min(nx - 1, x + 1)]});
            }
            for (int dy = -k; dy <= k; ++dy) {
                const int h = half[size_t(std::abs(dy))], yo = yi - dy;
                if (h < 0 || yo < 0 || yo >= ny)
                    continue;
                const float *q = &R[size_t(h) * size_t(nx)];
                float *o = &g.cells[size_t(yo) * size_t(nx)];
                for (int x = 0; x < nx; ++x)
                    o[x] = std::max(o[x], q[x]);
            }
        }
        *out = g;
    });
}
