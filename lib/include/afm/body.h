/* afm/body.h — virtual human skeletons: templates, poses, and deriving
 * templates from recorded skeletons (thesis §3.2.7.1).
 *
 * A template is 15 joints in its own frame: metres, z up, torso at the
 * origin, the person facing +x (their left is +y), plus the height of the
 * torso above the floor the person stands or sits on. A pose g = (x, y, z, θ)
 * places it in the world: H_w(g) = [x y z]ᵀ + R_z(θ)·H_l (eq. 3.21), with z
 * the torso's height in the map frame.
 *
 * Thread contract: all functions are reentrant; templates are plain values.
 */
#ifndef AFM_BODY_H
#define AFM_BODY_H

#include <stddef.h>
#include <stdint.h>

#include "afm/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Joints in OpenNI order, as recorded by CAD-60. */
typedef enum {
    AFM_JOINT_HEAD = 0,
    AFM_JOINT_NECK = 1,
    AFM_JOINT_TORSO = 2,
    AFM_JOINT_LEFT_SHOULDER = 3,
    AFM_JOINT_LEFT_ELBOW = 4,
    AFM_JOINT_RIGHT_SHOULDER = 5,
    AFM_JOINT_RIGHT_ELBOW = 6,
    AFM_JOINT_LEFT_HIP = 7,
    AFM_JOINT_LEFT_KNEE = 8,
    AFM_JOINT_RIGHT_HIP = 9,
    AFM_JOINT_RIGHT_KNEE = 10,
    AFM_JOINT_LEFT_HAND = 11,
    AFM_JOINT_RIGHT_HAND = 12,
    AFM_JOINT_LEFT_FOOT = 13,
    AFM_JOINT_RIGHT_FOOT = 14,
    AFM_JOINT_COUNT = 15
} afm_joint_t;

#define AFM_SKELETON_NAME_MAX 48

/* A skeleton template. A plain value: copy it freely. */
typedef struct {
    char name[AFM_SKELETON_NAME_MAX];  /* e.g. "sitting-working", NUL-terminated */
    float torso_height;                /* torso above the floor, metres */
    float joints[AFM_JOINT_COUNT][3];  /* template frame, metres; torso = (0,0,0) */
} afm_skeleton_t;

/* A pose of a skeleton's torso: position in metres (map frame), yaw in
 * radians about +z (0 faces +x). */
typedef struct {
    double x, y, z, theta;
} afm_pose_t;

/* Returns the short name of a joint ("head", "left_hip", ...), or NULL for an
 * index outside [0, AFM_JOINT_COUNT). */
AFM_API const char *afm_joint_name(int joint);

/* The built-in templates derived from CAD-60 (see docs/skeletons.md):
 * "sitting-relaxing", "sitting-working", "standing-working". */
AFM_API int afm_skeleton_builtin_count(void);

/* Copies built-in template i (0 <= i < afm_skeleton_builtin_count()) to *out.
 * Returns 0 or AFM_EINVAL. */
AFM_API int afm_skeleton_builtin(int i, afm_skeleton_t *out);

/* Copies the built-in template with the given name to *out. Returns 0,
 * AFM_EINVAL or AFM_ENOTFOUND. */
AFM_API int afm_skeleton_builtin_by_name(const char *name, afm_skeleton_t *out);

/* Loads templates from a text file (format in docs/skeletons.md) into
 * out[0..max). Stores the number read in *count. Returns 0, AFM_EIO,
 * AFM_EFORMAT (afm_error_detail() names the file and line), AFM_ERANGE (more
 * than max templates) or AFM_EINVAL. */
AFM_API int afm_skeleton_load(const char *path, afm_skeleton_t *out, int max, int *count);

/* Parses templates from text in memory (same format; name is used in error
 * messages and may be NULL). */
AFM_API int afm_skeleton_parse(const char *text, size_t len, const char *name, afm_skeleton_t *out, int max,
                               int *count);

/* Saves count templates to a text file atomically. Returns 0, AFM_EINVAL or
 * AFM_EIO. */
AFM_API int afm_skeleton_save(const char *path, const afm_skeleton_t *t, int count);

/* Places a template at a pose (eq. 3.21): out[j] = [x y z] + R_z(θ)·joints[j]. */
AFM_API void afm_skeleton_place(const afm_skeleton_t *t, const afm_pose_t *pose, float out[AFM_JOINT_COUNT][3]);

/* The limbs of the OpenNI skeleton, for drawing and collision checks: bone
 * i in [0, AFM_BONE_COUNT) joins joints *a and *b. Returns 0, or AFM_ERANGE
 * for i out of range (then *a, *b are untouched). */
#define AFM_BONE_COUNT 14
AFM_API int afm_skeleton_bone(int i, int *a, int *b);

/* Turns a recorded skeleton into a template: raw[j] are joints in a z-up
 * frame in metres; floor_z is the floor height in that frame. The result has
 * its torso at the origin and faces +x (the heading is taken from the hips
 * and shoulders: the person's left is +y), with torso_height = torso z −
 * floor_z. name may be NULL. Returns 0 or AFM_EINVAL (non-finite input, or
 * hips and shoulders too close to give a heading). */
AFM_API int afm_skeleton_normalize(const float raw[AFM_JOINT_COUNT][3], float floor_z, const char *name,
                                   afm_skeleton_t *out);

/* k-means over templates (k-means++ seeding with seed, Lloyd iterations to
 * convergence; distance = sum of squared joint distances plus the squared
 * torso-height difference). Writes k centroids (their names "cluster-<i>")
 * to centroids[k], and each sample's cluster to assignment[n] (may be NULL).
 * Deterministic for a given seed. Returns 0, AFM_EINVAL (k < 1 or k > n). */
AFM_API int afm_skeleton_kmeans(const afm_skeleton_t *samples, size_t n, int k, uint64_t seed,
                                afm_skeleton_t *centroids, int *assignment);

#ifdef __cplusplus
}
#endif

#endif /* AFM_BODY_H */
