// Inflation of an obstacle grid by the robot's radius with the exact 2D
// Euclidean distance transform (the scene's EDT on a one-voxel-thick grid):
// exact at every cell, linear in the grid size whatever the radius.
#include "afm/plan.h"

#include "common/internal.h"
#include "plan/planner_impl.h"
#include "scene/edt_impl.h"

#include <cmath>
#include <vector>

extern "C" int afm_plan_inflate(const afm_grid_t *obstacles, double radius, afm_grid_t *out) {
    return afm::guard([&] {
        afm::plan::check_grid(obstacles, "obstacle");
        if (!out)
            afm::fail(AFM_EINVAL, "afm_plan_inflate: out is NULL");
        if (out == obstacles)
            afm::fail(AFM_EINVAL, "afm_plan_inflate: out aliases obstacles");
        if (!(radius >= 0) || !std::isfinite(radius))
            afm::fail(AFM_EINVAL, "afm_plan_inflate: radius %g m, expected a finite value >= 0", radius);
        const int nx = obstacles->nx, ny = obstacles->ny;
        afm::edt::check_shape(nx, ny, 1);
        const size_t n = size_t(nx) * size_t(ny);
        std::vector<uint8_t> occ(n);
        for (size_t i = 0; i < n; ++i)
            occ[i] = afm::plan::cell_free(obstacles->cells[i]) ? 0 : 1;
        std::vector<uint32_t> sq(n);
        afm::edt::compute_sq(occ.data(), nx, ny, 1, 1, sq.data());
        // Squared distances are integers (cells²): compare against the
        // radius in cells², with a hair of slack so that a radius of exactly
        // k cells includes distance k despite rounding in the division.
        const double lim = (radius / obstacles->resolution) * (radius / obstacles->resolution) * (1 + 1e-12);
        afm_grid_t g{};
        afm::plan::create_like(*obstacles, 0.0f, &g);
        for (size_t i = 0; i < n; ++i)
            g.cells[i] = (occ[i] || (sq[i] != UINT32_MAX && double(sq[i]) <= lim)) ? 1.0f : 0.0f;
        *out = g;
    });
}
