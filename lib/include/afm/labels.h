/* afm/labels.h — ground truth from marked regions (thesis §3.3.2).
 *
 * A region label says, for one affordance, where the hips of a person may
 * be (a support region: an oriented rectangle over a height band, e.g. a
 * seat), where their feet may be, and optionally where their hands must be
 * (a work surface: a person at a chair turned away from the desk sits but
 * does not sit-and-work, §5.4.1.2). A pose of the affordance's skeleton is
 * positive when
 *   - both hip joints lie inside the hips region,
 *   - both feet lie inside the feet region,
 *   - at least one hand lies inside the work-surface region, when the label
 *     has one (one hand on the desk is enough to be working at it),
 *   - and every other joint lies in a free voxel of the scene (the joints a
 *     region holds against a surface — hips on a seat, feet on the floor,
 *     hands at a desk — may touch it; the rest of the body may not);
 * every other pose is negative. Orientation follows from the regions: hips
 * on the seat with feet in front of it admit only the headings a person
 * could sit at. The label file format is documented in docs/labels.md.
 *
 * Thread contract: an afm_labels_t is not thread-safe; the const functions
 * may run concurrently on a labels object no thread modifies.
 */
#ifndef AFM_LABELS_H
#define AFM_LABELS_H

#include <stddef.h>
#include <stdint.h>

#include "afm/body.h"
#include "afm/common.h"
#include "afm/features.h"
#include "afm/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/* An oriented rectangle over a height band, map frame. */
typedef struct {
    double cx, cy;       /* centre, metres */
    double length;       /* extent along the yaw direction, metres (> 0) */
    double width;        /* extent across it, metres (> 0) */
    double yaw;          /* direction of `length`, radians about +z */
    double zmin, zmax;   /* height band, metres, zmin < zmax */
} afm_region_t;

#define AFM_LABEL_NAME_MAX 48

/* One marked place where an affordance can happen. */
typedef struct {
    char affordance[AFM_LABEL_NAME_MAX]; /* the skeleton's name, e.g. "sitting-working" */
    char source[AFM_LABEL_NAME_MAX];     /* what it marks, e.g. "office chair 3" (informative) */
    afm_region_t hips;
    afm_region_t feet;
    int has_work_surface;                /* 1: a hand must be in work_surface */
    afm_region_t work_surface;
    /* 1: an ambiguous place (a chair pushed under a table): the poses this
     * label accepts are neither positive nor negative. afm_labels_expand
     * puts them in the affordance's ignored poses (unless a positive label
     * accepts them too), and evaluation does not count a prediction there
     * as a false positive. 0: an ordinary label. */
    int dont_care;
} afm_region_label_t;

typedef struct afm_labels afm_labels_t;

/* Creates an empty set of labels. Returns NULL only when out of memory. The
 * caller owns it; free it with afm_labels_destroy(). */
AFM_API afm_labels_t *afm_labels_create(void);

/* Frees labels. A no-op on NULL. */
AFM_API void afm_labels_destroy(afm_labels_t *labels);

/* Returns 1 if p (metres) lies inside region r (boundaries included), else 0. */
AFM_API int afm_region_contains(const afm_region_t *r, const double p[3]);

/* Checks a region label: finite numbers, positive sizes, zmin < zmax, a
 * non-empty NUL-terminated affordance name. Returns 0 or AFM_EINVAL
 * (afm_error_detail() says which field). */
AFM_API int afm_region_label_check(const afm_region_label_t *label);

/* Appends a copy of a region label. Returns 0 or AFM_EINVAL. */
AFM_API int afm_labels_add_region(afm_labels_t *labels, const afm_region_label_t *label);

/* Number of region labels, and a copy of label i. */
AFM_API size_t afm_labels_region_count(const afm_labels_t *labels);
AFM_API int afm_labels_region(const afm_labels_t *labels, size_t i, afm_region_label_t *out);

/* The labelling rule for one pose of one label (see above): returns 1 when
 * the pose of skeleton sk is positive under label, 0 when not, or a negative
 * AFM_E* code on a bad argument. The label's affordance is not compared with
 * the skeleton's name. */
AFM_API int afm_label_accepts(const afm_region_label_t *label, const afm_scene_t *scene, const afm_skeleton_t *sk,
                              const afm_pose_t *pose);

/* Expands the region labels into positive poses: for every skeleton in
 * sk[0..n_sk) and every pose of the pose grid g (NULL for the defaults) over
 * scene, the pose is positive if some label whose affordance equals the
 * skeleton's name accepts it, and ignored if only don't-care labels do. A
 * pose a label accepts with a joint in unseen space (afm_scene_unseen: a
 * single view that never saw the place) is ignored too: neither right nor
 * wrong for a map of that view. Replaces any poses expanded before for those
 * affordances, remembering the grid they were taken on. Only poses within
 * reach of a label's hips region are tested, so this is fast.
 * Returns 0, AFM_EINVAL or AFM_ENOMEM. */
AFM_API int afm_labels_expand(afm_labels_t *labels, const afm_scene_t *scene, const afm_skeleton_t *sk, int n_sk,
                              const afm_pose_grid_t *g);

/* The expanded positive poses of an affordance, in pose-iterator order:
 * stores a pointer to them (owned by labels, valid until it is modified) in
 * *poses and their number in *n. An affordance with no expanded poses gives
 * n = 0. Returns 0 or AFM_EINVAL. */
AFM_API int afm_labels_poses(const afm_labels_t *labels, const char *affordance, const afm_pose_t **poses,
                             size_t *n);

/* The expanded ignored poses of an affordance (accepted by its don't-care
 * labels and by no positive one), as afm_labels_poses. */
AFM_API int afm_labels_ignored(const afm_labels_t *labels, const char *affordance, const afm_pose_t **poses,
                               size_t *n);

/* Sets the ignored poses of an affordance directly, copying them. Returns 0
 * or AFM_EINVAL. */
AFM_API int afm_labels_set_ignored(afm_labels_t *labels, const char *affordance, const afm_pose_t *poses, size_t n);

/* Sets the expanded positive poses of an affordance directly (e.g. read from
 * another tool), copying them. Returns 0 or AFM_EINVAL. */
AFM_API int afm_labels_set_poses(afm_labels_t *labels, const char *affordance, const afm_pose_t *poses, size_t n);

/* Number of affordances that have expanded poses, and the name of the i-th
 * (owned by labels), or NULL when i is out of range. */
AFM_API size_t afm_labels_affordance_count(const afm_labels_t *labels);
AFM_API const char *afm_labels_affordance(const afm_labels_t *labels, size_t i);

/* Loads labels (regions and expanded poses) from a JSON label file
 * (docs/labels.md). On success stores new labels in *out (the caller owns
 * them). Returns 0, AFM_EIO, AFM_EFORMAT (afm_error_detail() names the file
 * and what is wrong) or AFM_EUNSUPPORTED (a newer format version). */
AFM_API int afm_labels_load(const char *path, afm_labels_t **out);

/* Parses labels from JSON text in memory (name is used in error messages and
 * may be NULL). */
AFM_API int afm_labels_parse(const char *text, size_t len, const char *name, afm_labels_t **out);

/* Saves labels as JSON, atomically (temporary file, fsync, rename). scene_name
 * (may be NULL) is recorded as the file the labels belong to. Returns 0,
 * AFM_EINVAL or AFM_EIO. */
AFM_API int afm_labels_save(const afm_labels_t *labels, const char *scene_name, const char *path);

/* Loads a labelled room directory as afm-synth writes it: the scene built
 * from DIR/room.ply (or, if that is absent, DIR/room.pcd) with params (NULL
 * for the defaults), and the labels of DIR/labels.json. On success stores
 * both (the caller owns them) and returns 0; otherwise returns the failing
 * step's code (afm_error_detail() names the file) and stores nothing. */
AFM_API int afm_labels_load_room(const char *dir, const afm_scene_params_t *params, afm_scene_t **scene,
                                 afm_labels_t **labels);

#ifdef __cplusplus
}
#endif

#endif /* AFM_LABELS_H */
