// The obstacle grid of a scene (thesis §7.4: the robot plans on the floor
// plan of the scan): a floor cell is blocked when something occupies the
// robot's height band above it, or, optionally, when the scan never saw
// the floor there.
#include "afm/plan.h"

#include "common/internal.h"

#include <algorithm>
#include <cmath>

extern "C" void afm_plan_occupancy_params_default(afm_plan_occupancy_params_t *p) {
    if (!p)
        return;
    p->z_min = 0.05;
    p->z_max = 1.5;
    p->floor_tolerance = 0.03;
    p->unknown_is_obstacle = 1;
}

extern "C" int afm_plan_occupancy(const afm_scene_t *scene, const afm_plan_occupancy_params_t *params,
                                  afm_grid_t *out) {
    return afm::guard([&] {
        if (!scene || !out)
            afm::fail(AFM_EINVAL, "afm_plan_occupancy: NULL argument");
        afm_plan_occupancy_params_t p;
        afm_plan_occupancy_params_default(&p);
        if (params)
            p = *params;
        if (!(p.z_min >= 0) || !(p.z_max > p.z_min) || !(p.z_max <= 10))
            afm::fail(AFM_EINVAL, "plan occupancy: height band [%g, %g] m, expected 0 <= z_min < z_max <= 10",
                      p.z_min, p.z_max);
        if (!(p.floor_tolerance >= 0) || !(p.floor_tolerance <= 1))
            afm::fail(AFM_EINVAL, "plan occupancy: floor_tolerance %g m, expected [0, 1]", p.floor_tolerance);
        if (p.unknown_is_obstacle != 0 && p.unknown_is_obstacle != 1)
            afm::fail(AFM_EINVAL, "plan occupancy: unknown_is_obstacle = %d, expected 0 or 1", p.unknown_is_obstacle);
        afm_scene_info_t info;
        if (afm_scene_info(scene, &info) != AFM_OK)
            afm::fail(AFM_EINVAL, "plan occupancy: %s", afm_error_detail());
        const uint8_t *occ = afm_scene_occupancy(scene);
        const double r = info.resolution, oz = info.origin[2], fz = info.floor_z;
        // The floor's voxels; the band starts above them, so that the
        // floor's own points (and noise) never block, even when the floor
        // lies on a voxel boundary and fills the voxels on both sides.
        const int f0 = std::max(0, int(std::floor((fz - p.floor_tolerance - oz) / r)));
        const int f1 = std::min(info.nz - 1, int(std::floor((fz + p.floor_tolerance - oz) / r)));
        const double lo = fz + p.z_min, hi = fz + p.z_max;
        int iz0 = info.nz, iz1 = -1; // the voxels of the band
        for (int iz = std::max(0, f1 + 1); iz < info.nz; ++iz) {
            const double bottom = oz + iz * r, top = bottom + r;
            if (top >= lo && bottom <= hi) {
                iz0 = std::min(iz0, iz);
                iz1 = iz;
            }
        }
        afm_grid_t g{};
        int rc = afm_grid_create(&g, info.nx, info.ny, r, info.origin[0], info.origin[1], 0.0f);
        if (rc != AFM_OK)
            afm::fail(rc, "plan occupancy: %s", afm_error_detail());
        const size_t layer = size_t(info.nx) * size_t(info.ny);
        for (int iy = 0; iy < info.ny; ++iy)
            for (int ix = 0; ix < info.nx; ++ix) {
                const size_t col = size_t(iy) * size_t(info.nx) + size_t(ix);
                bool blocked = false;
                for (int iz = iz0; iz <= iz1 && !blocked; ++iz)
                    blocked = occ[col + layer * size_t(iz)] != 0;
                if (!blocked && p.unknown_is_obstacle) {
                    bool floor_seen = false;
                    for (int iz = f0; iz <= f1; ++iz)
                        if (occ[col + layer * size_t(iz)])
                            floor_seen = true;
                    blocked = !floor_seen;
                }
                g.cells[col] = blocked ? 1.0f : 0.0f;
            }
        *out = g;
    });
}
