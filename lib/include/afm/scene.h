/* afm/scene.h — the voxel scene that virtual humans are tested against
 * (thesis §3.2.6–3.2.7): occupancy OC(x), per-voxel averaged surface
 * normals, the floor height, and the exact Euclidean distance transform
 * DT(x) (eq. 3.22), built from a point cloud.
 *
 * The grid is axis-aligned in the map frame, x fastest:
 *   index = ix + nx·(iy + ny·iz),
 *   voxel (ix, iy, iz) spans origin + [ix, ix+1)·resolution (likewise y, z),
 *   its centre is origin + (ix + 0.5)·resolution.
 * It covers the points' bounding box plus `margin` on every side, so that a
 * skeleton standing anywhere inside the bounds has all its joints inside the
 * grid.
 *
 * Thread contract: a scene is immutable once created; any number of threads
 * may read it concurrently.
 */
#ifndef AFM_SCENE_H
#define AFM_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "afm/cloud.h"
#include "afm/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct afm_scene afm_scene_t;

/* Tunables of scene building. */
typedef struct {
    /* Voxel edge length in metres. Default 0.10 (the thesis, §3.2.6).
     * Range [0.01, 1]. */
    double resolution;
    /* Free space added around the points' bounding box on every side, in
     * metres. Default 1.0 (longer than any limb's reach from the torso).
     * Range [0, 10]. */
    double margin;
    /* A voxel is occupied when it holds at least this many points. Default 1.
     * Raise it to ignore isolated noise points. */
    int min_points;
    /* The floor height in metres, or NaN (the default) to estimate it: the
     * lowest horizontal upward-facing surface that holds at least
     * floor_min_share of the largest one. */
    double floor_z;
    /* See floor_z. Default 0.3. Range (0, 1]. */
    double floor_min_share;
    /* Refuse to build grids with more voxels than this. Default 200 000 000
     * (about 3.6 GB of scene). */
    uint64_t max_voxels;
    /* Threads for the distance transform; 0 uses every core. Default 0. The
     * scene is identical for any value. */
    int nthreads;
    /* When > 0, the points' bounding box is grown outward to multiples of
     * this many metres (on every axis) before the margin is added, and the
     * pose grid covers the grown box. Default 0 (the exact box). A map that
     * grows scan by scan (afmd) keeps its grid, and can be updated in place,
     * while it grows inside the same blocks. Range [0, 100]. */
    double bounds_quantum;
    /* 1 (the default): when the cloud has a sensor origin (one view: a
     * robot's RGB-D frame), a voxel that holds no point and that no ray from
     * the sensor to a point crossed is unseen (afm_scene_unseen), not free,
     * and the map places no skeleton with a joint in one. 0: every voxel
     * without points is free, as for a room fused from many views (whose
     * clouds carry no origin, so this changes nothing for them). */
    int unseen_unknown;
} afm_scene_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_scene_params_default(afm_scene_params_t *p);

/* Facts about a built scene. */
typedef struct {
    int nx, ny, nz;          /* grid size in voxels */
    double origin[3];        /* min corner of voxel (0,0,0), metres */
    double resolution;       /* voxel edge, metres */
    double bounds_min[3];    /* the points' bounding box, metres */
    double bounds_max[3];
    double floor_z;          /* floor height, metres */
    int floor_estimated;     /* 1 when floor_z was estimated, 0 when given */
    uint64_t n_points;       /* points that went in */
    uint64_t n_occupied;     /* occupied voxels */
    int normals_from_cloud;  /* 1: the cloud's own normals; 0: local PCA */
    uint64_t n_unseen;       /* unseen voxels (0 unless afm_scene_unseen gives a mask) */
} afm_scene_info_t;

/* Builds a scene from a cloud (params NULL for the defaults).
 *
 * Normals: when the cloud carries normals (e.g. a sampled mesh), they are
 * averaged per voxel; otherwise each 'fine cell' (half a voxel on a side)
 * gets the normal of a local PCA over the points of its 3×3×3 fine
 * neighbourhood (Eigen), oriented towards the sensor when the cloud has a
 * sensor origin, else towards the side with more free space (ties: up for
 * near-horizontal surfaces, else towards the middle of the room); the voxel
 * holds the point-weighted mean of its fine cells' normals, not renormalised,
 * so its length says how much they agree (≈1 on a plane, shorter at edges).
 *
 * The scene takes +z as up and the floor as level, and does not check
 * either (it is built for every scan afmd receives): a cloud that may be
 * tilted or in a camera's frame is checked first with afm_level_estimate
 * (AFM_ENOTFOUND: no floor faces +z; else the floor's tilt) and
 * afm_level_find_up, and fixed with afm_up_transform and afm_cloud_level
 * (afm/level.h), as the tools' --up and --level do.
 *
 * Returns a new scene, owned by the caller (free with afm_scene_destroy()),
 * or NULL on failure: empty cloud, bad params, or a grid over max_voxels
 * (afm_error_detail() says which). */
AFM_API afm_scene_t *afm_scene_create(const afm_cloud_t *cloud, const afm_scene_params_t *params);

/* Frees a scene. A no-op on NULL. */
AFM_API void afm_scene_destroy(afm_scene_t *scene);

/* A scene builder, for a cloud that changes a little from one scene to the
 * next (a robot's map, scan after scan). Each scene it builds is
 * afm_scene_create's of the same cloud and params, bit for bit; it keeps
 * the last build's PCA normals and computes again only those of fine cells
 * whose 3×3×3 neighbourhood gained, lost or changed a point. Clouds with
 * their own normals have no PCA to keep (each build is a plain one). Not
 * safe to share between threads without a lock; its scenes are independent
 * of it. */
typedef struct afm_scene_builder afm_scene_builder_t;

/* A new builder with these params (NULL: the defaults), checked at each
 * build. Returns NULL only when out of memory. */
AFM_API afm_scene_builder_t *afm_scene_builder_create(const afm_scene_params_t *params);

/* Builds the scene of cloud, as afm_scene_create() (same errors: NULL and
 * afm_error_detail()). A failed build leaves the builder as it was. */
AFM_API afm_scene_t *afm_scene_builder_build(afm_scene_builder_t *builder, const afm_cloud_t *cloud);

/* How many fine-cell PCAs the last successful build computed and how many it
 * took from the build before (either may be NULL). */
AFM_API void afm_scene_builder_counts(const afm_scene_builder_t *builder, size_t *computed, size_t *reused);

/* Frees a builder. A no-op on NULL. */
AFM_API void afm_scene_builder_destroy(afm_scene_builder_t *builder);

/* Copies the scene's facts to *out. Returns 0 or AFM_EINVAL. */
AFM_API int afm_scene_info(const afm_scene_t *scene, afm_scene_info_t *out);

/* The occupancy grid OC: nx·ny·nz bytes, 1 = occupied, 0 = free. Owned by the
 * scene. */
AFM_API const uint8_t *afm_scene_occupancy(const afm_scene_t *scene);

/* The voxel normals: 3 floats per voxel (map frame), zero where a voxel is
 * free. Owned by the scene. */
AFM_API const float *afm_scene_normals(const afm_scene_t *scene);

/* The distance transform DT: one float per voxel, metres from the voxel's
 * centre to the centre of the nearest occupied voxel (0 at occupied ones).
 * Owned by the scene. */
AFM_API const float *afm_scene_distance(const afm_scene_t *scene);

/* nx·ny·nz bytes, 1 where the voxel is unseen: it holds no point and no ray
 * from the cloud's sensor origin to one of its points crossed it (the
 * space behind surfaces and outside the view). NULL when the scene has no
 * such knowledge (a cloud without a sensor origin, or unseen_unknown = 0):
 * then every voxel without points counts as free. Rays are traced with
 * Amanatides and Woo's voxel walk from the origin to each point. */
AFM_API const uint8_t *afm_scene_unseen(const afm_scene_t *scene);

/* Which (x, y) columns differ between two scenes of the same grid:
 * mask[iy·nx + ix] = 1 where any voxel of column (ix, iy) differs in
 * occupancy, distance or normal, else 0 (the caller's nx·ny bytes). *changed
 * (may be NULL) receives the number of columns marked. This is what
 * afm_map_update_columns takes. Returns 0, AFM_EINVAL or AFM_EMISMATCH (the
 * grids differ in size, origin or resolution). */
AFM_API int afm_scene_changed_columns(const afm_scene_t *a, const afm_scene_t *b, uint8_t *mask, size_t *changed);

/* A raised seat: a small horizontal surface facing up with room above it
 * for a seated body, its top 0.30 to 0.85 m over the floor (a stool, a high
 * chair, a bench, a low table: geometry alone cannot tell them apart). The
 * pose grid adds a torso level for each (afm_pose_grid_t.seat_levels). */
typedef struct {
    double height;  /* the surface over the floor, metres: the mean over its voxels of the highest point in each */
    double min[2];  /* x, y extent, metres (voxel edges) */
    double max[2];
    double area;    /* m², its (x, y) voxels */
} afm_seat_t;

/* The seats found when the scene was built (docs/map.md, "Seats at any
 * height"): the voxels of its layers 0.30–0.85 m over the floor that are
 * occupied, face up (normal z >= 0.5) and have 0.30 m of free voxels above,
 * joined into patches (voxels up to 0.2 m apart join, across neighbouring
 * layers too: a table top broken by clutter is one patch), kept when a
 * patch's height is 0.30–0.85 m, it covers 0.05 to 0.6 m² and, along its
 * principal axes, is 0.2 to 0.7 m across and at most 2 m long. Sorted by
 * height, then x, then y. *out (may be NULL)
 * receives the scene's own array. Returns the number of seats (0 for a NULL
 * scene). */
AFM_API size_t afm_scene_seats(const afm_scene_t *scene, const afm_seat_t **out);

/* Finds the voxel containing point p (metres). Writes its indices to ijk[3]
 * and returns 0, or returns AFM_ERANGE when p lies outside the grid (ijk then
 * holds the nearest voxel, clamped to the grid). */
AFM_API int afm_scene_voxel_of(const afm_scene_t *scene, const double p[3], int ijk[3]);

#ifdef __cplusplus
}
#endif

#endif /* AFM_SCENE_H */
