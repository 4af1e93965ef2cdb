// The AVX2 engine of afm_score_poses: sixteen poses side by side along x at
// once, two vectors of eight, each lane doing exactly the canonical
// arithmetic of afm_score_features (four fused multiply-add chains in feature
// order, then ((a0 + a1) + (a2 + a3)) + b), so the result is bit-identical.
// Reading the voxels directly saves building 3 030 features per pose: the
// sixteen poses share every voxel offset, so each feature is one
// unaligned load of sixteen consecutive floats.
#include "score/score_impl.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <vector>

namespace afm {
namespace score {

#if defined(__x86_64__)

bool avx2_available() {
    static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return ok;
}

namespace {

constexpr int kLanes = 16;

// Eight accumulators: [vector of eight poses][a_0..a_3]. Every index below is
// a compile-time constant, so they all stay in registers.
struct Acc {
    __m256 a[2][4];
};

template <int K>
__attribute__((target("avx2,fma"), always_inline)) inline void add(Acc &acc, float w, const float *x) {
    const __m256 wv = _mm256_set1_ps(w);
    acc.a[0][K] = _mm256_fmadd_ps(wv, _mm256_loadu_ps(x), acc.a[0][K]);
    acc.a[1][K] = _mm256_fmadd_ps(wv, _mm256_loadu_ps(x + 8), acc.a[1][K]);
}

// One cube cell: its rotated normal (rx, ry, nz) into accumulators K0, K1,
// K2 with weights w[0..2].
template <int K0, int K1, int K2>
__attribute__((target("avx2,fma"), always_inline)) inline void add_cell(Acc &acc, const float *w, const float *rx,
                                                                        const float *ry, const float *nz) {
    const __m256 w0 = _mm256_set1_ps(w[0]), w1 = _mm256_set1_ps(w[1]), w2 = _mm256_set1_ps(w[2]);
    for (int v = 0; v < 2; ++v) {
        acc.a[v][K0] = _mm256_fmadd_ps(w0, _mm256_loadu_ps(rx + 8 * v), acc.a[v][K0]);
        acc.a[v][K1] = _mm256_fmadd_ps(w1, _mm256_loadu_ps(ry + 8 * v), acc.a[v][K1]);
        acc.a[v][K2] = _mm256_fmadd_ps(w2, _mm256_loadu_ps(nz + 8 * v), acc.a[v][K2]);
    }
}

// Scores sixteen poses starting at voxel index base. Requires the layout's
// 2·15 joint features and a cube whose cell count is a multiple of four
// (score_row_avx2 checks): then feature 30 + 3c + k goes to accumulator
// (2 + 3c + k) mod 4, a pattern that repeats every four cells.
// Lanes [lane0, lane1) are stored, as poses ix + lane.
__attribute__((target("avx2,fma"))) void score_block(const Row &r, long base, int ix, int iz, int lane0, int lane1) {
    const afm_pose_iter &it = *r.it;
    const features::PoseKernel &k = it.kernels[r.t];
    const Channels &ch = *r.ch;
    const float *w = r.w;
    const long *js = k.joint_steps.data();
    Acc acc;
    for (int v = 0; v < 2; ++v)
        for (int a = 0; a < 4; ++a)
            acc.a[v][a] = _mm256_setzero_ps();
    // Features 0..29: d_j then c_j; feature i goes to accumulator i mod 4.
    const float *dt = ch.dt + base, *oc = ch.oc.get() + base;
    const float *src[32];
    for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
        src[j] = dt + js[j];
        src[AFM_JOINT_COUNT + j] = oc + js[j];
    }
    for (int i = 0; i < 28; i += 4) {
        add<0>(acc, w[i], src[i]);
        add<1>(acc, w[i + 1], src[i + 1]);
        add<2>(acc, w[i + 2], src[i + 2]);
        add<3>(acc, w[i + 3], src[i + 3]);
    }
    add<0>(acc, w[28], src[28]);
    add<1>(acc, w[29], src[29]);

    const float *rx = r.rx + base, *ry = r.ry + base, *nz = ch.nz.get() + base;
    const long *cs = k.cell_steps.data();
    const size_t cells = k.cell_steps.size();
    const float *wc = w + 2 * AFM_JOINT_COUNT;
    for (size_t q = 0; q < cells; q += 4, wc += 12) {
        add_cell<2, 3, 0>(acc, wc, rx + cs[q], ry + cs[q], nz + cs[q]);
        add_cell<1, 2, 3>(acc, wc + 3, rx + cs[q + 1], ry + cs[q + 1], nz + cs[q + 1]);
        add_cell<0, 1, 2>(acc, wc + 6, rx + cs[q + 2], ry + cs[q + 2], nz + cs[q + 2]);
        add_cell<3, 0, 1>(acc, wc + 9, rx + cs[q + 3], ry + cs[q + 3], nz + cs[q + 3]);
    }

    alignas(32) float lanes[kLanes];
    const __m256 b = _mm256_set1_ps(r.b);
    for (int v = 0; v < 2; ++v) {
        const __m256 sum = _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(acc.a[v][0], acc.a[v][1]),
                                                       _mm256_add_ps(acc.a[v][2], acc.a[v][3])),
                                         b);
        _mm256_store_ps(lanes + 8 * v, sum);
    }
    for (int lane = lane0; lane < lane1; ++lane)
        r.out[pose_index(it, ix + lane, r.iy, iz, r.t)] = lanes[lane];
}

} // namespace

void score_row_avx2(const Row &r) {
    const afm_pose_iter &it = *r.it;
    const afm_scene &s = *it.scene;
    const features::PoseKernel &k = it.kernels[r.t];
    const int n[3] = {s.info.nx, s.info.ny, s.info.nz};
    if (it.layout.n_joints != AFM_JOINT_COUNT || k.cell_steps.size() % 4 != 0) {
        score_row_portable(r); // a layout the vector path was not written for
        return;
    }
    std::vector<float> scratch;
    const int ty = it.first[1] + r.iy;
    const bool y_inside = ty + k.lo[1] >= 0 && ty + k.hi[1] < n[1];
    for (int iz = 0; iz < it.dims[2]; ++iz) {
        const int tz = it.first[2] + iz;
        const bool yz_inside = y_inside && tz + k.lo[2] >= 0 && tz + k.hi[2] < n[2];
        // Blocks of sixteen voxels side by side take the vector path when
        // every kernel of the block stays on the grid. A block may start
        // before the row or end after it (a region narrower than sixteen,
        // or the row's last block shifted back inside the grid): it then
        // computes poses outside the row and stores only the row's own.
        // Poses whose kernels leave the grid go through the features.
        const int x_min = -k.lo[0], x_max = n[0] - 1 - k.hi[0] - (kLanes - 1); // allowed block starts
        for (int ix = 0; ix < it.dims[0];) {
            const int want = it.first[0] + ix;
            const int tx = std::min(want, x_max);
            if (yz_inside && tx >= x_min && tx + kLanes > want) {
                const int end = std::min(it.dims[0], tx - it.first[0] + kLanes);
                score_block(r, static_cast<long>(s.index(tx, ty, tz)), tx - it.first[0], iz, ix - (tx - it.first[0]),
                            end - (tx - it.first[0]));
                ix = end;
            } else {
                score_one(r, ix, iz, scratch);
                ++ix;
            }
        }
    }
}

#else // not x86-64: the portable engine only

bool avx2_available() { return false; }
void score_row_avx2(const Row &r) { score_row_portable(r); }

#endif

} // namespace score
} // namespace afm
