// The affordance map's internal representation, shared by inference
// (map_infer.cpp), the reductions (map_reduce.cpp), the 3D check
// (map_collide.cpp) and the files (map_io.cpp).
#ifndef AFM_SRC_MAP_MAP_IMPL_H
#define AFM_SRC_MAP_MAP_IMPL_H

#include "afm/features.h"
#include "afm/map.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

struct afm_scene;

namespace afm {
namespace features {
struct PoseKernel;
}
namespace map {

struct IterDeleter {
    void operator()(afm_pose_iter_t *it) const { afm_pose_iter_destroy(it); }
};
using IterPtr = std::unique_ptr<afm_pose_iter_t, IterDeleter>;

// One affordance of the map.
struct Layer {
    afm_model_affordance_t model{}; // model.weights points into weights
    std::vector<float> weights;
    IterPtr it;                     // every pose of the map's region, on the scene it was built from
    int dims[4] = {0, 0, 0, 0};     // the iterator's NX, NY, NZ, NT
    int first[3] = {0, 0, 0};       // its scene voxel of pose 0
    std::vector<int> z_cells;       // its torso levels (scene voxel z), best_z's values index them
    std::vector<float> volume;      // NX·NY·NT: max over z
    std::vector<uint8_t> best_z;    // NX·NY·NT: the z level that won
    std::array<std::vector<float>, AFM_MAP_LAYER_COUNT> layers; // NX·NY each
    std::vector<afm_map_skeleton_t> positives, skeletons;
    double reach = 0;               // metres from the torso to the farthest voxel its features read
};

} // namespace map
} // namespace afm

struct afm_map {
    afm_map_params_t params{};
    afm_scene_info_t scene{};       // the geometry the map was built on
    bool whole = false;             // inferred over the whole scene (no region): its region is the scene's extent
    std::vector<afm::map::Layer> layers;
};

namespace afm {
namespace map {

// Reduces the scores of every pose of an iterator (scores in pose order)
// over z into the layer's volume, for the iterator's x, y block whose
// first voxel is first (inside the layer's), and refreshes the layer's four
// (x, y) layers there. With a mask (as score::Job's), only the (x, y, θ)
// marked, and the (x, y) layers of the cells with one.
void reduce(Layer &L, const afm_pose_iter_t *it, const std::vector<float> &scores, const afm_scene_info_t &g,
            const uint8_t *mask = nullptr);

// What differs between two scenes of one grid, as the features read it.
struct SceneChanges {
    std::vector<std::array<int, 4>> normal_columns; // x, y, and the lowest and highest z of the normals that differ there
    std::vector<std::array<int, 3>> voxels;          // x, y, z of each voxel whose distance or occupancy differs
};
SceneChanges scene_changes(const afm_scene &a, const afm_scene &b);

// Marks in mask (NT·NY·NX bytes, (t·NY + iy)·NX + ix) every (ix, iy, t) of
// iterator it, on the new scene, some torso level of which reads a voxel
// of the changes: each joint's voxel, and each cube cell's (x, y) column
// over the z span the levels read there. Where the offsets differ from
// scored_with (the kernels the old scores came from), and for poses whose
// kernels leave the grid (they read clamped voxels), everything is marked.
// A superset of the poses whose features differ; returns how many it marks.
// nthreads (<= 0: every core) changes no mark.
size_t mark_changed_poses(const afm_pose_iter &it, const std::vector<features::PoseKernel> &scored_with,
                          const SceneChanges &c, std::vector<uint8_t> &mask, int nthreads);

// A rectangle of scene (x, y) columns, bounds inclusive.
struct ColumnRect {
    int x0, y0, x1, y1;
};

// Disjoint rectangles of tile × tile columns (clipped to the nx × ny grid)
// that cover every column within `reach` columns (Chebyshev distance) of a
// column marked in mask (nx·ny bytes, row-major).
std::vector<ColumnRect> dirty_rects(const uint8_t *mask, int nx, int ny, int reach, int tile);

// Rebuilds the positives and the skeleton map from the volume.
void extract(Layer &L, const afm_map_params_t &p, const afm_scene_info_t &g);

// Sets the collides flag of each skeleton (and drops colliding ones when
// p.drop_collisions). Throws Error.
void check_collisions(Layer &L, const afm_map_params_t &p, const afm_scene_t *scene);

} // namespace map
} // namespace afm

#endif
