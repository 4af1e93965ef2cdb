// Poses with a joint in unseen space (unseen_poses.cpp).
#ifndef AFM_SRC_FEATURES_UNSEEN_POSES_H
#define AFM_SRC_FEATURES_UNSEEN_POSES_H

#include "afm/features.h"

#include <cstddef>
#include <cstdint>

struct afm_pose_iter;

namespace afm {
namespace features {

// Sets scores[i] = AFM_POSE_UNSEEN_SCORE for every pose i of it (pose-
// iterator order) with a joint in a voxel of it's scene that is unseen or
// outside the grid; with mask (per (x, y, θ), plane-major by θ, as the
// map's updates mark poses), only the marked ones. A scene without an
// unseen mask changes nothing. Returns how many were set.
size_t drop_unseen(const afm_pose_iter &it, float *scores, const uint8_t *mask = nullptr);

// False when pose `index` of it has a joint in unseen space or outside the
// grid (true for every pose of a scene without an unseen mask).
bool pose_seen(const afm_pose_iter &it, uint64_t index);

} // namespace features
} // namespace afm

#endif
