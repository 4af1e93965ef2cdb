// Surface normals per voxel (thesis §3.2.7.3: "surface normal values of
// points in each grid cell are averaged").
//
// A cloud without normals gets one per fine cell from a local PCA over the
// points of its 3×3×3 fine neighbourhood (a window of 1.5 voxels): the
// eigenvector of the smallest eigenvalue of their covariance. PCA leaves the
// sign open; it is fixed towards the sensor when the cloud has an origin,
// otherwise towards the side of the surface with more free space, which is
// the side a camera walking through the room saw it from.
#include "scene/scene_impl.h"

#include "common/internal.h"
#include "afm_support/parallel.h"
#include "io/cloud_impl.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstring>
#include <unordered_map>

namespace afm {
namespace scene {
namespace {

// Points a fine cell needs in its neighbourhood for a trustworthy plane.
constexpr uint32_t kMinPcaPoints = 5;
// How far the free-space vote looks along each side of a surface, metres.
constexpr double kVoteReach = 0.5;

Eigen::Vector3d pca_normal(const FineCell *const *nb, int count) {
    double n = 0, s[3] = {0, 0, 0}, q[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < count; ++i) {
        n += nb[i]->count;
        for (int a = 0; a < 3; ++a)
            s[a] += nb[i]->sum[a];
        for (int a = 0; a < 6; ++a)
            q[a] += nb[i]->sum_sq[a];
    }
    if (n < kMinPcaPoints)
        return Eigen::Vector3d::Zero();
    Eigen::Vector3d mu(s[0] / n, s[1] / n, s[2] / n);
    Eigen::Matrix3d c;
    c << q[0] / n, q[1] / n, q[2] / n, //
        q[1] / n, q[3] / n, q[4] / n,  //
        q[2] / n, q[4] / n, q[5] / n;
    c -= mu * mu.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(c);
    Eigen::Vector3d v = es.eigenvectors().col(0); // eigenvalues ascending
    if (!v.allFinite() || v.norm() < 0.5)
        return Eigen::Vector3d::Zero();
    return v.normalized();
}

// Free voxels met walking from c along dir, one voxel at a time up to
// kVoteReach, stopping at an occupied voxel or on leaving the points' bounds
// sideways or downwards: nothing was observed beyond the walls or under the
// floor. Above the highest point counts as free: cameras look down on tables
// and seats, and scans often miss the ceiling.
int free_run(const afm_scene &s, const Eigen::Vector3d &c, const Eigen::Vector3d &dir) {
    const double res = s.info.resolution;
    const int steps = static_cast<int>(std::ceil(kVoteReach / res));
    int run = 0;
    for (int k = 1; k <= steps; ++k) {
        Eigen::Vector3d q = c + dir * (k * res);
        for (int a = 0; a < 2; ++a)
            if (q[a] < s.info.bounds_min[a] - res / 2 || q[a] > s.info.bounds_max[a] + res / 2)
                return run;
        if (q[2] < s.info.bounds_min[2] - res / 2)
            return run;
        int i = s.cell_of(q[0], 0), j = s.cell_of(q[1], 1), l = s.cell_of(q[2], 2);
        if (!s.inside(i, j, l) || s.occupancy[s.index(i, j, l)])
            return run;
        ++run;
    }
    return run;
}

// Returns +1 to keep n, -1 to flip it, choosing the freer side.
int free_space_sign(const afm_scene &s, const Eigen::Vector3d &c, const Eigen::Vector3d &n) {
    int fwd = free_run(s, c, n), back = free_run(s, c, -n);
    if (fwd != back)
        return fwd > back ? 1 : -1;
    if (std::abs(n.z()) >= 0.5)
        return n.z() >= 0 ? 1 : -1;
    Eigen::Vector3d mid((s.info.bounds_min[0] + s.info.bounds_max[0]) / 2,
                        (s.info.bounds_min[1] + s.info.bounds_max[1]) / 2, c.z());
    return n.dot(mid - c) >= 0 ? 1 : -1;
}

// Each fine cell's slot in cells by its fine-grid key: a dense table where
// the fine grid is small enough (a room's is a few million cells), which
// makes the 27 lookups per cell of the PCA a load each; a hash map beyond.
class CellIndex {
  public:
    CellIndex(const std::vector<FineCell> &cells, const FineGrid &g) {
        const uint64_t n = static_cast<uint64_t>(g.n[0]) * static_cast<uint64_t>(g.n[1]) * static_cast<uint64_t>(g.n[2]);
        if (n <= kMaxDense) {
            dense_.assign(static_cast<size_t>(n), 0);
            for (size_t i = 0; i < cells.size(); ++i)
                dense_[static_cast<size_t>(cells[i].key)] = static_cast<uint32_t>(i + 1);
        } else {
            sparse_.reserve(cells.size() * 2);
            for (size_t i = 0; i < cells.size(); ++i)
                sparse_.emplace(cells[i].key, static_cast<uint32_t>(i + 1));
        }
    }
    // The slot + 1 of the cell with this key, 0 if none.
    uint32_t find(uint64_t key) const {
        if (!dense_.empty())
            return dense_[static_cast<size_t>(key)];
        auto it = sparse_.find(key);
        return it == sparse_.end() ? 0 : it->second;
    }

  private:
    static constexpr uint64_t kMaxDense = uint64_t{1} << 26; // 256 MB of table at most
    std::vector<uint32_t> dense_;
    std::unordered_map<uint64_t, uint32_t> sparse_;
};

bool same_moments(const FineCell &a, const FineCell &b) {
    return a.count == b.count && std::memcmp(a.sum, b.sum, sizeof a.sum) == 0 &&
           std::memcmp(a.sum_sq, b.sum_sq, sizeof a.sum_sq) == 0;
}

// For each cell, the slot + 1 in prev.cells of a PCA that can be taken as
// it is (0: compute it): the cell's own moments and those of every fine
// cell of its 3×3×3 neighbourhood are unchanged since prev, none appeared
// and none went. Empty when prev is of another grid, or the grid too large
// for a dense table of changes.
std::vector<uint32_t> reusable_pcas(const std::vector<FineCell> &cells, const FineGrid &g, const PcaMemo &prev) {
    const uint64_t n = static_cast<uint64_t>(g.n[0]) * static_cast<uint64_t>(g.n[1]) * static_cast<uint64_t>(g.n[2]);
    if (!(prev.grid == g) || prev.pca.size() != 3 * prev.cells.size() || n > (uint64_t{1} << 26))
        return {};
    std::vector<uint8_t> near_change(static_cast<size_t>(n), 0); // within one fine cell of a change
    const auto changed = [&](uint64_t key) {
        int ijk[3];
        g.unkey(key, ijk);
        for (int k = std::max(0, ijk[2] - 1); k <= std::min(g.n[2] - 1, ijk[2] + 1); ++k)
            for (int j = std::max(0, ijk[1] - 1); j <= std::min(g.n[1] - 1, ijk[1] + 1); ++j)
                for (int i = std::max(0, ijk[0] - 1); i <= std::min(g.n[0] - 1, ijk[0] + 1); ++i)
                    near_change[static_cast<size_t>(g.key(i, j, k))] = 1;
    };
    std::vector<uint32_t> from(cells.size(), 0);
    // Both lists are sorted by key: one merge finds what appeared, went or changed.
    size_t a = 0, b = 0;
    while (a < cells.size() || b < prev.cells.size()) {
        if (b == prev.cells.size() || (a < cells.size() && cells[a].key < prev.cells[b].key)) {
            changed(cells[a++].key);
        } else if (a == cells.size() || prev.cells[b].key < cells[a].key) {
            changed(prev.cells[b++].key);
        } else {
            if (same_moments(cells[a], prev.cells[b]))
                from[a] = static_cast<uint32_t>(b + 1);
            else
                changed(cells[a].key);
            ++a, ++b;
        }
    }
    for (size_t i = 0; i < cells.size(); ++i)
        if (near_change[static_cast<size_t>(cells[i].key)])
            from[i] = 0;
    return from;
}

} // namespace

void compute_normals(const afm_cloud &cloud, std::vector<FineCell> &cells, afm_scene &s, int nthreads,
                     const PcaMemo *prev, PcaMemo *next) {
    const FineGrid g = fine_grid_of(s);
    const bool given = !cloud.normals.empty();
    const Eigen::Vector3d origin(cloud.origin[0], cloud.origin[1], cloud.origin[2]);
    const int workers = afm_support::thread_count(nthreads);

    if (!given) {
        const CellIndex slot(cells, g);
        std::vector<Eigen::Vector3d> pca(cells.size());
        const std::vector<uint32_t> from = next && prev ? reusable_pcas(cells, g, *prev) : std::vector<uint32_t>();
        // Every cell's PCA reads its neighbours' moments only: any split
        // over threads gives the same bits.
        afm_support::parallel_for(cells.size(), workers, [&](size_t b, size_t e, int) {
            for (size_t i = b; i < e; ++i) {
                if (!from.empty() && from[i]) {
                    const double *v = &prev->pca[3 * (from[i] - 1)];
                    pca[i] = Eigen::Vector3d(v[0], v[1], v[2]);
                    continue;
                }
                int ijk[3];
                g.unkey(cells[i].key, ijk);
                const FineCell *nb[27];
                int m = 0;
                for (int dk = -1; dk <= 1; ++dk)
                    for (int dj = -1; dj <= 1; ++dj)
                        for (int di = -1; di <= 1; ++di) {
                            int a = ijk[0] + di, bb = ijk[1] + dj, c = ijk[2] + dk;
                            if (a < 0 || bb < 0 || c < 0 || a >= g.n[0] || bb >= g.n[1] || c >= g.n[2])
                                continue;
                            if (const uint32_t k = slot.find(g.key(a, bb, c)))
                                nb[m++] = &cells[k - 1];
                        }
                pca[i] = pca_normal(nb, m);
            }
        });
        if (next) {
            next->grid = g;
            next->pca.resize(3 * cells.size());
            for (size_t i = 0; i < cells.size(); ++i)
                for (int a = 0; a < 3; ++a)
                    next->pca[3 * i + a] = pca[i][a];
            next->reused = static_cast<size_t>(std::count_if(from.begin(), from.end(), [](uint32_t f) { return f != 0; }));
            next->computed = cells.size() - next->reused;
        }
        // Orient only after every PCA is done: the vote reads occupancy only.
        afm_support::parallel_for(cells.size(), workers, [&](size_t b, size_t e, int) {
            for (size_t i = b; i < e; ++i) {
                Eigen::Vector3d n = pca[i];
                FineCell &c = cells[i];
                if (n.squaredNorm() > 0) {
                    Eigen::Vector3d centroid(c.sum[0] / c.count, c.sum[1] / c.count, c.sum[2] / c.count);
                    int sign = cloud.has_origin ? (n.dot(origin - centroid) >= 0 ? 1 : -1)
                                                : free_space_sign(s, centroid, n);
                    n *= sign * static_cast<double>(c.count);
                }
                for (int a = 0; a < 3; ++a)
                    c.nsum[a] = n[a];
            }
        });
    } else if (cloud.has_origin) {
        for (FineCell &c : cells) {
            Eigen::Vector3d centroid(c.sum[0] / c.count, c.sum[1] / c.count, c.sum[2] / c.count);
            Eigen::Vector3d n(c.nsum[0], c.nsum[1], c.nsum[2]);
            if (n.dot(origin - centroid) < 0)
                for (int a = 0; a < 3; ++a)
                    c.nsum[a] = -c.nsum[a];
        }
    }

    // Voxel normal = point-weighted mean of its fine cells' normals, summed
    // in cell order. The sums are kept per voxel that has a cell (a slot
    // each), not per voxel of the grid: most of a room is air.
    const size_t nvox = s.occupancy.size();
    s.normals.assign(3 * nvox, 0.0f);
    std::vector<uint32_t> slot(nvox, 0); // 1 + the voxel's slot in sums, 0: no cell
    struct Sum {
        size_t voxel;
        double n[3];
        uint64_t count;
    };
    std::vector<Sum> sums;
    for (const FineCell &c : cells) {
        int ijk[3];
        g.unkey(c.key, ijk);
        const size_t v = s.index(ijk[0] / 2, ijk[1] / 2, ijk[2] / 2);
        if (!slot[v]) {
            sums.push_back(Sum{v, {0, 0, 0}, 0});
            slot[v] = static_cast<uint32_t>(sums.size());
        }
        Sum &sum = sums[slot[v] - 1];
        for (int a = 0; a < 3; ++a)
            sum.n[a] += c.nsum[a];
        sum.count += c.count;
    }
    for (const Sum &sum : sums)
        if (s.occupancy[sum.voxel] && sum.count > 0)
            for (int a = 0; a < 3; ++a)
                s.normals[3 * sum.voxel + a] = static_cast<float>(sum.n[a] / static_cast<double>(sum.count));
}

} // namespace scene
} // namespace afm
