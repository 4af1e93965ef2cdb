/* afm/level.h — levelling a scan whose floor is not horizontal.
 *
 * afm's pose grid stands every skeleton at a height above one floor height,
 * with +z up (thesis §3.2.6). Reconstructions made without gravity, such as
 * many ScanNet scans, come tilted: of the 14 scans in
 * ../shared/data/scannet-rooms/, three are 3–15° off level, which puts a seat
 * at one end of the room 0.2–0.4 m above the other end's. Levelling finds
 * the floor plane and rotates the cloud so that it is horizontal.
 *
 * The floor plane is the RANSAC plane within max_tilt of horizontal that
 * holds the most points within `inlier` of it, less twice those more than
 * `below` under it (a floor has nothing under it; a table top or a seat has
 * the floor), refined by least squares on its inliers. A cloud with a
 * sensor origin (one camera's frame) has its floor at least 0.2 m under
 * the sensor. The candidates are
 * drawn from a fixed-seed generator over a fixed subsample: the same cloud
 * always gives the same transform.
 *
 * The rotation turns the plane's normal onto +z about the centroid of its
 * inliers, so points near the floor's middle barely move and the floor's
 * height there is kept. Maps made from a levelled cloud are in the
 * levelled frame; the transform maps the cloud's frame into it.
 *
 * Robots' own maps are levelled by their IMU and need none of this.
 */
#ifndef AFM_LEVEL_H
#define AFM_LEVEL_H

#include <stddef.h>

#include "afm/cloud.h"
#include "afm/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double max_tilt;   /* degrees from horizontal a floor may be. Default 20. Range (0, 45]. */
    double inlier;     /* metres from the plane a floor point may be. Default 0.03. Range (0, 1]. */
    double below;      /* metres under the plane a point counts against it. Default 0.10. Range (0, 10]. */
    int iterations;    /* RANSAC candidates. Default 2000. Range [1, 1000000]. */
    double min_share;  /* share of the points the floor must hold. Default 0.05. Range (0, 1]. */
    double max_under;  /* share of the points that may lie more than `below` under it (noise under a
                          real floor; a wall or a table top taken for one has far more). Default 0.10.
                          Range [0, 1]. */
} afm_level_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_level_params_default(afm_level_params_t *p);

typedef struct {
    double transform[16]; /* row-major 4 × 4: p_levelled = T · p (a rotation about pivot) */
    double normal[3];     /* the floor's unit normal in the cloud's frame (z > 0) */
    double pivot[3];      /* the centroid of the floor's inliers (it does not move) */
    double tilt;          /* degrees between the floor's normal and +z */
    double floor_z;       /* the floor's height once levelled, metres */
    size_t inliers;       /* points of the cloud within `inlier` of the floor */
} afm_level_t;

/* Estimates the floor plane of a cloud and the transform that levels it,
 * without changing the cloud. Returns 0, AFM_EINVAL (NULL argument, a
 * parameter out of range) or AFM_ENOTFOUND (no plane within max_tilt holds
 * min_share of the points with at most max_under of them under it: no
 * plausible floor faces +z; afm_error_detail() says what the best plane
 * held). */
AFM_API int afm_level_estimate(const afm_cloud_t *cloud, const afm_level_params_t *params, afm_level_t *out);

/* Applies a rigid transform (row-major 4 × 4, last row 0 0 0 1, rotation
 * part orthonormal within 1e-6) to a cloud's points, normals and sensor
 * origin. Returns 0 or AFM_EINVAL (the cloud is unchanged then). */
AFM_API int afm_cloud_transform(afm_cloud_t *cloud, const double transform[16]);

/* afm_level_estimate, then afm_cloud_transform with its transform. out may
 * be NULL. On failure the cloud is unchanged. */
AFM_API int afm_cloud_level(afm_cloud_t *cloud, const afm_level_params_t *params, afm_level_t *out);

/* ---- which way is up (clouds in a camera frame) */

/* The axis of a cloud's frame that points up. A depth camera's frame (x
 * right, y down, z forward: PCL's grabbers, ROS's depth_image_proc) has
 * AFM_UP_NEG_Y; a gravity-aligned map has AFM_UP_Z. */
typedef enum {
    AFM_UP_X = 0,
    AFM_UP_NEG_X = 1,
    AFM_UP_Y = 2,
    AFM_UP_NEG_Y = 3,
    AFM_UP_Z = 4,
    AFM_UP_NEG_Z = 5
} afm_up_t;

/* "x", "-x", "+x", … "-z" → *out. Returns 0 or AFM_EINVAL. */
AFM_API int afm_up_from_name(const char *name, afm_up_t *out);

/* "x", "-x", … "-z"; "?" for a value out of range. */
AFM_API const char *afm_up_name(int up);

/* The rotation (row-major 4 × 4, no translation) that turns the axis `up`
 * onto +z: for AFM_UP_NEG_Y, x stays x, the camera's forward z becomes y
 * and its up −y becomes z. Returns 0 or AFM_EINVAL (up out of range, NULL). */
AFM_API int afm_up_transform(int up, double transform[16]);

/* Which axis the cloud's floor faces: the first of +z (a map), -y (a depth
 * camera's frame), +y (a mesh exported y-up), +x, -x, -z that, turned up,
 * has a floor (afm_level_estimate). A guess, not a proof: a room's walls
 * have nothing beyond them either, so a room turned on its side may give a
 * wall. *level (may be NULL) receives that floor, in the frame turned by
 * afm_up_transform(*up).
 * Returns 0, AFM_EINVAL, or AFM_ENOTFOUND when no axis has a floor (not a
 * room's scan, or too little of its floor seen). Costs up to six
 * afm_level_estimate. */
AFM_API int afm_level_find_up(const afm_cloud_t *cloud, const afm_level_params_t *params, afm_up_t *up,
                              afm_level_t *level);

#ifdef __cplusplus
}
#endif

#endif
