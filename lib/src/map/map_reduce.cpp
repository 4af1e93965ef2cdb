// From pose scores to the map: the max over torso heights (the thesis's
// protocol, §3.4.2), the per-cell best pose and its probability, the
// positives, and the skeleton map by greedy non-maximum suppression.
#include "map/map_impl.h"

#include "features/pose_iter_impl.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace afm {
namespace map {

namespace {

double voxel_centre(const afm_scene_info_t &g, int axis, int i) { return g.origin[axis] + (i + 0.5) * g.resolution; }

afm_map_skeleton_t pose_at(const Layer &L, const afm_scene_info_t &g, size_t cell, int t, float score) {
    const int ix = static_cast<int>(cell % L.dims[0]), iy = static_cast<int>(cell / L.dims[0]);
    const size_t v = cell * L.dims[3] + t;
    afm_map_skeleton_t s{};
    s.x = static_cast<float>(voxel_centre(g, 0, L.first[0] + ix));
    s.y = static_cast<float>(voxel_centre(g, 1, L.first[1] + iy));
    s.z = static_cast<float>(voxel_centre(g, 2, L.z_cells[L.best_z[v]]));
    s.theta = static_cast<float>(L.it->theta[t]);
    s.score = score;
    s.probability = static_cast<float>(afm_model_probability(&L.model, score));
    s.collides = 0;
    return s;
}

} // namespace

void reduce(Layer &L, const afm_pose_iter_t *it, const std::vector<float> &scores, const afm_scene_info_t &g,
            const uint8_t *mask) {
    const int NX = it->dims[0], NY = it->dims[1], NZ = it->dims[2], NT = it->dims[3];
    const int ox = it->first[0] - L.first[0], oy = it->first[1] - L.first[1];
    const size_t plane = static_cast<size_t>(NX) * NY;
    // The cells with a mark at some heading, found plane by plane (the
    // mask's own order: reading it cell by cell would stride through it).
    std::vector<uint8_t> touched;
    if (mask) {
        touched.assign(plane, 0);
        for (int t = 0; t < NT; ++t)
            for (size_t at = 0; at < plane; ++at)
                touched[at] |= mask[plane * t + at];
    }
    for (int iy = 0; iy < NY; ++iy)
        for (int ix = 0; ix < NX; ++ix) {
            const size_t cell = static_cast<size_t>(iy + oy) * L.dims[0] + (ix + ox);
            const size_t at = static_cast<size_t>(iy) * NX + ix;
            if (mask && !touched[at])
                continue;
            const float *src = scores.data() + at * NZ * NT;
            float *vol = L.volume.data() + cell * NT;
            uint8_t *bz = L.best_z.data() + cell * NT;
            // Max over z; the lowest level wins a tie.
            for (int t = 0; t < NT; ++t) {
                if (mask && !mask[plane * t + at])
                    continue;
                vol[t] = src[t];
                bz[t] = 0;
                for (int iz = 1; iz < NZ; ++iz)
                    if (src[iz * NT + t] > vol[t]) {
                        vol[t] = src[iz * NT + t];
                        bz[t] = static_cast<uint8_t>(iz);
                    }
            }
            // The best heading; the first wins a tie.
            int bt = 0;
            for (int t = 1; t < NT; ++t)
                if (vol[t] > vol[bt])
                    bt = t;
            L.layers[AFM_MAP_SCORE][cell] = vol[bt];
            L.layers[AFM_MAP_THETA][cell] = static_cast<float>(it->theta[bt]);
            L.layers[AFM_MAP_Z][cell] = static_cast<float>(voxel_centre(g, 2, it->z_cells[bz[bt]]));
            L.layers[AFM_MAP_LIKELIHOOD][cell] = static_cast<float>(afm_model_probability(&L.model, vol[bt]));
        }
}

void extract(Layer &L, const afm_map_params_t &p, const afm_scene_info_t &g) {
    L.positives.clear();
    const size_t NT = L.dims[3], cells = static_cast<size_t>(L.dims[0]) * L.dims[1];
    for (size_t c = 0; c < cells; ++c)
        for (size_t t = 0; t < NT; ++t) {
            const float s = L.volume[c * NT + t];
            if (s > L.model.threshold)
                L.positives.push_back(pose_at(L, g, c, static_cast<int>(t), s));
        }
    // Greedy suppression, best score first (ties: volume order). Kept
    // skeletons are binned by cells of the radius, so each candidate checks
    // only the 3 x 3 bins around it.
    std::vector<size_t> order(L.positives.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return L.positives[a].score > L.positives[b].score; });
    L.skeletons.clear();
    const double r = p.nms_radius, r2 = r * r;
    const double bin = std::max(r, g.resolution);
    const int bx = static_cast<int>(std::ceil(L.dims[0] * g.resolution / bin)) + 1;
    const int by = static_cast<int>(std::ceil(L.dims[1] * g.resolution / bin)) + 1;
    const double x0 = g.origin[0] + L.first[0] * g.resolution, y0 = g.origin[1] + L.first[1] * g.resolution;
    std::vector<std::vector<size_t>> bins(static_cast<size_t>(bx) * by);
    for (size_t i : order) {
        const afm_map_skeleton_t &s = L.positives[i];
        const int cx = std::clamp(static_cast<int>((s.x - x0) / bin), 0, bx - 1);
        const int cy = std::clamp(static_cast<int>((s.y - y0) / bin), 0, by - 1);
        bool suppressed = false;
        for (int yy = std::max(0, cy - 1); yy <= std::min(by - 1, cy + 1) && !suppressed; ++yy)
            for (int xx = std::max(0, cx - 1); xx <= std::min(bx - 1, cx + 1) && !suppressed; ++xx)
                for (size_t k : bins[static_cast<size_t>(yy) * bx + xx]) {
                    const double dx = L.skeletons[k].x - s.x, dy = L.skeletons[k].y - s.y;
                    if (dx * dx + dy * dy <= r2) {
                        suppressed = true;
                        break;
                    }
                }
        if (suppressed)
            continue;
        bins[static_cast<size_t>(cy) * bx + cx].push_back(L.skeletons.size());
        L.skeletons.push_back(s);
    }
}

} // namespace map
} // namespace afm
