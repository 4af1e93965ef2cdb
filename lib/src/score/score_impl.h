// Internals of the pose scorer: the scene's voxels as separate channels (so
// that eight poses side by side along x read eight consecutive floats), and
// one row of poses scored by either engine.
#ifndef AFM_SRC_SCORE_SCORE_IMPL_H
#define AFM_SRC_SCORE_SCORE_IMPL_H

#include "features/pose_iter_impl.h"

#include <vector>

namespace afm {
namespace score {

struct Channels {
    std::vector<float> dt, oc, nx, ny, nz; // one value per voxel each
};

Channels channels_of(const afm_scene &s);

// A row of poses: every ix and iz of heading t and row iy of the iterator.
// rx, ry are the scene's normals rotated into the frame of heading t, per
// voxel, computed with exactly the roundings of features.cpp: rx = c·nx +
// s·ny, ry = (−s)·nx + c·ny. Rotating every voxel once per heading instead of
// every cube cell once per pose takes two thirds of the arithmetic out of the
// inner loop without changing a bit.
struct Row {
    const afm_pose_iter *it;
    const Channels *ch;
    const float *rx, *ry;
    const float *w;
    float b;
    int t, iy;
    float *out; // the iterator-wide output array
};

// Fills rx, ry (resized to the voxel count) for heading t.
void rotate_normals(const Channels &ch, float c, float s, std::vector<float> &rx, std::vector<float> &ry);

// Scores one pose through its feature vector (the definition; used for poses
// whose kernel leaves the grid, and by the portable engine).
void score_one(const Row &r, int ix, int iz, std::vector<float> &scratch);

// Engines: each scores a whole row. The AVX2 one exists only on x86-64.
void score_row_portable(const Row &r);
bool avx2_available();
void score_row_avx2(const Row &r);

inline uint64_t pose_index(const afm_pose_iter &it, int ix, int iy, int iz, int t) {
    return ((static_cast<uint64_t>(iy) * it.dims[0] + ix) * it.dims[2] + iz) * it.dims[3] + t;
}

} // namespace score
} // namespace afm

#endif
