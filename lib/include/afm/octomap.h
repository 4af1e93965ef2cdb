/* afm/octomap.h — OctoMap trees for programs that keep their own (afmd).
 *
 * afm_cloud_load reads an OctoMap .bt or .ot file as the cloud of the
 * centres of its occupied finest voxels, listed in the order of their keys
 * (below), so that the cloud is a function of which voxels are occupied
 * alone, however the tree was built or pruned. A program that keeps an
 * octomap::OcTree of its own builds that same cloud from the tree's
 * occupied keys with these functions, and checks a tree file before handing
 * it to OctoMap's readers, which trust their input (a truncated or hand-made
 * stream makes them read uninitialised bytes and recurse without limit).
 *
 * Thread contract: reentrant.
 */
#ifndef AFM_OCTOMAP_H
#define AFM_OCTOMAP_H

#include <stddef.h>
#include <stdint.h>

#include "afm/cloud.h"
#include "afm/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A finest voxel's OctoMap key (16 bits per axis) packed into 64 bits,
 * z << 32 | y << 16 | x: ascending packed keys list voxels z-major, then y,
 * then x. */
static inline uint64_t afm_octomap_key(unsigned x, unsigned y, unsigned z) {
    return ((uint64_t)z << 32) | ((uint64_t)y << 16) | (uint64_t)x;
}

/* What afm_octomap_check found in a tree file. */
typedef struct {
    int binary;         /* 1: .bt (occupancy bits only), 0: .ot (full node data) */
    char type[32];      /* the header's tree type ("OcTree", "ColorOcTree", ...; a
                         * longer one is cut), NUL-terminated */
    uint64_t nodes;     /* nodes in the tree (the header's count, which the data hold) */
    double resolution;  /* metres */
    size_t data_offset; /* where the node data begin in the buffer */
    size_t data_size;   /* their length: OctoMap's readBinaryData (.bt) or readData
                         * (.ot) on a stream of exactly these bytes reads them all */
} afm_octomap_info_t;

/* Checks that data[size] holds a complete, well-formed OctoMap tree file as
 * afm reads it: the header, then every node's bytes present and no node
 * deeper than 16 levels. name is used in error messages only and may be
 * NULL. A .ot file's type must be one whose node size afm knows (OcTree,
 * OcTreeStamped, ColorOcTree, CountingOcTree). On success fills *info and
 * returns 0; else returns AFM_EINVAL (NULL argument), AFM_EFORMAT (malformed
 * or truncated; afm_error_detail() says where) or AFM_EUNSUPPORTED (another
 * .ot tree type), and *info is untouched. */
AFM_API int afm_octomap_check(const void *data, size_t size, const char *name, afm_octomap_info_t *info);

/* The occupied finest voxels of the tree file in data[size] (checked as
 * afm_octomap_check does), as packed keys in ascending order: a leaf of a
 * pruned tree stands for every finest voxel it covers. The points
 * afm_cloud_load reads from the file are their centres in this order. On
 * success stores a malloc'd array in *keys (the caller frees it with
 * free()) and its length in *n, and returns 0; else returns AFM_EINVAL,
 * AFM_EFORMAT, AFM_EUNSUPPORTED, AFM_ERANGE (more than max_points voxels),
 * AFM_EEMPTY (no node, or none occupied) or AFM_ENOMEM, and *keys and *n
 * are untouched. */
AFM_API int afm_octomap_occupied_keys(const void *data, size_t size, const char *name, uint64_t max_points,
                                      uint64_t **keys, size_t *n);

/* The cloud of the centres of the finest voxels with the packed keys
 * keys[n], in that order, on the grid of an OctoMap tree of the given
 * resolution (metres, OctoMap's keyToCoord): with the keys ascending (as
 * afm_octomap_occupied_keys gives them), exactly the points afm_cloud_load
 * reads from a tree file whose occupied voxels they are. NULL on keys NULL,
 * n == 0, a key with bits above the 48th set or a resolution not in
 * [1e-6, 1000] (afm_error_detail() says which). The caller owns the cloud;
 * free it with afm_cloud_destroy(). */
AFM_API afm_cloud_t *afm_cloud_from_octomap_keys(const uint64_t *keys, size_t n, double resolution);

#ifdef __cplusplus
}
#endif

#endif /* AFM_OCTOMAP_H */
