// A proxemic cost around predicted people: the oriented, asymmetric
// Gaussian of ROS social_navigation_layers' proxemic layer (Lu, Hershberger
// & Smart, "Layered costmaps for context-sensitive navigation", IROS 2014),
// longer in front of the person than behind and beside, placed at every
// skeleton of the skeleton map instead of at tracked people.
#include "afm/plan.h"

#include "common/internal.h"
#include "plan/planner_impl.h"

#include <algorithm>
#include <cmath>

extern "C" void afm_plan_proxemic_params_default(afm_plan_proxemic_params_t *p) {
    if (!p)
        return;
    p->amplitude = 10.0;
    p->sigma_front = 0.8;
    p->sigma_back = 0.5;
    p->sigma_side = 0.5;
    p->cutoff = 3.0;
    p->use_probability = 1;
}

namespace {

void check_sigma(double s, const char *name) {
    if (!(s > 0) || !(s <= 100))
        afm::fail(AFM_EINVAL, "proxemic: %s = %g m, expected a value in (0, 100]", name, s);
}

} // namespace

extern "C" int afm_plan_proxemic_cost(const afm_map_skeleton_t *skeletons, size_t n,
                                      const afm_plan_proxemic_params_t *params, const afm_grid_t *geometry,
                                      afm_grid_t *out) {
    return afm::guard([&] {
        afm::plan::check_grid(geometry, "geometry");
        if (!out || (n > 0 && !skeletons))
            afm::fail(AFM_EINVAL, "afm_plan_proxemic_cost: NULL argument");
        afm_plan_proxemic_params_t p;
        afm_plan_proxemic_params_default(&p);
        if (params)
            p = *params;
        if (!(p.amplitude >= 0) || !(p.amplitude <= AFM_PLAN_SOCIAL_MAX))
            afm::fail(AFM_EINVAL, "proxemic: amplitude %g, expected a value in [0, %g]", p.amplitude,
                      AFM_PLAN_SOCIAL_MAX);
        check_sigma(p.sigma_front, "sigma_front");
        check_sigma(p.sigma_back, "sigma_back");
        check_sigma(p.sigma_side, "sigma_side");
        if (!(p.cutoff > 0) || !(p.cutoff <= 10))
            afm::fail(AFM_EINVAL, "proxemic: cutoff %g standard deviations, expected a value in (0, 10]", p.cutoff);
        if (p.use_probability != 0 && p.use_probability != 1)
            afm::fail(AFM_EINVAL, "proxemic: use_probability = %d, expected 0 or 1", p.use_probability);
        for (size_t k = 0; k < n; ++k) {
            const afm_map_skeleton_t &s = skeletons[k];
            if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.theta) ||
                (p.use_probability && !std::isfinite(s.probability)))
                afm::fail(AFM_EINVAL, "proxemic: skeleton %zu has a non-finite pose or probability", k);
        }
        const afm_grid_t &G = *geometry;
        afm_grid_t g{};
        afm::plan::create_like(G, 0.0f, &g);
        const double reach = p.cutoff * std::max(p.sigma_front, std::max(p.sigma_back, p.sigma_side));
        const double c2 = p.cutoff * p.cutoff;
        for (size_t k = 0; k < n; ++k) {
            const afm_map_skeleton_t &s = skeletons[k];
            const double a =
                p.amplitude * (p.use_probability ? std::min(1.0, std::max(0.0, double(s.probability))) : 1.0);
            if (a <= 0)
                continue;
            const double c = std::cos(double(s.theta)), sn = std::sin(double(s.theta));
            // Clamped in double first: a far-away skeleton must not overflow int.
            auto idx = [](double v, int n) { return int(std::min(double(n), std::max(-1.0, std::floor(v)))); };
            const int x0 = std::max(0, idx((s.x - reach - G.origin_x) / G.resolution, G.nx));
            const int x1 = std::min(G.nx - 1, idx((s.x + reach - G.origin_x) / G.resolution, G.nx));
            const int y0 = std::max(0, idx((s.y - reach - G.origin_y) / G.resolution, G.ny));
            const int y1 = std::min(G.ny - 1, idx((s.y + reach - G.origin_y) / G.resolution, G.ny));
            for (int iy = y0; iy <= y1; ++iy)
                for (int ix = x0; ix <= x1; ++ix) {
                    const double dx = G.origin_x + (ix + 0.5) * G.resolution - s.x;
                    const double dy = G.origin_y + (iy + 0.5) * G.resolution - s.y;
                    const double f = c * dx + sn * dy, side = -sn * dx + c * dy;
                    const double sf = f >= 0 ? p.sigma_front : p.sigma_back;
                    const double m = (f / sf) * (f / sf) + (side / p.sigma_side) * (side / p.sigma_side);
                    if (m > c2)
                        continue;
                    float &cell = g.cells[size_t(iy) * size_t(G.nx) + size_t(ix)];
                    cell = std::max(cell, float(std::min(AFM_PLAN_SOCIAL_MAX, a * std::exp(-0.5 * m))));
                }
        }
        *out = g;
    });
}
