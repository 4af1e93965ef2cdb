// Internal entry points of the exact Euclidean distance transform (edt.cpp),
// for library code that already runs inside afm::guard and wants errors as
// afm::Error exceptions rather than return codes.
#ifndef AFM_SRC_SCENE_EDT_IMPL_H
#define AFM_SRC_SCENE_EDT_IMPL_H

#include <cstdint>

namespace afm {
namespace edt {

// The grid shape is checked as the public functions check it: throws
// Error(AFM_EINVAL) for non-positive sizes or nx·ny·nz overflowing size_t,
// Error(AFM_ERANGE) when a squared distance could exceed 32 bits (the sum of
// (n−1)² over the axes reaches UINT32_MAX).
void check_shape(int nx, int ny, int nz);

// Squared distances in voxel units; UINT32_MAX where no voxel is occupied.
// Arguments as afm_edt_compute_sq; occ and out must not be NULL.
void compute_sq(const uint8_t *occ, int nx, int ny, int nz, int nthreads, uint32_t *out);

// Distances in metres; AFM_EDT_INFINITY where no voxel is occupied.
// Arguments as afm_edt_compute; throws std::bad_alloc for its scratch grid.
void compute(const uint8_t *occ, int nx, int ny, int nz, float voxel_size, int nthreads, float *out);

} // namespace edt
} // namespace afm

#endif
