/* afm/map.h — the affordance map (thesis §1.4, §8.1.1): every pose of a scene
 * scored for every affordance of a model, reduced to what robots use.
 *
 * For each affordance a the map holds, over the scene's pose grid:
 *  - the score volume S_a(x, y, θ) = max over the torso heights z of the
 *    linear score (the thesis's evaluation protocol, §3.4.2), and which z won;
 *  - four (x, y) layers: the best score over θ, the θ and z of that best
 *    pose, and the likelihood, the calibrated probability P(a | best pose)
 *    (Platt scaling, the model's platt_a, platt_b) that path planning (eq. 7.1)
 *    and object search (eq. 6.4) consume;
 *  - the positives: every (x, y, θ) cell whose score exceeds the model's
 *    threshold;
 *  - the skeleton map: the positives after non-maximum suppression — the
 *    best-scoring positive, then the best one more than nms_radius away from
 *    every one kept so far, and so on.
 * Grid cells are the pose grid's voxel columns: cell (ix, iy) is centred on
 * the voxel centre where the torso stands.
 *
 * Every score is computed by afm_score_poses, so the map is bit-identical
 * whatever the number of threads and identical to scoring each pose through
 * afm_pose_iter_get + afm_score_features.
 *
 * Thread contract: a map is not thread-safe while afm_map_update runs on it;
 * otherwise const functions may run concurrently.
 */
#ifndef AFM_MAP_H
#define AFM_MAP_H

#include <stddef.h>
#include <stdint.h>

#include "afm/cloud.h"
#include "afm/common.h"
#include "afm/grid.h"
#include "afm/model.h"
#include "afm/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One pose of a skeleton map or of the positives. */
typedef struct {
    float x, y, z;       /* torso, map frame, metres */
    float theta;         /* heading, radians in [0, 2π); 0 faces +x */
    float score;         /* the linear score */
    float probability;   /* P(a | pose), Platt-calibrated */
    int collides;        /* 1 when the 3D check found a limb inside the scene, else 0
                            (always 0 unless afm_map_params_t.check_collisions) */
} afm_map_skeleton_t;

typedef struct {
    int nthreads;           /* <= 0: every core. The result does not depend on it. */
    double nms_radius;      /* metres between kept skeletons. Default 0.5; range [0, 10]. */
    int check_collisions;   /* 1: test each skeleton of the skeleton map in 3D (limbs as
                               capsules against the scene's occupied voxels, FCL) and set
                               its collides flag. Default 0. */
    int drop_collisions;    /* 1: leave colliding skeletons out of the skeleton map
                               instead of flagging them. Default 0. */
    double limb_radius;     /* radius of the limbs' capsules, metres. Default 0.03 (thinner
                               than a limb: joints are recorded inside the body, and a
                               seated person's thighs rest on the seat's voxels).
                               Range [0, 0.5]. */
    int seat_levels;        /* 1: the upright seated affordances also pose on the scene's raised
                               seats (afm_pose_grid_t.seat_levels). Default 1; 0: the
                               template's band alone, as the thesis. */
} afm_map_params_t;

/* The layers of afm_map_layer. */
enum {
    AFM_MAP_LIKELIHOOD = 0, /* P(a | best pose of the cell), in [0, 1] */
    AFM_MAP_SCORE = 1,      /* best score over θ and z */
    AFM_MAP_THETA = 2,      /* heading of the best pose, radians */
    AFM_MAP_Z = 3,          /* torso height of the best pose, metres (map frame) */
    AFM_MAP_LAYER_COUNT = 4
};

typedef struct afm_map afm_map_t;

/* Fills p with the documented defaults. */
AFM_API void afm_map_params_default(afm_map_params_t *p);

/* Scores every pose of the scene for every affordance of the model and
 * builds the map into *out. region_min/region_max (metres, inclusive; both
 * NULL for the whole scan) limit the map to a rectangle of the floor plane;
 * params NULL means the defaults. Each affordance uses the pose grid (θ
 * steps, z levels) its model was trained on.
 * Returns 0, AFM_EINVAL, AFM_EMISMATCH (a model layout this library does not
 * compute), AFM_EEMPTY (the region holds no pose) or AFM_ENOMEM. The caller
 * owns *out; free it with afm_map_destroy(). */
AFM_API int afm_map_infer(const afm_model_t *model, const afm_scene_t *scene, const double region_min[2],
                          const double region_max[2], const afm_map_params_t *params, afm_map_t **out);

/* Recomputes the map inside a rectangle after the scene changed there, and
 * redoes the positives and the skeleton map. The scene must have the grid
 * (origin, size, resolution) the map was built on; otherwise AFM_EMISMATCH,
 * and the caller infers a new map. The result equals afm_map_infer on the
 * new scene for every pose inside the rectangle; poses outside keep their
 * old scores, so the caller passes the rectangle of every pose whose
 * features may have changed (afm_map_dirty_region). Returns 0, AFM_EINVAL,
 * AFM_EMISMATCH (the map is unchanged then) or AFM_ENOMEM (the map may be
 * partly updated: infer it anew). */
AFM_API int afm_map_update(afm_map_t *map, const afm_scene_t *scene, const double region_min[2],
                           const double region_max[2]);

/* afm_map_update for scattered changes: `changed` marks the scene's (x, y)
 * columns that changed (nx·ny bytes of the scene's grid, as
 * afm_scene_changed_columns gives them against the scene the map holds).
 * Every pose within the models' reach of a marked column is rescored, in
 * rectangles of tiles around the changes rather than one box around all of
 * them, so that a few changes far apart rescore little; the map equals
 * afm_map_infer on the new scene bit for bit. *rescored (may be NULL)
 * receives the number of the map's (x, y) cells rescored. Returns as
 * afm_map_update. */
AFM_API int afm_map_update_columns(afm_map_t *map, const afm_scene_t *scene, const uint8_t *changed,
                                   size_t *rescored);

/* Brings a map up to date after its scene `before` became `after` (one
 * grid): rescores exactly the (x, y, θ) some torso level of which reads a
 * voxel whose occupancy, distance or normal differs between the two — each
 * joint's voxel and each normal-cube cell — instead of every pose within
 * reach of a changed column, which is about half as many on a robot's
 * revisits. `before` must be the scene the map was inferred or last updated
 * on (the map does not keep it); the map then equals afm_map_infer on
 * `after` bit for bit. *rescored (may be NULL) receives the number of
 * (x, y, θ) rescored (each at every torso level), summed over the
 * affordances: of afm_map_volume's cells, that many changed. Returns as
 * afm_map_update; AFM_EMISMATCH also when the poses moved (a new floor or
 * extent): infer anew. */
AFM_API int afm_map_update_scene(afm_map_t *map, const afm_scene_t *before, const afm_scene_t *after,
                                 size_t *rescored);

/* Frees a map. A no-op on NULL. */
AFM_API void afm_map_destroy(afm_map_t *map);

/* Number of affordances, and the name of affordance a (NULL if out of range). */
AFM_API size_t afm_map_count(const afm_map_t *map);
AFM_API const char *afm_map_name(const afm_map_t *map, size_t a);

/* A view of one (x, y) layer of affordance a into *out (cells owned by the
 * map, valid until it is updated or destroyed; do not afm_grid_free it).
 * Returns 0 or AFM_EINVAL. */
AFM_API int afm_map_layer(const afm_map_t *map, size_t a, int layer, afm_grid_t *out);

/* The score volume of affordance a: dims = {NX, NY, NT}, value of cell
 * (ix, iy, it) at [(iy·NX + ix)·NT + it], heading 2π·it/NT. NULL if a is out
 * of range. */
AFM_API const float *afm_map_volume(const afm_map_t *map, size_t a, int dims[3]);

/* The positives (every cell of the volume above threshold, in volume order)
 * and the skeleton map (after suppression, best score first) of affordance
 * a. *n receives the count; the array is owned by the map. Returns 0 or
 * AFM_EINVAL. */
AFM_API int afm_map_positives(const afm_map_t *map, size_t a, const afm_map_skeleton_t **out, size_t *n);
AFM_API int afm_map_skeletons(const afm_map_t *map, size_t a, const afm_map_skeleton_t **out, size_t *n);

/* The rectangle of torso positions whose features may change when the scene
 * changes inside [changed_min, changed_max] (metres): the change grown by
 * the reach of the model's skeletons and normal cubes. Distances (d_j) can
 * change farther away when an occupied voxel appears or disappears; pass the
 * bounding box of the voxels whose distance changed as the change. */
AFM_API int afm_map_dirty_region(const afm_map_t *map, const double changed_min[2], const double changed_max[2],
                                 double region_min[2], double region_max[2]);

/* Writes the map into directory dir (created if missing): skeletons.json,
 * per affordance <name>.grid (every layer, binary, checksummed) and
 * <name>-likelihood.png (16-bit), formats in docs/formats.md. Files are
 * written atomically (temporary file, fsync, rename). Returns 0, AFM_EINVAL
 * or AFM_EIO. */
AFM_API int afm_map_save(const afm_map_t *map, const char *dir);

/* Writes the skeleton map in 3D as a binary PLY of line segments (one
 * vertex per joint, one edge per limb, coloured by affordance) that MeshLab
 * and CloudCompare open, with the scan's points in grey when cloud is not
 * NULL (thesis Figs. 3.11, 5.5). Atomic. Returns 0, AFM_EINVAL or AFM_EIO. */
AFM_API int afm_map_save_ply(const afm_map_t *map, const afm_cloud_t *cloud, const char *path);

/* Reads one affordance's <name>.grid file: the four layers into out[0..3]
 * (allocated; free each with afm_grid_free) and its name into name[64].
 * Returns 0, AFM_EIO, AFM_EFORMAT (corrupt, truncated or bad checksum) or
 * AFM_ENOMEM. */
AFM_API int afm_map_grid_load(const char *path, char name[64], afm_grid_t out[AFM_MAP_LAYER_COUNT]);

/* afm_map_grid_load on the bytes of a .grid file in memory; path names it
 * in errors. */
AFM_API int afm_map_grid_parse(const char *bytes, size_t len, const char *path, char name[64],
                               afm_grid_t out[AFM_MAP_LAYER_COUNT]);

/* Reads skeletons.json as written by afm_map_save: the skeleton map of the
 * named affordance into a malloc'd array *out (free()) of *n entries.
 * Returns 0, AFM_EIO, AFM_EFORMAT, AFM_ENOTFOUND (no such affordance) or
 * AFM_ENOMEM. */
AFM_API int afm_map_skeletons_load(const char *path, const char *affordance, afm_map_skeleton_t **out, size_t *n);

#ifdef __cplusplus
}
#endif

#endif /* AFM_MAP_H */
