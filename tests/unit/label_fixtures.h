// Shared by the label and learner tests: a seated skeleton with round-number
// joints and oriented-rectangle regions, so that which poses a label accepts
// can be worked out by hand.
#ifndef AFM_TESTS_UNIT_LABEL_FIXTURES_H
#define AFM_TESTS_UNIT_LABEL_FIXTURES_H

#include "afm/labels.h"

#include <cstdio>
#include <cstring>
#include <memory>

namespace fixtures {

struct LabelsDeleter {
    void operator()(afm_labels_t *l) const { afm_labels_destroy(l); }
};
using Labels = std::unique_ptr<afm_labels_t, LabelsDeleter>;

// The axis-aligned region [x0, x1] × [y0, y1] × [z0, z1].
inline afm_region_t rect(double x0, double y0, double x1, double y1, double z0, double z1) {
    return afm_region_t{(x0 + x1) / 2, (y0 + y1) / 2, x1 - x0, y1 - y0, 0.0, z0, z1};
}

// A seated skeleton "sitting-test": hips 0.2 m below the torso and 0.1 m to
// each side, knees 0.3 m forward, feet 0.4 m forward and 0.55 m down, hands
// 0.3 m forward at torso height; torso 0.65 m above the floor.
inline afm_skeleton_t seated() {
    afm_skeleton_t sk;
    std::memset(&sk, 0, sizeof sk);
    std::snprintf(sk.name, sizeof sk.name, "sitting-test");
    sk.torso_height = 0.65f;
    const float j[AFM_JOINT_COUNT][3] = {
        {0, 0, 0.5f},          {0, 0, 0.3f},          {0, 0, 0},          {0, 0.2f, 0.25f},     {0.1f, 0.25f, 0.05f},
        {0, -0.2f, 0.25f},     {0.1f, -0.25f, 0.05f}, {0, 0.1f, -0.2f},   {0.3f, 0.1f, -0.1f},  {0, -0.1f, -0.2f},
        {0.3f, -0.1f, -0.1f},  {0.3f, 0.2f, 0},       {0.3f, -0.2f, 0},   {0.4f, 0.1f, -0.55f}, {0.4f, -0.1f, -0.55f}};
    std::memcpy(sk.joints, j, sizeof j);
    return sk;
}

} // namespace fixtures

#endif
