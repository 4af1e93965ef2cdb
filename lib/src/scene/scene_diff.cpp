// afm_scene_changed_columns: where two scenes of one grid differ, by (x, y)
// column, for the map's incremental update (afm_map_update_columns).
#include "scene/scene_impl.h"

#include "common/internal.h"

#include <cstring>

using afm::fail;

extern "C" int afm_scene_changed_columns(const afm_scene_t *a, const afm_scene_t *b, uint8_t *mask,
                                         size_t *changed) {
    return afm::guard([&] {
        if (!a || !b || !mask)
            fail(AFM_EINVAL, "afm_scene_changed_columns: NULL argument");
        const afm_scene_info_t &g = a->info, &h = b->info;
        if (g.nx != h.nx || g.ny != h.ny || g.nz != h.nz || g.resolution != h.resolution ||
            g.origin[0] != h.origin[0] || g.origin[1] != h.origin[1] || g.origin[2] != h.origin[2])
            fail(AFM_EMISMATCH,
                 "afm_scene_changed_columns: the grids differ (%d x %d x %d of %g m at (%g, %g, %g) against %d x %d x "
                 "%d of %g m at (%g, %g, %g))",
                 g.nx, g.ny, g.nz, g.resolution, g.origin[0], g.origin[1], g.origin[2], h.nx, h.ny, h.nz,
                 h.resolution, h.origin[0], h.origin[1], h.origin[2]);
        const size_t columns = static_cast<size_t>(g.nx) * static_cast<size_t>(g.ny);
        std::memset(mask, 0, columns);
        // Voxel v = column + columns·z: one pass over each array in memory order.
        for (int z = 0; z < g.nz; ++z) {
            const size_t base = columns * static_cast<size_t>(z);
            for (size_t c = 0; c < columns; ++c) {
                const size_t v = base + c;
                if (a->occupancy[v] != b->occupancy[v] || a->distance[v] != b->distance[v] ||
                    std::memcmp(&a->normals[3 * v], &b->normals[3 * v], 3 * sizeof(float)) != 0 ||
                    afm::scene::unseen_at(*a, v) != afm::scene::unseen_at(*b, v))
                    mask[c] = 1;
            }
        }
        if (changed) {
            size_t n = 0;
            for (size_t c = 0; c < columns; ++c)
                n += mask[c];
            *changed = n;
        }
    });
}
