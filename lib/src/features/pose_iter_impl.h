// The pose iterator's internal representation, shared with the scorer that
// evaluates every pose of an iterator at once (score/).
#ifndef AFM_SRC_FEATURES_POSE_ITER_IMPL_H
#define AFM_SRC_FEATURES_POSE_ITER_IMPL_H

#include "features/pose_kernel.h"

#include <cstdint>
#include <vector>

struct afm_pose_iter {
    const afm_scene *scene;
    afm_skeleton_t skeleton;
    afm_feature_layout_t layout;
    int dims[4];  // NX, NY, NZ, NT
    int first[3]; // scene voxel of pose 0
    std::vector<int> z_cells; // scene voxel z of each torso level (dims[2] of them, ascending; z_cells[0] = first[2])
    std::vector<double> theta;
    std::vector<afm::features::PoseKernel> kernels; // one per θ, torso at a voxel centre
    // The grid the kernels' index steps are for (the scene may be gone when
    // another iterator reuses them).
    double kernel_resolution = 0;
    int kernel_nx = 0, kernel_ny = 0;
    uint64_t count = 0;
    uint64_t cursor = 0;
};

namespace afm {
namespace features {

// afm_pose_iter_create, throwing afm::Error. With reuse (may be NULL): an
// iterator of the same skeleton, layout and headings on a grid of the same
// size and resolution, whose kernels are copied instead of recomputed (they
// depend on nothing else); any other reuse is ignored.
afm_pose_iter *create_iter(const afm_scene_t *scene, const afm_skeleton_t *skeleton,
                           const afm_feature_layout_t *layout, const afm_pose_grid_t *grid,
                           const afm_pose_iter *reuse);

} // namespace features
} // namespace afm

#endif
