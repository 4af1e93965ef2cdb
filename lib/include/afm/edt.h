/* afm/edt.h — the exact Euclidean distance transform of a voxel grid
 * (thesis eq. 3.22), by the separable linear-time lower-envelope algorithm of
 * Felzenszwalb & Huttenlocher ("Distance Transforms of Sampled Functions",
 * Theory of Computing 8, 2012), one pass per axis.
 *
 * Grids are dense, x fastest: index = x + nx·(y + ny·z).
 *
 * Thread contract: reentrant. nthreads > 1 splits each pass over rows; the
 * result is bit-identical for any thread count.
 */
#ifndef AFM_EDT_H
#define AFM_EDT_H

#include <stddef.h>
#include <stdint.h>

#include "afm/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The value written where no occupied voxel exists in the whole grid. */
#define AFM_EDT_INFINITY 3.0e38f

/* Computes, for every voxel, the Euclidean distance in metres from its
 * centre to the centre of the nearest voxel with occ != 0 (0 at occupied
 * voxels): out[i] = voxel_size · min_j |p_i − p_j|. occ and out hold
 * nx·ny·nz elements; out is a caller-owned buffer. A grid without any
 * occupied voxel gets AFM_EDT_INFINITY everywhere. nthreads <= 0 uses all
 * cores. Returns 0; AFM_EINVAL (NULL, a non-positive size, a voxel_size not
 * finite and positive, or so large that the grid's longest distance would
 * reach AFM_EDT_INFINITY); AFM_ERANGE (an axis over 65536 voxels, or
 * (nx−1)² + (ny−1)² + (nz−1)² ≥ UINT32_MAX, so that a squared distance
 * could exceed 32 bits); or AFM_ENOMEM. */
AFM_API int afm_edt_compute(const uint8_t *occ, int nx, int ny, int nz, float voxel_size, int nthreads,
                            float *out);

/* As afm_edt_compute, but writes squared distances in voxel units (exact
 * integers, UINT32_MAX where none exists). Same errors. */
AFM_API int afm_edt_compute_sq(const uint8_t *occ, int nx, int ny, int nz, int nthreads, uint32_t *out);

#ifdef __cplusplus
}
#endif

#endif /* AFM_EDT_H */
