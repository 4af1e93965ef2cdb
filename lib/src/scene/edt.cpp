// The exact Euclidean distance transform of a voxel grid (thesis eq. 3.22:
// DT(x) = min_j |O_j − x| over the occupied voxels O_j).
//
// Method: Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled
// Functions", Theory of Computing 8 (2012). The squared EDT is separable:
// D(x,y,z) = min_x' [(x−x')² + min_y' [(y−y')² + min_z' [(z−z')² + f]]], so
// it is three 1D passes, each of which computes, for every sample q of a
// line, min_p (q−p)² + f(p) as the lower envelope of the parabolas rooted at
// the samples (their Algorithm 1), in O(n) per line.
//
// Exactness: every value is an integer squared distance in voxel units, so
// the passes run on uint32 with UINT32_MAX as "no occupied voxel yet". The
// paper locates the envelope's breakpoints s = num/den by floating-point
// division; we keep each breakpoint as the exact fraction of two int64 and
// compare fractions by cross-multiplication (|num| < 2^33, den < 2^17, so
// the products stay below 2^50). There is no rounding anywhere, so results
// are exact and do not depend on compiler flags or thread count, and no
// division is needed at all (a 64-bit division per sample was the single
// largest cost of the first version).
//
// Layout: x is the contiguous axis, so the x pass walks rows in place. The y
// and z passes gather kBlock neighbouring lines into a small contiguous
// buffer (one 64-byte cache line per grid row read), transform them there
// and scatter them back; reading lines one by one with stride nx·ny would
// touch a new cache line per sample.
//
// Threads: each pass splits its lines into contiguous ranges, one per
// thread; a line is always transformed whole by one thread with the same
// arithmetic, so the result does not depend on the split.
#include "afm/edt.h"

#include "common/internal.h"
#include "afm_support/parallel.h"
#include "scene/edt_impl.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <system_error>
#include <thread>
#include <vector>

namespace afm {
namespace edt {
namespace {

constexpr uint32_t kInf = std::numeric_limits<uint32_t>::max();

// Lines gathered together by the y and z passes: 16 uint32 = one cache line
// per grid row. Measured (one thread, 2-core Xeon): on a 512×512×160 grid,
// 16 takes 0.68 s against 0.96 s for 1 (strided, no gather), 0.76 s for 4
// and 0.80 s for 64; on grids that fit in cache (240×240×60) all are within
// 2%, the envelope arithmetic dominating.
constexpr size_t kBlock = 16;

// Below this many voxels per thread, starting a thread costs more than it
// saves; the result is the same either way.
constexpr size_t kMinVoxelsPerThread = size_t(1) << 15;

// The longest axis for which (n−1)² fits comfortably in the int64
// arithmetic of envelope_1d and in a uint32 result.
constexpr int kMaxAxis = 65536;

// One parabola of a lower envelope: apex v with value f, h = f + v² (the
// constant of its intersection formula), and its left breakpoint z as the
// fraction zn/zd. Kept together so that the envelope is one array: 10%
// faster than separate arrays on a 240×240×60 room-like grid.
struct Parabola {
    int64_t h, zn, zd;
    int32_t v;
    uint32_t f;
};

// Scratch of one worker: an envelope of one line (the apex values live in
// it, so the line can be overwritten in place) and the gathered block of
// lines.
struct Scratch {
    std::vector<Parabola> env;
    std::vector<uint32_t> block;

    explicit Scratch(size_t len) : env(len), block(kBlock * len) {}
};

// F&H Algorithm 1 on one contiguous line of n samples, in place: f[q] becomes
// min_p (q−p)² + f[p]. Samples equal to kInf carry no parabola; a line
// without any finite sample is left all kInf.
void envelope_1d(uint32_t *f, int n, Scratch &s) {
    Parabola *e = s.env.data();
    int k = -1; // index of the rightmost parabola of the envelope so far
    for (int q = 0; q < n; ++q) {
        const uint32_t fq = f[q];
        if (fq == kInf)
            continue;
        const int64_t hq = int64_t(fq) + int64_t(q) * q;
        int64_t num = 0, den = 1;
        while (k >= 0) {
            // The parabolas of e[k] and q meet at s = num / den, den > 0.
            num = hq - e[k].h;
            den = 2 * int64_t(q - e[k].v);
            // s <= z[k]: q is lower than e[k] everywhere e[k] was lowest, so
            // e[k] leaves the envelope. z[0] is −∞: k = 0 always stays.
            if (k > 0 && num * e[k].zd <= e[k].zn * den) {
                --k;
                continue;
            }
            break;
        }
        // q is lowest only right of s; from s >= n − 1 on, it never is on
        // the line. Skipping it also bounds every stored s by n − 1, which
        // keeps the products above far inside int64.
        if (k >= 0 && num >= int64_t(n - 1) * den)
            continue;
        ++k;
        e[k] = Parabola{hq, num, den, q, fq};
    }
    if (k < 0)
        return;
    // Parabola j is the lowest on (z[j], z[j+1]].
    int j = 0;
    for (int q = 0; q < n; ++q) {
        while (j < k && e[j + 1].zn < int64_t(q) * e[j + 1].zd)
            ++j;
        const int64_t d = q - e[j].v;
        f[q] = uint32_t(d * d + e[j].f); // <= the largest squared distance, < kInf
    }
}

// The x pass on a binary row: the distance to the nearest occupied voxel on
// the row is the smaller of the distances to the previous and the next one
// (two scans; the general envelope is not needed when f is 0 or ∞).
void row_x(const uint8_t *occ, uint32_t *out, int n) {
    int last = -1;
    for (int x = 0; x < n; ++x) {
        if (occ[x])
            last = x;
        out[x] = last < 0 ? kInf : uint32_t(x - last);
    }
    int next = -1;
    for (int x = n - 1; x >= 0; --x) {
        if (occ[x])
            next = x;
        uint32_t d = out[x];
        if (next >= 0 && uint32_t(next - x) < d)
            d = uint32_t(next - x);
        out[x] = d == kInf ? kInf : d * d; // d < kMaxAxis, so d² fits
    }
}

// The whole transform. g receives the squared distances of the x and y
// passes; sink(index, squared distance) stores the final value of each
// voxel, which lets the float entry point take the square root while the
// z pass still has the line in cache. With nz = 1 the z pass is only the
// sink; the caller may then skip it when g already is the output.
template <typename Sink>
void transform(const uint8_t *occ, int nx, int ny, int nz, int nthreads, uint32_t *g, bool run_sink_pass,
               const Sink &sink) {
    const size_t sx = size_t(nx), sy = size_t(ny), sz = size_t(nz);
    const size_t nxy = sx * sy, n = nxy * sz;

    int workers = nthreads > 0 ? nthreads : int(std::thread::hardware_concurrency());
    workers = std::max(1, std::min<int>(workers, int(std::min<size_t>(n / kMinVoxelsPerThread + 1, 1024))));

    // All scratch is allocated here, before any thread starts, so that
    // workers cannot fail and a bad_alloc leaves the output untouched.
    const size_t len = std::max(sy, sz);
    std::vector<Scratch> scratch;
    scratch.reserve(size_t(workers));
    for (int i = 0; i < workers; ++i)
        scratch.emplace_back(len);

    // Pass 1, along x: rows are contiguous.
    afm_support::parallel_for(sy * sz, workers, [&](size_t b, size_t e, int) {
        for (size_t r = b; r < e; ++r)
            row_x(occ + r * sx, g + r * sx, nx);
    });

    // Pass 2, along y, in blocks of kBlock neighbouring x columns of one
    // z slice.
    if (ny > 1) {
        const size_t bx = (sx + kBlock - 1) / kBlock;
        afm_support::parallel_for(bx * sz, workers, [&](size_t b, size_t e, int w) {
            Scratch &s = scratch[size_t(w)];
            uint32_t *blk = s.block.data();
            for (size_t u = b; u < e; ++u) {
                const size_t z = u / bx, x0 = (u % bx) * kBlock;
                const size_t cw = std::min(kBlock, sx - x0);
                uint32_t *base = g + x0 + nxy * z;
                for (size_t y = 0; y < sy; ++y) {
                    const uint32_t *row = base + sx * y;
                    for (size_t c = 0; c < cw; ++c)
                        blk[c * sy + y] = row[c];
                }
                for (size_t c = 0; c < cw; ++c)
                    envelope_1d(blk + c * sy, ny, s);
                for (size_t y = 0; y < sy; ++y) {
                    uint32_t *row = base + sx * y;
                    for (size_t c = 0; c < cw; ++c)
                        row[c] = blk[c * sy + y];
                }
            }
        });
    }

    // Pass 3, along z, in blocks of kBlock consecutive (x, y) positions.
    if (nz > 1 || run_sink_pass) {
        const size_t bp = (nxy + kBlock - 1) / kBlock;
        afm_support::parallel_for(bp, workers, [&](size_t b, size_t e, int w) {
            Scratch &s = scratch[size_t(w)];
            uint32_t *blk = s.block.data();
            for (size_t u = b; u < e; ++u) {
                const size_t p0 = u * kBlock;
                const size_t cw = std::min(kBlock, nxy - p0);
                for (size_t z = 0; z < sz; ++z) {
                    const uint32_t *row = g + p0 + nxy * z;
                    for (size_t c = 0; c < cw; ++c)
                        blk[c * sz + z] = row[c];
                }
                if (nz > 1)
                    for (size_t c = 0; c < cw; ++c)
                        envelope_1d(blk + c * sz, nz, s);
                for (size_t z = 0; z < sz; ++z) {
                    const size_t i0 = p0 + nxy * z;
                    for (size_t c = 0; c < cw; ++c)
                        sink(i0 + c, blk[c * sz + z]);
                }
            }
        });
    }
}

} // namespace

void check_shape(int nx, int ny, int nz) {
    if (nx <= 0 || ny <= 0 || nz <= 0)
        fail(AFM_EINVAL, "grid size %d x %d x %d: every size must be positive", nx, ny, nz);
    const size_t maxn = std::numeric_limits<size_t>::max();
    if (size_t(nx) > maxn / size_t(ny) || size_t(nx) * size_t(ny) > maxn / size_t(nz))
        fail(AFM_EINVAL, "grid size %d x %d x %d: the voxel count overflows", nx, ny, nz);
    if (nx > kMaxAxis || ny > kMaxAxis || nz > kMaxAxis)
        fail(AFM_ERANGE, "grid size %d x %d x %d: an axis exceeds %d voxels", nx, ny, nz, kMaxAxis);
    const uint64_t mx = uint64_t(nx - 1), my = uint64_t(ny - 1), mz = uint64_t(nz - 1);
    if (mx * mx + my * my + mz * mz >= uint64_t(kInf))
        fail(AFM_ERANGE, "grid size %d x %d x %d: squared distances would exceed 32 bits", nx, ny, nz);
}

void compute_sq(const uint8_t *occ, int nx, int ny, int nz, int nthreads, uint32_t *out) {
    check_shape(nx, ny, nz);
    transform(occ, nx, ny, nz, nthreads, out, false, [out](size_t i, uint32_t d) { out[i] = d; });
}

void compute(const uint8_t *occ, int nx, int ny, int nz, float voxel_size, int nthreads, float *out) {
    check_shape(nx, ny, nz);
    if (!std::isfinite(voxel_size) || !(voxel_size > 0.0f))
        fail(AFM_EINVAL, "voxel_size %g: must be finite and positive", double(voxel_size));
    // The largest possible distance must stay below the "none" marker.
    const double vs = voxel_size;
    const double diag = std::sqrt(double(nx - 1) * (nx - 1) + double(ny - 1) * (ny - 1) + double(nz - 1) * (nz - 1));
    if (diag * vs >= double(AFM_EDT_INFINITY))
        fail(AFM_EINVAL, "voxel_size %g: distances in a %d x %d x %d grid would reach AFM_EDT_INFINITY",
             double(voxel_size), nx, ny, nz);
    // Uninitialised: the x pass writes every element first.
    std::unique_ptr<uint32_t[]> g(new uint32_t[size_t(nx) * size_t(ny) * size_t(nz)]);
    transform(occ, nx, ny, nz, nthreads, g.get(), true, [out, vs](size_t i, uint32_t d) {
        out[i] = d == kInf ? AFM_EDT_INFINITY : float(std::sqrt(double(d)) * vs);
    });
}

} // namespace edt
} // namespace afm

extern "C" int afm_edt_compute(const uint8_t *occ, int nx, int ny, int nz, float voxel_size, int nthreads,
                               float *out) {
    return afm::guard([&] {
        if (occ == nullptr)
            afm::fail(AFM_EINVAL, "afm_edt_compute: occ is NULL");
        if (out == nullptr)
            afm::fail(AFM_EINVAL, "afm_edt_compute: out is NULL");
        afm::edt::compute(occ, nx, ny, nz, voxel_size, nthreads, out);
    });
}

extern "C" int afm_edt_compute_sq(const uint8_t *occ, int nx, int ny, int nz, int nthreads, uint32_t *out) {
    return afm::guard([&] {
        if (occ == nullptr)
            afm::fail(AFM_EINVAL, "afm_edt_compute_sq: occ is NULL");
        if (out == nullptr)
            afm::fail(AFM_EINVAL, "afm_edt_compute_sq: out is NULL");
        afm::edt::compute_sq(occ, nx, ny, nz, nthreads, out);
    });
}
