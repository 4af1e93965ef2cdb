// Which poses a change of the scene reaches (map_impl.h): the voxels whose
// features differ between two scenes, and the (x, y, θ) whose kernels read
// one of them, for afm_map_update_scene.
#include "map/map_impl.h"

#include "afm_support/parallel.h"
#include "features/pose_iter_impl.h"

#include <algorithm>
#include <cstring>

namespace afm {
namespace map {

SceneChanges scene_changes(const afm_scene &a, const afm_scene &b) {
    SceneChanges c;
    const afm_scene_info_t &g = a.info;
    const size_t columns = static_cast<size_t>(g.nx) * static_cast<size_t>(g.ny);
    std::vector<int> lo(columns, g.nz), hi(columns, -1); // the normals that differ, per column
    for (int z = 0; z < g.nz; ++z)
        for (int y = 0; y < g.ny; ++y)
            for (int x = 0; x < g.nx; ++x) {
                const size_t v = a.index(x, y, z), col = static_cast<size_t>(y) * g.nx + x;
                if (a.occupancy[v] != b.occupancy[v] || a.distance[v] != b.distance[v] ||
                    scene::unseen_at(a, v) != scene::unseen_at(b, v))
                    c.voxels.push_back({x, y, z});
                if (std::memcmp(&a.normals[3 * v], &b.normals[3 * v], 3 * sizeof(float)) != 0) {
                    lo[col] = std::min(lo[col], z);
                    hi[col] = std::max(hi[col], z);
                }
            }
    for (size_t col = 0; col < columns; ++col)
        if (hi[col] >= 0)
            c.normal_columns.push_back({static_cast<int>(col % g.nx), static_cast<int>(col / g.nx), lo[col], hi[col]});
    return c;
}

namespace {

// A kernel's normal-cube cells as (x, y) columns of offsets, each with the
// span of z offsets read there: a yaw turns the cube about z, so its cells
// stack in about a hundred columns.
struct CellColumn {
    int dx, dy, dz0, dz1;
};

std::vector<CellColumn> cell_columns(const features::PoseKernel &k) {
    const int w = k.hi[0] - k.lo[0] + 1, h = k.hi[1] - k.lo[1] + 1;
    std::vector<CellColumn> grid(static_cast<size_t>(w) * h, CellColumn{0, 0, 1 << 20, -(1 << 20)});
    for (const auto &o : k.cells) {
        CellColumn &c = grid[static_cast<size_t>(o[1] - k.lo[1]) * w + (o[0] - k.lo[0])];
        c.dx = o[0];
        c.dy = o[1];
        c.dz0 = std::min(c.dz0, o[2]);
        c.dz1 = std::max(c.dz1, o[2]);
    }
    std::vector<CellColumn> out;
    for (const CellColumn &c : grid)
        if (c.dz0 <= c.dz1)
            out.push_back(c);
    return out;
}

bool same_offsets(const features::PoseKernel &a, const features::PoseKernel &b) {
    return a.joints == b.joints && a.cells == b.cells;
}

// The (ix, iy) of heading t to rescore, into its plane m.
void mark_heading(const afm_pose_iter &it, int t, const std::vector<features::PoseKernel> &scored_with,
                  const SceneChanges &c, uint8_t *m, std::vector<std::array<int, 2>> &columns) {
    const afm_scene_info_t &g = it.scene->info;
    const int NX = it.dims[0], NY = it.dims[1], NZ = it.dims[2];
    // The torso levels fz .. ztop (seat levels may leave gaps: poses at a
    // gap's heights do not exist, so marking for them marks a superset).
    const int fx = it.first[0], fy = it.first[1], fz = it.first[2];
    const int ztop = NZ > 0 ? it.z_cells.back() : fz - 1;
    const size_t plane = static_cast<size_t>(NX) * static_cast<size_t>(NY);
    const features::PoseKernel &k = it.kernels[t];
    // A heading scored with other offsets, or whose kernels leave the grid
    // in z (those read clamped voxels, which no offset names): all of it.
    // (Kernels depend on the skeleton, layout, θ and resolution only, so the
    // first never happens on one grid; it costs nothing to be sure.)
    if (t >= static_cast<int>(scored_with.size()) || !same_offsets(k, scored_with[t]) || fz + k.lo[2] < 0 ||
        ztop + k.hi[2] >= g.nz) {
        std::fill(m, m + plane, uint8_t(1));
        return;
    }
    const auto mark = [&](int x, int y) {
        const int px = x - fx, py = y - fy;
        if (px >= 0 && py >= 0 && px < NX && py < NY)
            m[static_cast<size_t>(py) * NX + px] = 1;
    };
    // Normals: the torso levels fz .. ztop read cube column (dx, dy)
    // at heights fz + dz0 .. ztop + dz1. A yaw leaves every column
    // of the cube its full height, so the changed columns in view are found
    // once per span of heights, not once per cube column.
    const std::vector<CellColumn> cube = cell_columns(k);
    int span0 = 1, span1 = 0; // the span `columns` was filtered for
    for (const CellColumn &cc : cube) {
        if (cc.dz0 != span0 || cc.dz1 != span1) {
            span0 = cc.dz0;
            span1 = cc.dz1;
            columns.clear();
            for (const auto &n : c.normal_columns)
                if (n[3] >= fz + span0 && n[2] <= ztop + span1)
                    columns.push_back({n[0], n[1]});
        }
        for (const auto &n : columns)
            mark(n[0] - cc.dx, n[1] - cc.dy);
    }
    // Distances and occupancy: each joint reads one voxel.
    for (const auto &v : c.voxels)
        for (const auto &o : k.joints) {
            const int tz = v[2] - o[2];
            if (tz >= fz && tz <= ztop)
                mark(v[0] - o[0], v[1] - o[1]);
        }
    // Poses whose kernels leave the grid in x or y read clamped voxels.
    const int x_ok0 = -k.lo[0] - fx, x_ok1 = g.nx - 1 - k.hi[0] - fx;
    const int y_ok0 = -k.lo[1] - fy, y_ok1 = g.ny - 1 - k.hi[1] - fy;
    if (x_ok0 <= 0 && y_ok0 <= 0 && x_ok1 >= NX - 1 && y_ok1 >= NY - 1)
        return; // none (the scene's margin is wider than the reach)
    for (int py = 0; py < NY; ++py)
        for (int px = 0; px < NX; ++px)
            if (px < x_ok0 || px > x_ok1 || py < y_ok0 || py > y_ok1)
                m[static_cast<size_t>(py) * NX + px] = 1;
}

} // namespace

size_t mark_changed_poses(const afm_pose_iter &it, const std::vector<features::PoseKernel> &scored_with,
                          const SceneChanges &c, std::vector<uint8_t> &mask, int nthreads) {
    const int NT = it.dims[3];
    const size_t plane = static_cast<size_t>(it.dims[0]) * static_cast<size_t>(it.dims[1]);
    mask.assign(plane * NT, 0);
    // Headings write their own planes: one thread per range of them.
    const int workers = afm_support::thread_count(nthreads);
    afm_support::parallel_for(static_cast<size_t>(NT), workers, [&](size_t t0, size_t t1, int) {
        std::vector<std::array<int, 2>> columns; // the changed normal columns a span of cube heights sees
        for (int t = static_cast<int>(t0); t < static_cast<int>(t1); ++t)
            mark_heading(it, t, scored_with, c, mask.data() + plane * t, columns);
    });
    return static_cast<size_t>(std::count(mask.begin(), mask.end(), uint8_t(1)));
}

} // namespace map
} // namespace afm
