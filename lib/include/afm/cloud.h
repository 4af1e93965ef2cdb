/* afm/cloud.h — point clouds: loading PCD, PLY and OctoMap files, building
 * clouds from arrays in memory, saving PCD and PLY.
 *
 * A cloud is points in metres, in the map frame (z up), with optional
 * per-point surface normals, optional per-point integer labels (e.g. the
 * NYU40 class ids of a ScanNet mesh) and an optional sensor origin. Meshes
 * are sampled to points on load, each sample keeping its face's normal and
 * label.
 *
 * Thread contract: an afm_cloud_t is not thread-safe; a cloud that is no
 * longer modified may be read from many threads.
 */
#ifndef AFM_CLOUD_H
#define AFM_CLOUD_H

#include <stddef.h>
#include <stdint.h>

#include "afm/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct afm_cloud afm_cloud_t;

/* File formats. AFM_FORMAT_AUTO picks the reader by the file's magic bytes
 * ("ply", "# .PCD" / "VERSION", "# Octomap OcTree") and then its extension. */
typedef enum {
    AFM_FORMAT_AUTO = 0,
    AFM_FORMAT_PLY_ASCII = 1,
    AFM_FORMAT_PLY_BINARY_LE = 2,
    AFM_FORMAT_PLY_BINARY_BE = 3,
    AFM_FORMAT_PCD_ASCII = 4,
    AFM_FORMAT_PCD_BINARY = 5,
    AFM_FORMAT_PCD_BINARY_COMPRESSED = 6,
    AFM_FORMAT_OCTOMAP_BT = 7, /* binary OcTree (occupied leaves become points) */
    AFM_FORMAT_OCTOMAP_OT = 8  /* full .ot OcTree; any tree type OctoMap reads */
} afm_format_t;

/* Limits and options for loading. */
typedef struct {
    /* Mean spacing of the points sampled on mesh faces, in metres. Faces are
     * sampled uniformly by area with a fixed seed, so loading is
     * deterministic. Default 0.02 m. Range (0, 1]. */
    double mesh_sample_spacing;
    /* Refuse files that declare or would produce more points than this.
     * Default 50 000 000. */
    uint64_t max_points;
    /* Seed of the mesh sampler. Default 1. */
    uint64_t seed;
    /* The PLY vertex property or PCD field read as the per-point labels
     * (afm_cloud_labels), NUL-terminated. Default "label"; e.g. "instance"
     * reads ScanNet-style object instance ids instead of classes. */
    char label_property[32];
} afm_load_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_load_params_default(afm_load_params_t *p);

/* Loads a cloud from a file (PLY point cloud or triangle mesh, PCD, OctoMap
 * .bt/.ot). params may be NULL for the defaults; format may be
 * AFM_FORMAT_AUTO. Points that are NaN or infinite are skipped (PCD
 * organised clouds hold NaN for missing returns); an unreadable, malformed or
 * truncated file is refused as a whole.
 *
 * On success stores a new cloud in *out and returns 0; the caller owns it and
 * frees it with afm_cloud_destroy(). On failure returns AFM_EIO (cannot
 * read), AFM_EFORMAT (malformed; afm_error_detail() names the file and what
 * is wrong), AFM_ERANGE (over max_points), AFM_EUNSUPPORTED or AFM_EEMPTY (no
 * finite points), and *out is untouched. */
AFM_API int afm_cloud_load(const char *path, afm_format_t format, const afm_load_params_t *params,
                           afm_cloud_t **out);

/* Loads a cloud from a buffer holding a file's bytes (same rules as
 * afm_cloud_load; name is used in error messages only and may be NULL).
 * OctoMap buffers are supported too. */
AFM_API int afm_cloud_load_buffer(const void *data, size_t size, const char *name, afm_format_t format,
                                  const afm_load_params_t *params, afm_cloud_t **out);

/* Creates a cloud from n points xyz[3n] (metres) and optional unit normals
 * normals[3n] (NULL for none). The arrays are copied. Returns NULL if n == 0,
 * xyz is NULL or a value is not finite (afm_error_detail() says which). The
 * caller owns the cloud. */
AFM_API afm_cloud_t *afm_cloud_create(const float *xyz, const float *normals, size_t n);

/* Frees a cloud. A no-op on NULL. */
AFM_API void afm_cloud_destroy(afm_cloud_t *cloud);

/* Number of points. */
AFM_API size_t afm_cloud_size(const afm_cloud_t *cloud);

/* The points as 3 floats each (x, y, z in metres), owned by the cloud. */
AFM_API const float *afm_cloud_points(const afm_cloud_t *cloud);

/* The normals as 3 floats each, or NULL if the cloud has none. */
AFM_API const float *afm_cloud_normals(const afm_cloud_t *cloud);

/* The per-point labels, one each, owned by the cloud; NULL if the cloud has
 * none. Loading fills them from a PLY vertex property "label" or a PCD field
 * "label" (COUNT 1; afm_load_params_t.label_property names another): any integer type, or a floating-point type holding an
 * integer; a negative or non-integer label refuses the file. A mesh's
 * samples take their face's label: the most common label among its
 * vertices, ties going to the label met first in the face's vertex order.
 * docs/clouds.md has the details. */
AFM_API const uint32_t *afm_cloud_labels(const afm_cloud_t *cloud);

/* Sets the per-point labels: labels[n] is copied and n must equal
 * afm_cloud_size(cloud). labels NULL with n 0 removes the cloud's labels.
 * Returns 0 or AFM_EINVAL (the cloud is then unchanged). */
AFM_API int afm_cloud_set_labels(afm_cloud_t *cloud, const uint32_t *labels, size_t n);

/* Sets the position of the sensor that saw the points (metres, map frame).
 * Scenes built from the cloud orient their normals towards it; the cloud's
 * own normals are stored as given. Returns AFM_EINVAL if not finite. */
AFM_API int afm_cloud_set_sensor_origin(afm_cloud_t *cloud, const double origin[3]);

/* Copies the sensor origin to origin[3]; returns AFM_ENOTFOUND if the cloud
 * has none (a PCD's VIEWPOINT sets it when its translation is not zero). */
AFM_API int afm_cloud_sensor_origin(const afm_cloud_t *cloud, double origin[3]);

/* Saves the cloud as PLY or PCD (format must be one of the PLY or PCD
 * values; normals and labels are written when present: PLY "property uint
 * label", PCD field "label" of SIZE 4, TYPE U). Writes to a temporary file and
 * renames it, so a crash never leaves a torn file at path. Returns 0,
 * AFM_EINVAL, AFM_EUNSUPPORTED or AFM_EIO. */
AFM_API int afm_cloud_save(const afm_cloud_t *cloud, const char *path, afm_format_t format);

#ifdef __cplusplus
}
#endif

#endif /* AFM_CLOUD_H */
