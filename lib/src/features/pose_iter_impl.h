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
    std::vector<double> theta;
    std::vector<afm::features::PoseKernel> kernels; // one per θ, torso at a voxel centre
    uint64_t count = 0;
    uint64_t cursor = 0;
};


#endif
