// Unseen space of a single view (afm_scene_unseen): a voxel is seen when it
// holds a point or a ray from the sensor to a point passes through it; the
// rest — behind surfaces, outside the field of view — is unknown, not free.
//
// Each ray is clipped to the grid (slabs) and walked voxel by voxel
// (Amanatides & Woo, "A fast voxel traversal algorithm", 1987). Written here
// rather than taken from OctoMap's computeRayKeys: that walks an octree's
// key space at its own resolution, and the scene's grid is neither.
#include "scene/scene_impl.h"

#include "io/cloud_impl.h"

#include <algorithm>
#include <cmath>

namespace afm {
namespace scene {
namespace {

// The part [t0, t1] of o + t·d, t in [0, 1], inside the box [lo, hi]; false
// when it misses the box.
bool clip(const double o[3], const double d[3], const double lo[3], const double hi[3], double &t0, double &t1) {
    t0 = 0, t1 = 1;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) {
            if (o[a] < lo[a] || o[a] > hi[a])
                return false;
            continue;
        }
        double u = (lo[a] - o[a]) / d[a], v = (hi[a] - o[a]) / d[a];
        if (u > v)
            std::swap(u, v);
        t0 = std::max(t0, u);
        t1 = std::min(t1, v);
        if (t0 > t1)
            return false;
    }
    return true;
}

// Marks every voxel the segment o → p crosses as seen (0), up to but not
// including p's own voxel (it holds the point and is seen anyway).
void walk(afm_scene &s, const double o[3], const double p[3]) {
    const afm_scene_info_t &g = s.info;
    const double res = g.resolution;
    double d[3], lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        d[a] = p[a] - o[a];
        lo[a] = g.origin[a];
    }
    hi[0] = lo[0] + g.nx * res, hi[1] = lo[1] + g.ny * res, hi[2] = lo[2] + g.nz * res;
    double t0, t1;
    if (!clip(o, d, lo, hi, t0, t1))
        return;
    const int n[3] = {g.nx, g.ny, g.nz};
    int v[3], step[3], end[3];
    double next[3], delta[3];
    for (int a = 0; a < 3; ++a) {
        // The voxel where the clipped ray enters, and the point's voxel.
        const double e = o[a] + t0 * d[a];
        v[a] = std::min(std::max(static_cast<int>(std::floor((e - lo[a]) / res)), 0), n[a] - 1);
        end[a] = static_cast<int>(std::floor((p[a] - lo[a]) / res));
        step[a] = d[a] > 0 ? 1 : d[a] < 0 ? -1 : 0;
        if (step[a] == 0) {
            next[a] = delta[a] = INFINITY;
            continue;
        }
        const double boundary = lo[a] + (v[a] + (step[a] > 0 ? 1 : 0)) * res;
        next[a] = (boundary - o[a]) / d[a];
        delta[a] = res / std::fabs(d[a]);
    }
    // At most the voxels of the grid's diagonal, whatever rounding does.
    for (int guard = n[0] + n[1] + n[2] + 3; guard > 0; --guard) {
        if (v[0] == end[0] && v[1] == end[1] && v[2] == end[2])
            return;
        s.unseen[s.index(v[0], v[1], v[2])] = 0;
        const int a = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
        if (next[a] > t1)
            return;
        v[a] += step[a];
        if (v[a] < 0 || v[a] >= n[a])
            return;
        next[a] += delta[a];
    }
}

} // namespace

void mark_unseen(const afm_cloud &cloud, afm_scene &s) {
    s.unseen.assign(s.occupancy.size(), 1);
    for (size_t i = 0; i < s.occupancy.size(); ++i)
        if (s.occupancy[i])
            s.unseen[i] = 0;
    const size_t n = cloud.xyz.size() / 3;
    for (size_t i = 0; i < n; ++i) {
        const double p[3] = {cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]};
        walk(s, cloud.origin, p);
    }
    // A point's voxel is seen even when it holds fewer than min_points.
    for (size_t i = 0; i < n; ++i) {
        const int x = s.cell_of(cloud.xyz[3 * i], 0), y = s.cell_of(cloud.xyz[3 * i + 1], 1),
                  z = s.cell_of(cloud.xyz[3 * i + 2], 2);
        if (s.inside(x, y, z))
            s.unseen[s.index(x, y, z)] = 0;
    }
    s.info.n_unseen = static_cast<uint64_t>(std::count(s.unseen.begin(), s.unseen.end(), uint8_t{1}));
}

} // namespace scene
} // namespace afm
