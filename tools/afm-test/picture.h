// afm-test --pictures: one affordance on one room as a picture — where the
// model scores high, where the ground truth is, and which of it was found.
#ifndef AFM_TOOLS_TEST_PICTURE_H
#define AFM_TOOLS_TEST_PICTURE_H

#include "afm/afm.h"

#include <cstdint>
#include <string>

namespace afm_test {

// What one room and affordance gave, per pose of the iterator's grid
// (pose-iterator order): the model's score and the ground truth.
struct Scored {
    const afm_scene_t *scene;
    const afm_pose_iter_t *it;
    const float *scores;
    const uint8_t *positive;
    float threshold;
    double tolerance; // radians: a ground-truth cell is found by a prediction this near in heading
};

// Writes path (PNG, atomically): the best score over z and θ of each cell as
// a heat map from threshold − 6 up (what the model nearly predicted shows
// too), each predicted cell (its best score ≥ threshold) outlined, and each
// ground-truth cell as a skeleton marker at its best-scoring positive
// heading, filled when a prediction found it. Throws std::runtime_error
// naming the library's error on failure.
void write_picture(const std::string &path, const std::string &title, const char *affordance, const Scored &s);

} // namespace afm_test

#endif
