// Sizing the voxel grid, binning points into fine cells, and occupancy.
//
// Points are binned into 'fine cells' of half a voxel per side. They carry the
// moments that local PCA needs (normals.cpp), and eight of them make a voxel,
// so occupancy and voxel normals follow by summing. Fine cells are kept as a
// sorted vector rather than a dense grid: a 12 m × 12 m × 5 m scene at 0.10 m
// has 5.8 M fine cells, of which a scan occupies a few percent.
#include "scene/scene_impl.h"

#include "common/internal.h"
#include "io/cloud_impl.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace afm {
namespace scene {

void size_grid(const afm_cloud &cloud, const afm_scene_params_t &p, afm_scene &s) {
    const size_t n = cloud.xyz.size() / 3;
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::numeric_limits<double>::infinity();
        hi[a] = -std::numeric_limits<double>::infinity();
    }
    for (size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a) {
            double v = cloud.xyz[3 * i + a];
            lo[a] = std::min(lo[a], v);
            hi[a] = std::max(hi[a], v);
        }
    if (p.bounds_quantum > 0 && n > 0)
        for (int a = 0; a < 3; ++a) {
            const double q = p.bounds_quantum;
            lo[a] = std::floor(lo[a] / q) * q;
            hi[a] = std::max(std::ceil(hi[a] / q) * q, lo[a] + q);
        }
    afm_scene_info_t &info = s.info;
    info.resolution = p.resolution;
    uint64_t total = 1;
    int dims[3];
    for (int a = 0; a < 3; ++a) {
        info.bounds_min[a] = lo[a];
        info.bounds_max[a] = hi[a];
        // Snap the origin to a multiple of the resolution so that scans of
        // the same room share voxel boundaries (and the daemon's updates
        // line up with earlier grids).
        double org = std::floor((lo[a] - p.margin) / p.resolution) * p.resolution;
        double cells = std::ceil((hi[a] + p.margin - org) / p.resolution);
        if (!(cells >= 1) || cells > 1e7)
            fail(AFM_ERANGE, "scene: the points span %.1f m along %c, too large for voxels of %.3f m",
                 hi[a] - lo[a], "xyz"[a], p.resolution);
        info.origin[a] = org;
        dims[a] = static_cast<int>(cells);
        // A point exactly on the top face would fall one past the end.
        if (org + dims[a] * p.resolution <= hi[a])
            ++dims[a];
        total *= static_cast<uint64_t>(dims[a]);
    }
    if (total > p.max_voxels)
        fail(AFM_ERANGE, "scene: %d x %d x %d = %llu voxels exceeds max_voxels = %llu (raise it or coarsen resolution)",
             dims[0], dims[1], dims[2], static_cast<unsigned long long>(total),
             static_cast<unsigned long long>(p.max_voxels));
    info.nx = dims[0];
    info.ny = dims[1];
    info.nz = dims[2];
    info.n_points = n;
}

FineGrid fine_grid_of(const afm_scene &s) {
    FineGrid g;
    g.n[0] = 2 * s.info.nx;
    g.n[1] = 2 * s.info.ny;
    g.n[2] = 2 * s.info.nz;
    for (int a = 0; a < 3; ++a)
        g.origin[a] = s.info.origin[a];
    g.res = s.info.resolution / 2;
    return g;
}

std::vector<FineCell> build_fine_cells(const afm_cloud &cloud, const afm_scene &s) {
    const FineGrid g = fine_grid_of(s);
    const size_t n = cloud.xyz.size() / 3;
    const bool with_normals = !cloud.normals.empty();

    std::vector<uint64_t> keys(n);
    for (size_t i = 0; i < n; ++i) {
        int ijk[3];
        for (int a = 0; a < 3; ++a) {
            int c = static_cast<int>(std::floor((cloud.xyz[3 * i + a] - g.origin[a]) / g.res));
            ijk[a] = std::min(std::max(c, 0), g.n[a] - 1);
        }
        keys[i] = g.key(ijk[0], ijk[1], ijk[2]);
    }
    std::vector<uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    // Clouds made from a voxel map (afmd's OctoMap, key order z, y, x) come
    // in key order already: the sort would not move a point.
    if (!std::is_sorted(keys.begin(), keys.end()))
        std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
            return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
        });

    size_t distinct = n > 0;
    for (size_t r = 1; r < n; ++r)
        distinct += keys[order[r]] != keys[order[r - 1]];
    std::vector<FineCell> cells;
    cells.reserve(distinct);
    for (size_t r = 0; r < n;) {
        FineCell c{};
        c.key = keys[order[r]];
        for (; r < n && keys[order[r]] == c.key; ++r) {
            const float *q = &cloud.xyz[3 * static_cast<size_t>(order[r])];
            double x = q[0], y = q[1], z = q[2];
            ++c.count;
            c.sum[0] += x;
            c.sum[1] += y;
            c.sum[2] += z;
            c.sum_sq[0] += x * x;
            c.sum_sq[1] += x * y;
            c.sum_sq[2] += x * z;
            c.sum_sq[3] += y * y;
            c.sum_sq[4] += y * z;
            c.sum_sq[5] += z * z;
            if (with_normals)
                for (int a = 0; a < 3; ++a)
                    c.nsum[a] += cloud.normals[3 * static_cast<size_t>(order[r]) + a];
        }
        cells.push_back(c);
    }
    return cells;
}

void fill_occupancy(const std::vector<FineCell> &cells, int min_points, afm_scene &s) {
    const FineGrid g = fine_grid_of(s);
    const size_t nvox = static_cast<size_t>(s.info.nx) * s.info.ny * s.info.nz;
    std::vector<uint32_t> counts(nvox, 0);
    for (const FineCell &c : cells) {
        int ijk[3];
        g.unkey(c.key, ijk);
        counts[s.index(ijk[0] / 2, ijk[1] / 2, ijk[2] / 2)] += c.count;
    }
    s.occupancy.assign(nvox, 0);
    uint64_t occupied = 0;
    for (size_t i = 0; i < nvox; ++i)
        if (counts[i] >= static_cast<uint32_t>(min_points)) {
            s.occupancy[i] = 1;
            ++occupied;
        }
    s.info.n_occupied = occupied;
}

void keep_surface(const std::vector<FineCell> &cells, afm_scene &s) {
    const FineGrid g = fine_grid_of(s);
    s.surface.clear();
    for (const FineCell &c : cells) {
        int ijk[3];
        g.unkey(c.key, ijk);
        if (c.count == 0 || !s.occupancy[s.index(ijk[0] / 2, ijk[1] / 2, ijk[2] / 2)])
            continue;
        for (int a = 0; a < 3; ++a)
            s.surface.push_back(static_cast<float>(c.sum[a] / c.count));
    }
}

} // namespace scene
} // namespace afm
