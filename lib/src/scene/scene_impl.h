// The scene's internal representation and the steps that build it.
#ifndef AFM_SRC_SCENE_SCENE_IMPL_H
#define AFM_SRC_SCENE_SCENE_IMPL_H

#include "afm/scene.h"

#include <cmath>
#include <cstdint>
#include <vector>

struct afm_scene {
    afm_scene_info_t info{};
    std::vector<uint8_t> occupancy; // nx·ny·nz
    std::vector<float> normals;     // 3·nx·ny·nz, map frame
    std::vector<float> distance;    // nx·ny·nz, metres
    // The mean point of each fine cell (half a voxel a side) in occupied
    // voxels, x y z: the surface at twice the voxel resolution, for the
    // skeleton map's 3D check, where a whole voxel is too coarse a body.
    std::vector<float> surface;
    std::vector<afm_seat_t> seats; // raised seats (seats.cpp), found once per scene
    std::vector<uint8_t> unseen;   // nx·ny·nz, 1: never seen (unseen.cpp); empty: all seen

    size_t index(int ix, int iy, int iz) const {
        return static_cast<size_t>(ix) +
               static_cast<size_t>(info.nx) * (static_cast<size_t>(iy) + static_cast<size_t>(info.ny) * iz);
    }
    bool inside(int ix, int iy, int iz) const {
        return ix >= 0 && iy >= 0 && iz >= 0 && ix < info.nx && iy < info.ny && iz < info.nz;
    }
    // The voxel containing coordinate v along axis a (not clamped).
    int cell_of(double v, int a) const {
        return static_cast<int>(std::floor((v - info.origin[a]) / info.resolution));
    }
    double centre(int i, int a) const { return info.origin[a] + (i + 0.5) * info.resolution; }
};

namespace afm {
namespace scene {

// One occupied 'fine cell' (half a voxel per side): the moments of its
// points, from which local PCA normals are computed (normals.cpp).
struct FineCell {
    uint64_t key;       // linear index in the fine grid
    uint32_t count;
    double sum[3];      // Σ p
    double sum_sq[6];   // Σ p pᵀ: xx xy xz yy yz zz
    double nsum[3];     // Σ of its points' oriented normals (zero if undetermined)
};

// Sizes the grid from the points' bounds (voxelize.cpp); fills info.
void size_grid(const afm_cloud &cloud, const afm_scene_params_t &p, afm_scene &s);

// Builds the fine cells of the cloud, sorted by key; when the cloud has
// normals, nsum holds their sums (voxelize.cpp).
std::vector<FineCell> build_fine_cells(const afm_cloud &cloud, const afm_scene &s);

// Fills occupancy from the fine cells' point counts (voxelize.cpp).
void fill_occupancy(const std::vector<FineCell> &cells, int min_points, afm_scene &s);

// Fills s.surface with the mean point of every fine cell inside an occupied
// voxel (voxelize.cpp).
void keep_surface(const std::vector<FineCell> &cells, afm_scene &s);

// Fine-grid geometry shared by the steps below.
struct FineGrid {
    int n[3];
    double origin[3];
    double res;
    uint64_t key(int i, int j, int k) const {
        return static_cast<uint64_t>(i) + static_cast<uint64_t>(n[0]) * (static_cast<uint64_t>(j) + static_cast<uint64_t>(n[1]) * k);
    }
    void unkey(uint64_t key, int ijk[3]) const {
        ijk[0] = static_cast<int>(key % n[0]);
        key /= n[0];
        ijk[1] = static_cast<int>(key % n[1]);
        ijk[2] = static_cast<int>(key / n[1]);
    }
    bool operator==(const FineGrid &o) const {
        return n[0] == o.n[0] && n[1] == o.n[1] && n[2] == o.n[2] && origin[0] == o.origin[0] &&
               origin[1] == o.origin[1] && origin[2] == o.origin[2] && res == o.res;
    }
};
FineGrid fine_grid_of(const afm_scene &s);

// The PCA normals of one scene's fine cells (before orientation), kept by
// SceneBuilder so that the next scene of a slowly changing cloud computes
// only those whose 3×3×3 neighbourhood changed: a PCA reads nothing else.
struct PcaMemo {
    FineGrid grid{};               // the fine grid of cells; n all 0 while empty
    std::vector<FineCell> cells;   // sorted by key; their moments are what the PCAs read
    std::vector<double> pca;       // 3 per cell
    size_t computed = 0, reused = 0; // by the build that filled it
};

// Without cloud normals: a local PCA normal per fine cell, oriented
// (normals.cpp). Either way, orients towards the sensor when the cloud has
// one, then stores the point-weighted mean per voxel in s.normals. nthreads
// (<= 0: every core) changes no bit. With next (clouds without normals
// only), next->grid, pca and counts receive this build's PCAs, and those of
// prev (if not NULL) are taken where nothing they read has changed: the
// same bits as computing them. The caller moves the cells into next->cells.
void compute_normals(const afm_cloud &cloud, std::vector<FineCell> &cells, afm_scene &s, int nthreads,
                     const PcaMemo *prev = nullptr, PcaMemo *next = nullptr);

// afm_scene_create's pipeline; with memo, as compute_normals, and memo
// takes this build's cells. memo is left as it was if this throws.
afm_scene *create_scene(const afm_cloud &cloud, const afm_scene_params_t &p, PcaMemo *memo);

// The raised seats of a built scene (occupancy, normals, floor), as
// afm_scene_seats documents them (seats.cpp).
std::vector<afm_seat_t> find_seats(const afm_scene &s);

// s.unseen for a cloud with a sensor origin: every voxel is unseen but
// those holding a point and those a ray from the origin to a point
// crosses (unseen.cpp). Needs s.occupancy.
void mark_unseen(const afm_cloud &cloud, afm_scene &s);

// Whether voxel v of s is unseen (false for a scene without the mask).
inline bool unseen_at(const afm_scene &s, size_t v) { return !s.unseen.empty() && s.unseen[v]; }

// Estimates the floor height from upward-facing fine cells or voxels
// (floor.cpp).
double estimate_floor(const afm_cloud &cloud, const std::vector<FineCell> &cells, const afm_scene &s,
                      double min_share);

} // namespace scene
} // namespace afm

#endif
