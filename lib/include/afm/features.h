/* afm/features.h — pose features of a virtual skeleton against a scene
 * (thesis §3.2.7.2–3), and the iterator over every pose of a scene.
 *
 * The feature vector of a pose g = (x, y, z, θ), layout version 2:
 *
 *   [0, J)          d_j = DT(H_w(g)_j), metres (eq. 3.23), j in OpenNI
 *                   joint order (afm/body.h), J = 15;
 *   [J, 2J)         c_j = OC(H_w(g)_j) ∈ {0, 1} (eq. 3.24);
 *   [2J, 3J)        with squares only: d_j², the float product d_j·d_j;
 *   [offset_normals, n_features)
 *                   the normal cube: a cube of C³ cells of edge s around
 *                   the torso, with axes of the skeleton's frame (x forward,
 *                   y to the person's left, z up). Cell (i, j, k), each index
 *                   in [0, C) along x, y, z, has index i + C·(j + C·k), its
 *                   centre at ((i − m)·s, (j − m)·s, (k − m)·s) with
 *                   m = ⌊(C − 1)/2⌋, and holds, at offset_normals +
 *                   cell_features·index, the averaged normal (n_x, n_y, n_z)
 *                   of the scene there, expressed in the skeleton's frame,
 *                   followed with squares by (n_x², n_y², n_z²). Defaults
 *                   C = 10, s = 0.10 m: the thesis's 1 m cube of 10 cm cells.
 *                   Cell centres fall on voxel centres, so at θ = 0 (and
 *                   multiples of π/2) with s equal to the voxel size each
 *                   cell is exactly one voxel, the average of the normals of
 *                   the points inside it as in the thesis; for even C that
 *                   puts the cube half a cell forward, left and up of the
 *                   torso.
 *
 * The squares (c_j² = c_j is left out) let a linear classifier weigh a
 * feature's distance from a preferred value, a quadratic it cannot draw
 * over the raw features: docs/results.md measures what it buys. A
 * squared feature lies next to its raw one, so a scorer reads each voxel
 * once for both.
 *
 * A joint or cube cell is looked up in the scene voxel that contains it
 * (the voxel's DT, OC and averaged normal); points outside the grid use the
 * nearest voxel on the grid's border (the scene's margin makes that rare).
 * So that the fast path that scores many poses at once gives bit-identical
 * features, the containing voxel is computed as
 *   t + floor((δ + R_z(θ)·q) / r + ½)
 * where t is the voxel holding the torso, δ the torso's offset from t's
 * centre, q the joint (or cell centre) in the skeleton frame and r the voxel
 * size — the same voxel as floor((p − origin)/r), computed exactly alike on
 * every path.
 *
 * Thread contract: afm_features_compute and the const iterator functions
 * are reentrant and may run concurrently on the same scene; an iterator's
 * cursor (afm_pose_iter_next, _reset) must be used by one thread at a time.
 */
#ifndef AFM_FEATURES_H
#define AFM_FEATURES_H

#include <stddef.h>
#include <stdint.h>

#include "afm/body.h"
#include "afm/common.h"
#include "afm/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Version 1 was version 2 without squares; models of version 1 still load. */
#define AFM_FEATURE_LAYOUT_VERSION 2

/* The shape of the feature vector. Stored with every model, so that a model
 * is never applied to features of another layout. */
typedef struct {
    int version;          /* AFM_FEATURE_LAYOUT_VERSION */
    int n_joints;         /* J: AFM_JOINT_COUNT */
    int cube_cells;       /* C: cells per side of the normal cube. Default 10; range [1, 32]. */
    float cube_cell_size; /* s: edge of a cube cell, metres. Default 0.10; range [0.01, 1]. */
    int squares;          /* 1: each distance and normal component is followed by its square; default 0 */
    /* Derived, filled by afm_feature_layout_default/_init/_set_squares: */
    int n_features;       /* 2J + 3C³ (3030 by default), or 3J + 6C³ with squares (6045) */
    int offset_distance;  /* 0 */
    int offset_collision; /* J */
    int offset_distance_squared; /* 2J with squares, −1 without */
    int offset_normals;   /* 2J, or 3J with squares */
    int cell_features;    /* features per cube cell: 3, or 6 with squares */
} afm_feature_layout_t;

/* Fills l with the default layout (C = 10, s = 0.10 m). */
AFM_API void afm_feature_layout_default(afm_feature_layout_t *l);

/* Fills l for a cube of cube_cells³ cells of edge cube_cell_size metres,
 * without squares. Returns 0 or AFM_EINVAL (outside the documented ranges). */
AFM_API int afm_feature_layout_init(afm_feature_layout_t *l, int cube_cells, float cube_cell_size);

/* Turns l's squares on (1) or off (0) and recomputes its derived fields.
 * Returns 0, or AFM_EINVAL (NULL, squares not 0 or 1) or AFM_EMISMATCH (l
 * was not a valid layout). */
AFM_API int afm_feature_layout_set_squares(afm_feature_layout_t *l, int squares);

/* Returns 0 if l is a layout this library computes (right version, derived
 * fields consistent), AFM_EMISMATCH otherwise (afm_error_detail() says why). */
AFM_API int afm_feature_layout_check(const afm_feature_layout_t *l);

/* Computes the feature vector of one pose into out[layout->n_features].
 * layout NULL means the default. Returns 0, or AFM_EINVAL (NULL argument,
 * non-finite pose) or AFM_EMISMATCH (bad layout); out is untouched then. */
AFM_API int afm_features_compute(const afm_scene_t *scene, const afm_skeleton_t *skeleton,
                                 const afm_feature_layout_t *layout, const afm_pose_t *pose, float *out);

/* The score the affordance map (and afm-test) give a pose with a joint in
 * unseen space (afm_scene_unseen): below any threshold, so no skeleton is
 * placed against space the camera never saw. Finite, so that grids and
 * messages carry it as a number. */
#define AFM_POSE_UNSEEN_SCORE (-1.0e30f)

/* Which poses the iterator visits (thesis §3.2.6). */
typedef struct {
    /* θ takes the values 2π·k/theta_steps, k = 0 … theta_steps−1. Default 63
     * (steps of ≈0.0997 rad, the thesis's 0.1 rad). Range [1, 3600]. */
    int theta_steps;
    /* The torso z levels: the voxel holding floor + torso_height, and this
     * many voxels above and below it. Default 1 (three levels). Range [0, 50]. */
    int z_levels;
    /* 1 (the default): for an upright seated skeleton (its hips within
     * 0.15 m of its knees' height, its head no more than 0.1 m behind its
     * torso: sitting-working, not the reclined sitting-relaxing, whose band
     * covers sofas and armchairs), also the torso level that puts its hips 0-0.1 m over
     * each of the scene's raised seats (afm_scene_seats) when the band misses
     * it, at most 4 more levels (the seats of largest area first): a person
     * on a bar stool or a high chair. 0: the band alone, as the thesis. */
    int seat_levels;
    /* The x, y rectangle whose voxel centres are visited, metres (inclusive
     * bounds). NaN (the default) in any of the four means the points'
     * bounding box. It is clipped to the grid. */
    double region_min[2];
    double region_max[2];
} afm_pose_grid_t;

/* Fills g with the documented defaults. */
AFM_API void afm_pose_grid_default(afm_pose_grid_t *g);

typedef struct afm_pose_iter afm_pose_iter_t;

/* Creates an iterator over every pose of the grid g (NULL for the defaults)
 * for one skeleton, with the given feature layout (NULL for the default).
 * Features are computed on the fly: no design matrix is ever held.
 *
 * Poses are numbered 0 … count−1 with θ varying fastest, then z, then x,
 * then y: index = ((iy·NX + ix)·NZ + iz)·NT + it, where (NX, NY, NZ, NT) are
 * afm_pose_iter_dims(). Each pose's x, y, z is a voxel centre.
 *
 * The scene must outlive the iterator; the skeleton and layout are copied.
 * Returns NULL on a bad argument (afm_error_detail() says which). The caller
 * owns the iterator; free it with afm_pose_iter_destroy(). */
AFM_API afm_pose_iter_t *afm_pose_iter_create(const afm_scene_t *scene, const afm_skeleton_t *skeleton,
                                              const afm_feature_layout_t *layout, const afm_pose_grid_t *g);

/* Frees an iterator. A no-op on NULL. */
AFM_API void afm_pose_iter_destroy(afm_pose_iter_t *it);

/* Number of poses (may be 0 when the region misses the grid). */
AFM_API uint64_t afm_pose_iter_count(const afm_pose_iter_t *it);

/* The grid's extent: dims = {NX, NY, NZ, NT}; first = scene voxel indices
 * (ix, iy, iz) of pose index 0. Either pointer may be NULL. The torso
 * levels are not always consecutive (seat_levels): afm_pose_iter_z_cells
 * has them all. */
AFM_API void afm_pose_iter_dims(const afm_pose_iter_t *it, int dims[4], int first[3]);

/* The scene voxel z index of each of the NZ torso levels, ascending: first
 * the band of the template's height, then any seat levels above it. Owned
 * by the iterator; NULL for a NULL iterator. */
AFM_API const int *afm_pose_iter_z_cells(const afm_pose_iter_t *it);

/* The feature layout the iterator computes. */
AFM_API const afm_feature_layout_t *afm_pose_iter_layout(const afm_pose_iter_t *it);

/* Random access: the pose with the given index and, if features is not
 * NULL, its feature vector. Reentrant: threads may split the index range.
 * Returns 0 or AFM_ERANGE (index >= count) or AFM_EINVAL. */
AFM_API int afm_pose_iter_get(const afm_pose_iter_t *it, uint64_t index, afm_pose_t *pose, float *features);

/* The index of a pose of the grid: stores it in *index and returns 0, or
 * returns AFM_ENOTFOUND when the pose is not one of the grid's (x, y, z a
 * voxel centre of the grid within 1 mm, θ one of its headings within 1e-6
 * rad, modulo 2π), or AFM_EINVAL. */
AFM_API int afm_pose_iter_index_of(const afm_pose_iter_t *it, const afm_pose_t *pose, uint64_t *index);

/* Sequential access: writes up to max poses (poses may be NULL) and their
 * features (features[n · n_features], may be NULL) from the cursor on, and
 * advances it. Returns the number written, 0 once every pose was visited. */
AFM_API size_t afm_pose_iter_next(afm_pose_iter_t *it, size_t max, afm_pose_t *poses, float *features);

/* Moves the cursor back to pose 0. */
AFM_API void afm_pose_iter_reset(afm_pose_iter_t *it);

#ifdef __cplusplus
}
#endif

#endif /* AFM_FEATURES_H */
