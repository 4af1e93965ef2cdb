// Shared by the learner tests (test_learners_linear.cpp, test_ssvm.cpp,
// test_learn_api.cpp): small rooms with one seat each, labelled for the
// seated skeleton of label_fixtures.h on a coarse pose grid (8 headings),
// so that every learner trains in well under a second.
#ifndef AFM_TESTS_UNIT_LEARN_FIXTURES_H
#define AFM_TESTS_UNIT_LEARN_FIXTURES_H

#include "afm/features.h"
#include "afm/labels.h"

#include "label_fixtures.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <vector>

namespace fixtures {

// A 3 m × 2 m floor with a seat box shifted by (dx, dy) from [0.82, 1.18]²
// (coordinates off voxel boundaries) and a second, taller box — a table one
// cannot sit on — elsewhere, so that negatives near furniture exist too.
inline std::vector<float> seat_scene(double dx, double dy) {
    std::vector<float> xyz;
    const double f_lo[2] = {0.02, 0.02}, f_hi[2] = {2.98, 1.98};
    add_plane(xyz, 2, 0.02, f_lo, f_hi, 0.04);
    add_box(xyz, 0.82 + dx, 0.82 + dy, 0.02, 1.18 + dx, 1.18 + dy, 0.42, 0.04);
    const double tx = dx > 0.4 ? 0.12 : 2.32;
    add_box(xyz, tx, 0.22, 0.02, tx + 0.56, 0.58, 0.74, 0.04);
    return xyz;
}

inline afm_pose_grid_t seat_grid() {
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    g.theta_steps = 8;
    g.z_levels = 1;
    g.seat_levels = 0; // the band alone: the 0.74 m table would be a raised seat (afm_scene_seats)
    return g;
}

// Seat scenes with their labels, clouds and labels kept alive for the sets
// that borrow them.
struct SeatRooms {
    afm_skeleton_t sk = seated();
    afm_pose_grid_t g = seat_grid();
    std::vector<Cloud> clouds;
    std::vector<Scene> scenes;
    std::vector<Labels> labels;

    void add(double dx, double dy) {
        clouds.push_back(make_cloud(seat_scene(dx, dy)));
        scenes.push_back(make_scene(clouds.back().get()));
        afm_region_label_t l;
        std::memset(&l, 0, sizeof l);
        std::snprintf(l.affordance, sizeof l.affordance, "sitting-test");
        l.hips = rect(0.8 + dx, 0.8 + dy, 1.2 + dx, 1.2 + dy, 0.40, 0.62);
        l.feet = rect(1.2 + dx, 0.7 + dy, 1.9 + dx, 1.3 + dy, -0.03, 0.27);
        labels.emplace_back(afm_labels_create());
        EXPECT_EQ(afm_labels_add_region(labels.back().get(), &l), AFM_OK);
        EXPECT_EQ(afm_labels_expand(labels.back().get(), scenes.back().get(), &sk, 1, &g), AFM_OK)
            << afm_error_detail();
    }
    // Three training scenes and one validation scene, seats in different places.
    void add_four() {
        add(0.0, 0.0);
        add(0.6, -0.3);
        add(0.9, 0.3);
        add(0.3, 0.6);
    }
};

} // namespace fixtures

#endif
