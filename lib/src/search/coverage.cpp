// The object-search baseline of afm/search_eval.h: views that cover the free
// floor evenly, picked greedily (the classic set-cover approximation), blind
// to where people are.
#include "afm/search_eval.h"

#include "common/internal.h"
#include "plan/planner_impl.h"
#include "search/search_impl.h"

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace {

// True when the segment between two map points crosses no blocked cell of g
// (sampled every half cell).
bool line_of_sight(const afm_grid_t &g, double x0, double y0, double x1, double y1) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int steps = int(std::ceil(len / (0.5 * g.resolution)));
    for (int s = 0; s <= steps; ++s) {
        const double t = steps ? double(s) / steps : 0.0;
        int ix, iy;
        if (afm_grid_cell_of(&g, x0 + t * (x1 - x0), y0 + t * (y1 - y0), &ix, &iy) != AFM_OK)
            return false;
        if (!afm::plan::cell_free(g.cells[size_t(iy) * size_t(g.nx) + size_t(ix)]))
            return false;
    }
    return true;
}

} // namespace

extern "C" int afm_search_coverage_viewpoints(const afm_grid_t *robot, const afm_grid_t *sight, size_t k,
                                              double spacing, const afm_camera_params_t *cam, afm_viewpoint_t *out,
                                              size_t *n) {
    return afm::guard([&] {
        afm::plan::check_grid(robot, "robot");
        afm::plan::check_grid(sight, "sight");
        if (!afm::plan::same_geometry(*robot, *sight))
            afm::fail(AFM_EMISMATCH, "coverage: the sight grid's geometry differs from the robot grid's");
        if (!out || !n || k == 0)
            afm::fail(AFM_EINVAL, "afm_search_coverage_viewpoints: NULL argument or k = 0");
        if (!(spacing >= robot->resolution) || !(spacing <= 100))
            afm::fail(AFM_EINVAL, "coverage: spacing %g m, expected [resolution, 100]", spacing);
        afm_camera_params_t c;
        afm_camera_params_default(&c);
        if (cam)
            c = *cam;
        afm::search::check_camera(c);
        const afm_grid_t &G = *robot;
        auto free_at = [&](int ix, int iy) { return afm::plan::cell_free(G.cells[size_t(iy) * size_t(G.nx) + size_t(ix)]); };
        auto cx = [&](int ix) { return G.origin_x + (ix + 0.5) * G.resolution; };
        auto cy = [&](int iy) { return G.origin_y + (iy + 0.5) * G.resolution; };
        const int cstep = std::max(1, int(std::lround(spacing / G.resolution)));
        const int tstep = std::max(1, int(std::lround(0.2 / G.resolution)));
        std::vector<std::pair<int, int>> targets;
        for (int iy = tstep / 2; iy < G.ny; iy += tstep)
            for (int ix = tstep / 2; ix < G.nx; ix += tstep)
                if (free_at(ix, iy))
                    targets.push_back({ix, iy});
        struct Cand {
            double x, y, theta;
            std::vector<uint32_t> covers;
        };
        std::vector<Cand> cands;
        const double half = c.fov_h / 2;
        for (int iy = cstep / 2; iy < G.ny; iy += cstep)
            for (int ix = cstep / 2; ix < G.nx; ix += cstep) {
                if (!free_at(ix, iy))
                    continue;
                for (int h = 0; h < 8; ++h) {
                    Cand cd{cx(ix), cy(iy), M_PI / 4 * h, {}};
                    for (size_t t = 0; t < targets.size(); ++t) {
                        const double tx = cx(targets[t].first), ty = cy(targets[t].second);
                        const double d = std::hypot(tx - cd.x, ty - cd.y);
                        if (d < c.range_min || d > c.range_max)
                            continue;
                        double a = std::atan2(ty - cd.y, tx - cd.x) - cd.theta;
                        a -= 2 * M_PI * std::floor((a + M_PI) / (2 * M_PI));
                        if (std::fabs(a) > half)
                            continue;
                        if (line_of_sight(*sight, cd.x, cd.y, tx, ty))
                            cd.covers.push_back(uint32_t(t));
                    }
                    cands.push_back(std::move(cd));
                }
            }
        std::vector<bool> covered(targets.size(), false), used(cands.size(), false);
        std::vector<afm_viewpoint_t> picked;
        while (picked.size() < k) {
            size_t best = cands.size(), best_gain = 0;
            for (size_t i = 0; i < cands.size(); ++i) {
                if (used[i])
                    continue;
                size_t gain = 0;
                for (uint32_t t : cands[i].covers)
                    gain += !covered[t];
                if (gain > best_gain) {
                    best_gain = gain;
                    best = i;
                }
            }
            if (best == cands.size())
                break;
            used[best] = true;
            for (uint32_t t : cands[best].covers)
                covered[t] = true;
            picked.push_back({cands[best].x, cands[best].y, cands[best].theta, double(best_gain)});
        }
        for (size_t i = 0; i < picked.size(); ++i)
            out[i] = picked[i];
        *n = picked.size();
    });
}
