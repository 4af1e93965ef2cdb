// The voxel offsets of a skeleton's joints and normal-cube cells at one yaw:
// the single definition of which voxel each feature reads (features.h), used
// by the one-pose path and the iterator alike so that both agree bit for bit.
#ifndef AFM_SRC_FEATURES_POSE_KERNEL_H
#define AFM_SRC_FEATURES_POSE_KERNEL_H

#include "afm/features.h"
#include "scene/scene_impl.h"

#include <array>
#include <vector>

namespace afm {
namespace features {

struct PoseKernel {
    float cos_t, sin_t;                      // of θ, for rotating normals into the skeleton frame
    std::vector<std::array<int, 3>> joints;  // voxel offsets from the torso voxel, J of them
    std::vector<std::array<int, 3>> cells;   // C³ of them, in layout order
    // The same offsets as linear index steps on the scene's grid, and their
    // bounding box: a torso whose box lies inside the grid needs no
    // clamping, which is most of them and twice as fast.
    std::vector<long> joint_steps, cell_steps;
    int lo[3], hi[3];
};

// Offsets for yaw theta and torso offset delta (metres) from its voxel's
// centre, on the voxels of scene s.
PoseKernel make_kernel(const afm_skeleton_t &sk, const afm_feature_layout_t &l, double theta,
                       const double delta[3], const afm_scene &s);

// Writes the features of the pose whose torso is in voxel t into out.
void gather(const afm_scene &s, const int t[3], const PoseKernel &k, const afm_feature_layout_t &l, float *out);

// Throws AFM_EMISMATCH unless l is a layout this library computes.
void check_layout(const afm_feature_layout_t &l);

} // namespace features
} // namespace afm

#endif
