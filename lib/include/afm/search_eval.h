/* afm/search_eval.h — judging object search (thesis §6.2.2, Table 6.1) on
 * synthetic rooms, whose objects are known exactly: which objects a camera
 * at each viewpoint sees (ray cast against the room's primitives, within
 * the camera's field of view and depth range, the screen facing it), and a
 * baseline that spends the same number of views covering the free floor
 * evenly, knowing nothing of people.
 *
 * Frames as in afm/synth.h: metres, the floor at z = 0.
 *
 * Thread contract: reentrant.
 */
#ifndef AFM_SEARCH_EVAL_H
#define AFM_SEARCH_EVAL_H

#include <stddef.h>

#include "afm/common.h"
#include "afm/grid.h"
#include "afm/search.h"
#include "afm/synth.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The robot's camera. */
typedef struct {
    double height;      /* above the floor, metres. Default 1.2. Range [0.1, 3] */
    double pitch;       /* downwards, radians. Default 0.1. Range [−1.5, 1.5] */
    double fov_h;       /* horizontal field of view, radians. Default 1.01 (58°, Kinect-class as afm/synth.h) */
    double fov_v;       /* vertical, radians. Default 0.79 (45°: 58° at 4:3) */
    double range_min;   /* depth range, metres. Defaults 0.5 and 4.0 (as afm/synth.h) */
    double range_max;
    /* An object's face must turn towards the camera: the angle between its
     * front normal and the direction to the camera at most this, radians.
     * Default 1.05 (60°): the thesis's detector was trained on frontal
     * views (§6.2.2). Range (0, π]. */
    double max_incidence;
    /* The face is sampled on a samples × samples grid; the object is seen
     * when at least min_visible of the samples are in view, unoccluded and
     * facing. Defaults 3 and 0.5. Ranges [1, 50], (0, 1]. */
    int samples;
    double min_visible;
} afm_camera_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_camera_params_default(afm_camera_params_t *p);

/* What a set of views saw. */
typedef struct {
    size_t n_objects;          /* items of the kind in the room */
    size_t n_views;
    size_t views_with_object;  /* views that see at least one of them (Table 6.1: "snaps with monitors") */
    size_t objects_seen;       /* items seen from at least one view */
} afm_search_eval_t;

/* Casts the views (position x, y at camera height, heading theta) against
 * the room's primitives and counts the items of kind item_kind (an
 * afm_item_kind_t, e.g. AFM_ITEM_MONITOR) they see. An item's face is its
 * glossy primitive (a screen) if it has one, else its largest box; its
 * front is the item's local +x. When seen is not NULL it receives
 * n_views × n_objects bytes, 1 where view i sees object j (objects in the
 * room's item order). cam NULL means the defaults. Returns 0 or AFM_EINVAL
 * (NULL, bad kind or params). */
AFM_API int afm_search_eval_synth(const afm_synth_room_t *room, int item_kind, const afm_viewpoint_t *views,
                                  size_t n_views, const afm_camera_params_t *cam, afm_search_eval_t *out,
                                  unsigned char *seen);

/* The baseline: k views that cover the free floor evenly. Candidates are
 * the free cells of `robot` (where the robot may stand, e.g. the inflated
 * obstacle grid) on a lattice of `spacing` metres, each with 8 headings;
 * targets are the free cells of `robot` every 0.2 m. A view covers a target
 * within the camera's depth range and horizontal field of view whose
 * straight line from the view crosses no blocked cell of `sight` (e.g. the
 * obstacle grid before inflation; same geometry as robot). Views are picked
 * greedily, each covering the most targets not yet covered (ties: the
 * lower candidate), until k are picked or none adds anything. out holds k
 * entries; *n receives the number picked; their value is the number of
 * targets each newly covered. Returns 0, AFM_EINVAL or AFM_EMISMATCH. */
AFM_API int afm_search_coverage_viewpoints(const afm_grid_t *robot, const afm_grid_t *sight, size_t k,
                                           double spacing, const afm_camera_params_t *cam, afm_viewpoint_t *out,
                                           size_t *n);

#ifdef __cplusplus
}
#endif

#endif /* AFM_SEARCH_EVAL_H */
