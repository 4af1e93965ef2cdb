// Internals of the pose scorer: the scene's voxels as separate channels (so
// that eight poses side by side along x read eight consecutive floats), and
// one row of poses scored by either engine.
#ifndef AFM_SRC_SCORE_SCORE_IMPL_H
#define AFM_SRC_SCORE_SCORE_IMPL_H

#include "features/pose_iter_impl.h"

#include <memory>
#include <vector>

namespace afm {
namespace score {

// The voxel rows a scoring run reads: every x of rows y in [y0, y1] of
// slices z in [z0, z1] (inclusive). Channels and rotated normals are filled
// only there, so a small region costs a small fill.
struct Box {
    int y0, y1, z0, z1;
};

// The patches of voxels a vector engine reads with one load per row: `lanes`
// voxels along x (16 or 32) in `rows` consecutive rows y (1 to 4; 32 lanes
// only in one row). Each has a bit in Channels::live.
constexpr int patch_bit(int lanes, int rows) { return lanes == 32 ? 4 : rows - 1; }

// The most normal-cube cells a layout has (cube_cells <= 32).
constexpr size_t kMaxCells = 32 * 32 * 32;

// The scene's voxels as separate float channels, full-grid sized (indexed by
// the scene's linear voxel index) but filled only inside the box. dt is the
// scene's own distance array. live[v] has bit patch_bit(lanes, rows) set
// when some voxel of that patch starting at v has a nonzero normal: where it
// is clear, every normal-cube feature the patch's poses read is zero, and
// the engines skip those multiply-adds (most of the cube is free air).
// d2 and nz2, the squares of dt and nz, are filled only for layouts with
// squares (else NULL).
struct Channels {
    const float *dt = nullptr;
    std::unique_ptr<float[]> oc, nx, ny, nz;
    std::unique_ptr<float[]> d2, nz2;
    std::unique_ptr<uint8_t[]> live;
    Box box{};
};

// The rows read by the poses of rows iy0 .. iy1 of it (every z) whose
// kernels stay on the grid, clamped to it.
Box box_of(const afm_pose_iter &it, int iy0, int iy1);
Box box_union(const Box &a, const Box &b);
Channels channels_of(const afm_scene &s, const Box &box, bool squares);

// A row of poses: every ix and iz of heading t and row iy of the iterator
// (the first of several rows for engines that score rows together).
// rx, ry are the scene's normals rotated into the frame of heading t, per
// voxel, computed with exactly the roundings of features.cpp: rx = c·nx +
// s·ny, ry = (−s)·nx + c·ny. Rotating every voxel once per heading instead of
// every cube cell once per pose takes two thirds of the arithmetic out of the
// inner loop without changing a bit. rx2, ry2 are their float squares,
// for layouts with squares (NULL otherwise).
struct Row {
    const afm_pose_iter *it;
    const Channels *ch;
    const float *rx, *ry;
    const float *rx2, *ry2;
    const float *w;
    float b;
    int t, iy;
    float *out; // the iterator-wide output array
    int x0, x1; // the poses ix in [x0, x1) of the rows are scored
    uint64_t *macs; // if not NULL, the multiply-adds done are added here
};

// Fills rx, ry (full-grid sized) inside box (within ch.box) for a heading
// with cos c, sin s, and their squares rx2, ry2 unless those are NULL.
void rotate_normals(const afm_scene &sc, const Channels &ch, const Box &box, float c, float s, float *rx, float *ry,
                    float *rx2, float *ry2);

// One iterator's poses to score into out (afm_score_poses's arguments).
// With a mask (NT·NY·NX bytes, index (t·NY + iy)·NX + ix), only the (ix,
// iy, t) marked must be scored, every z of each; others may be scored too
// (whole vector blocks are), and the rest of out is left as it was.
struct Job {
    const afm_pose_iter *it;
    const float *w;
    float b;
    float *out;
    const uint8_t *mask = nullptr;
};

// The most rows an engine scores at once (score_rows_avx512).
constexpr int kMaxRows = 4;

// A masked job's marks in a row are scored as spans: a gap of this many
// unmarked poses or more starts a new span (the vector blocks' width along
// x for several rows; a narrower gap costs no more than a new block).
constexpr int kBlockGap = 16;

// Scores every job. All jobs share one scene; each heading's normals are
// rotated once for every job with the same θ grid. Work items are (θ grid,
// heading) pairs, each pose scored by exactly one item, so nthreads (<= 0:
// every core) cannot change a bit. If macs is not NULL it receives the
// multiply-adds done (those skipped over free air not counted; a vector
// block counts all its lanes), for benchmarks. Throws Error(AFM_ENOMEM).
void score_jobs(const afm_scene &scene, const std::vector<Job> &jobs, int nthreads, uint64_t *macs = nullptr);

// Scores one pose through its feature vector (the definition; used for poses
// whose kernel leaves the grid, and by the portable engine).
void score_one(const Row &r, int ix, int iz, std::vector<float> &scratch);

// Engines: the portable one scores row r.iy; the vector ones score rows
// r.iy onwards, at most max_rows of them, and return how many they did.
// The vector ones exist only on x86-64.
void score_row_portable(const Row &r);
bool avx2_available();
int score_rows_avx2(const Row &r, int max_rows);
bool avx512_available();
int score_rows_avx512(const Row &r, int max_rows);

// The engine this CPU runs (AFM_SCORE_ENGINE=avx2 or portable in the
// environment picks a lesser one, for tests and benchmarks).
enum class Engine { portable, avx2, avx512 };
Engine engine();

inline uint64_t pose_index(const afm_pose_iter &it, int ix, int iy, int iz, int t) {
    return ((static_cast<uint64_t>(iy) * it.dims[0] + ix) * it.dims[2] + iz) * it.dims[3] + t;
}

} // namespace score
} // namespace afm

#endif
