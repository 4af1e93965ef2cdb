#include "picture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace afm_test {
namespace {

struct GridDeleter {
    afm_grid_t *g;
    ~GridDeleter() { afm_grid_free(g); }
};

double angle_between(double a, double b) {
    const double d = std::fmod(std::fabs(a - b), 2 * M_PI);
    return std::min(d, 2 * M_PI - d);
}

} // namespace

void write_picture(const std::string &path, const std::string &title, const char *affordance, const Scored &s) {
    int dims[4];
    afm_pose_iter_dims(s.it, dims, nullptr);
    const int NX = dims[0], NY = dims[1], NZ = dims[2], NT = dims[3];
    afm_pose_t p0;
    if (afm_pose_iter_get(s.it, 0, &p0, nullptr) != AFM_OK)
        throw std::runtime_error(afm_error_detail());
    afm_scene_info_t info;
    afm_scene_info(s.scene, &info);
    const double res = info.resolution;
    // Per (x, y, θ) cell: the best score over z, and whether any z is truth.
    const size_t cells = static_cast<size_t>(NX) * NY * NT;
    std::vector<float> best(cells, -INFINITY);
    std::vector<uint8_t> truth(cells, 0);
    for (size_t c = 0; c < cells; ++c) {
        const size_t xy = c / NT, t = c % NT;
        for (int z = 0; z < NZ; ++z) {
            const size_t i = (xy * NZ + z) * NT + t;
            best[c] = std::max(best[c], s.scores[i]);
            truth[c] |= s.positive[i];
        }
    }
    afm_grid_t heat;
    if (afm_grid_create(&heat, NX, NY, res, p0.x - res / 2, p0.y - res / 2, NAN) != AFM_OK)
        throw std::runtime_error(afm_error_detail());
    GridDeleter keep{&heat};
    std::vector<afm_map_skeleton_t> marks;
    std::vector<std::vector<double>> squares;
    float top = s.threshold;
    for (int iy = 0; iy < NY; ++iy)
        for (int ix = 0; ix < NX; ++ix) {
            const size_t xy = static_cast<size_t>(iy) * NX + ix;
            float cell_best = -INFINITY;
            int truth_t = -1;
            for (int t = 0; t < NT; ++t) {
                cell_best = std::max(cell_best, best[xy * NT + t]);
                if (truth[xy * NT + t] && (truth_t < 0 || best[xy * NT + t] > best[xy * NT + truth_t]))
                    truth_t = t;
            }
            heat.cells[xy] = cell_best;
            top = std::max(top, cell_best);
            const double x0 = heat.origin_x + ix * res, y0 = heat.origin_y + iy * res;
            if (cell_best >= s.threshold)
                squares.push_back({x0, y0, x0 + res, y0, x0 + res, y0 + res, x0, y0 + res, x0, y0});
            if (truth_t < 0)
                continue;
            bool found = false;
            for (int t = 0; t < NT && !found; ++t) {
                if (!truth[xy * NT + t])
                    continue;
                for (int u = 0; u < NT && !found; ++u)
                    found = best[xy * NT + u] >= s.threshold &&
                            angle_between(2 * M_PI * t / NT, 2 * M_PI * u / NT) <= s.tolerance + 1e-9;
            }
            afm_map_skeleton_t m{};
            m.x = static_cast<float>(x0 + res / 2);
            m.y = static_cast<float>(y0 + res / 2);
            m.theta = static_cast<float>(2 * M_PI * truth_t / NT);
            m.score = best[xy * NT + truth_t];
            m.probability = found ? 1.0f : 0.0f;
            marks.push_back(m);
        }
    std::vector<afm_render_line_t> lines;
    for (const std::vector<double> &sq : squares) {
        afm_render_line_t l{};
        l.xy = sq.data();
        l.n = sq.size() / 2;
        l.rgb[0] = 0, l.rgb[1] = 170, l.rgb[2] = 255;
        l.width = 1;
        lines.push_back(l);
    }
    if (!lines.empty())
        lines[0].label = "predicted";
    afm_render_overlay_t o{};
    o.title = title.c_str();
    o.heat = &heat;
    o.heat_lo = s.threshold - 6;
    o.heat_hi = std::max(static_cast<double>(top), o.heat_lo + 1);
    o.heat_label = "best score";
    o.lines = lines.data();
    o.n_lines = lines.size();
    o.skeletons = marks.data();
    o.n_skeletons = marks.size();
    o.skeleton_affordance = affordance;
    const std::string legend = "truth (" + std::to_string(marks.size()) + " cells; filled: found)";
    o.skeleton_label = legend.c_str();
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    rp.pixels_per_voxel = 10;
    if (afm_render_plan_png(s.scene, &o, &rp, path.c_str()) != AFM_OK)
        throw std::runtime_error(afm_error_detail());
}

} // namespace afm_test
