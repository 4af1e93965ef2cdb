// The training set behind afm_trainset_t (afm/learn.h): a Dataset of one
// affordance on the set's pose grid (train_api.cpp makes them; fit.h and
// classifier_api.cpp train and evaluate on them).
#ifndef AFM_SRC_LEARN_TRAINSET_IMPL_H
#define AFM_SRC_LEARN_TRAINSET_IMPL_H

#include "afm/learn.h"
#include "learn/dataset.h"

struct afm_trainset {
    afm_trainset(const afm_skeleton_t &sk, const afm_pose_grid_t &g) : grid(g), data(sk, &grid, nullptr) {}
    afm_pose_grid_t grid;
    afm::learn::Dataset data;
};

#endif
