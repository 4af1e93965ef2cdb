// afm_map_update_scene: the poses it marks for rescoring against a brute
// force that compares every pose's feature vectors on both scenes, and the
// updated map against a fresh inference, bit for bit.
#include "afm/map.h"

#include "features/pose_iter_impl.h"
#include "map/map_impl.h"
#include "map_fixtures.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

using namespace map_fixtures;

namespace {

struct IterDeleter {
    void operator()(afm_pose_iter_t *it) const { afm_pose_iter_destroy(it); }
};
using Iter = std::unique_ptr<afm_pose_iter_t, IterDeleter>;

Iter iter_of(const afm_scene_t *scene, int skeleton) {
    afm_skeleton_t sk;
    EXPECT_EQ(afm_skeleton_builtin(skeleton, &sk), AFM_OK);
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    g.theta_steps = kThetaSteps;
    g.z_levels = 1;
    Iter it(afm_pose_iter_create(scene, &sk, nullptr, &g));
    EXPECT_NE(it, nullptr) << afm_error_detail();
    return it;
}

// A scene before and after a change, on one grid.
struct TwoScenes {
    fixtures::Cloud c0, c1;
    fixtures::Scene s0, s1;
    TwoScenes(const std::vector<float> &before, const std::vector<float> &after, double margin) {
        c0 = fixtures::make_cloud(before);
        c1 = fixtures::make_cloud(after);
        s0 = fixtures::make_scene(c0.get(), 0.1, margin);
        s1 = fixtures::make_scene(c1.get(), 0.1, margin);
    }
};

// The small room, and the same with two boxes in opposite corners.
TwoScenes corner_boxes(double margin = 1.0) {
    std::vector<float> before = fixtures::small_room(), after = before;
    fixtures::add_box(after, 0.32, 0.32, 0.02, 0.58, 0.58, 0.46, 0.02);
    fixtures::add_box(after, 3.02, 2.42, 0.02, 3.28, 2.68, 0.46, 0.02);
    return TwoScenes(before, after, margin);
}

// A floor without walls, a table and a tall pole (so that kernels stay on
// the grid in z), and then a box at the floor's edge. With a margin
// narrower than the skeletons' reach, poses near that edge read clamped
// voxels on the grid's border, whose distances the box changes: no offset
// from the box reaches those poses, the border rule does.
TwoScenes box_at_open_edge() {
    std::vector<float> before;
    const double f_lo[2] = {0.02, 0.02}, f_hi[2] = {3.98, 2.98};
    fixtures::add_plane(before, 2, 0.02, f_lo, f_hi, 0.02);
    fixtures::add_box(before, 1.22, 1.12, 0.02, 2.78, 1.88, 0.76, 0.02);
    fixtures::add_box(before, 3.42, 2.42, 0.02, 3.58, 2.58, 2.46, 0.02);
    std::vector<float> after = before;
    fixtures::add_box(after, 0.02, 0.82, 0.02, 0.18, 1.38, 0.56, 0.02);
    return TwoScenes(before, after, 0.1);
}

// The stool room, and the same with a box in a corner: the seated
// skeletons' torso levels have a gap (afm_scene_seats) on both.
TwoScenes stool_and_box() {
    std::vector<float> before = fixtures::stool_room(), after = before;
    fixtures::add_box(after, 3.02, 2.42, 0.02, 3.28, 2.68, 0.46, 0.02);
    return TwoScenes(before, after, 1.0);
}

} // namespace

// Every (x, y, θ) one of whose torso levels has another feature vector on
// the new scene is marked; and little else is where kernels stay on the
// grid (the z span kept per column is the only slack: here there is none).
// Small margins put kernels over the grid's edge, where every pose is
// marked; at the open edge that is what catches the clamped reads.
TEST(MapUpdate, MarksEveryPoseWhoseFeaturesDifferAndFewOthers) {
    for (int room = 0; room < 4; ++room) {
        TwoScenes sc = room == 0   ? corner_boxes(1.0)
                       : room == 1 ? corner_boxes(0.3)
                       : room == 2 ? box_at_open_edge()
                                   : stool_and_box();
        const double margin = room == 0 || room == 3 ? 1.0 : 0.3;
        const afm::map::SceneChanges changes = afm::map::scene_changes(*sc.s0, *sc.s1);
        EXPECT_FALSE(changes.normal_columns.empty());
        EXPECT_FALSE(changes.voxels.empty());
        for (int skeleton : {0, 2}) {
            Iter before = iter_of(sc.s0.get(), skeleton), after = iter_of(sc.s1.get(), skeleton);
            ASSERT_EQ(afm_pose_iter_count(before.get()), afm_pose_iter_count(after.get()));
            std::vector<uint8_t> mask;
            const size_t marked = afm::map::mark_changed_poses(*after, before->kernels, changes, mask, 2);
            const int NX = after->dims[0], NY = after->dims[1], NZ = after->dims[2], NT = after->dims[3];
            const int nf = after->layout.n_features;
            std::vector<uint8_t> differs(mask.size(), 0);
            std::vector<float> fa(nf), fb(nf);
            for (uint64_t i = 0; i < afm_pose_iter_count(after.get()); ++i) {
                ASSERT_EQ(afm_pose_iter_get(before.get(), i, nullptr, fa.data()), AFM_OK);
                ASSERT_EQ(afm_pose_iter_get(after.get(), i, nullptr, fb.data()), AFM_OK);
                if (std::memcmp(fa.data(), fb.data(), nf * sizeof(float)) == 0)
                    continue;
                // Pose order: ((iy·NX + ix)·NZ + iz)·NT + t.
                const uint64_t t = i % NT, ix = i / (NT * NZ) % NX, iy = i / (NT * NZ * NX);
                differs[(t * NY + iy) * NX + ix] = 1;
            }
            size_t need = 0, missed = 0;
            for (size_t k = 0; k < mask.size(); ++k) {
                need += differs[k];
                missed += differs[k] && !mask[k];
            }
            EXPECT_EQ(missed, 0u) << "room " << room << ", skeleton " << skeleton;
            EXPECT_GT(need, 0u);
            EXPECT_GE(marked, need);
            if (margin == 1.0) {
                EXPECT_LE(marked, need + need / 4) << "marked " << marked << ", features differ at " << need;
                EXPECT_LT(marked, mask.size() / 2) << "two corners should not mark most of the room";
            }
        }
    }
}

// The updated map is a fresh inference on the new scene, bit for bit: for
// a whole-scene map and a region's, there and back, and with nothing
// changed (nothing rescored); and it rescores fewer poses than the column
// update, which takes every pose within reach of a changed column.
TEST(MapUpdate, SceneUpdateEqualsFullRecompute) {
    TwoScenes sc = corner_boxes();
    Model model = model_with_positives(sc.s0.get());
    Map map = infer(model.get(), sc.s0.get()), full1 = infer(model.get(), sc.s1.get());
    size_t rescored = 0;
    ASSERT_EQ(afm_map_update_scene(map.get(), sc.s0.get(), sc.s1.get(), &rescored), AFM_OK) << afm_error_detail();
    expect_same_map(map.get(), full1.get());
    EXPECT_GT(rescored, 0u);

    afm_scene_info_t g;
    afm_scene_info(sc.s0.get(), &g);
    std::vector<uint8_t> columns(size_t(g.nx) * g.ny);
    ASSERT_EQ(afm_scene_changed_columns(sc.s0.get(), sc.s1.get(), columns.data(), nullptr), AFM_OK);
    Map by_columns = infer(model.get(), sc.s0.get());
    size_t cells = 0;
    ASSERT_EQ(afm_map_update_columns(by_columns.get(), sc.s1.get(), columns.data(), &cells), AFM_OK);
    const size_t column_cells = cells * kThetaSteps * afm_map_count(map.get()); // (x, y, θ) over the affordances
    EXPECT_LT(rescored, column_cells / 2) << "the column update rescored " << column_cells;

    ASSERT_EQ(afm_map_update_scene(map.get(), sc.s1.get(), sc.s1.get(), &rescored), AFM_OK);
    EXPECT_EQ(rescored, 0u);
    expect_same_map(map.get(), full1.get());

    Map full0 = infer(model.get(), sc.s0.get());
    ASSERT_EQ(afm_map_update_scene(map.get(), sc.s1.get(), sc.s0.get(), &rescored), AFM_OK);
    expect_same_map(map.get(), full0.get());

    const double lo[2] = {0.25, 0.15}, hi[2] = {2.05, 1.45};
    Map region = infer(model.get(), sc.s0.get(), 0, lo, hi), region1 = infer(model.get(), sc.s1.get(), 0, lo, hi);
    ASSERT_EQ(afm_map_update_scene(region.get(), sc.s0.get(), sc.s1.get(), &rescored), AFM_OK)
        << afm_error_detail();
    expect_same_map(region.get(), region1.get());
}

// With a bar stool in both scenes (a seat level above a gap) the update is
// the fresh inference; a stool that appears moves the torso levels, which
// an update refuses (afmd then infers anew), leaving the map as it was.
TEST(MapUpdate, SceneUpdateWithARaisedSeat) {
    TwoScenes sc = stool_and_box();
    Model model = model_with_positives(sc.s0.get());
    Map map = infer(model.get(), sc.s0.get()), full1 = infer(model.get(), sc.s1.get());
    size_t rescored = 0;
    ASSERT_EQ(afm_map_update_scene(map.get(), sc.s0.get(), sc.s1.get(), &rescored), AFM_OK) << afm_error_detail();
    EXPECT_GT(rescored, 0u);
    expect_same_map(map.get(), full1.get());

    TwoScenes appear(fixtures::small_room(), fixtures::stool_room(), 1.0);
    Map before = infer(model.get(), appear.s0.get()), fresh = infer(model.get(), appear.s0.get());
    EXPECT_EQ(afm_map_update_scene(before.get(), appear.s0.get(), appear.s1.get(), &rescored), AFM_EMISMATCH);
    expect_same_map(before.get(), fresh.get());
    afm_scene_info_t g;
    afm_scene_info(appear.s0.get(), &g);
    std::vector<uint8_t> columns(size_t(g.nx) * g.ny, 1);
    EXPECT_EQ(afm_map_update_columns(before.get(), appear.s1.get(), columns.data(), nullptr), AFM_EMISMATCH);
    expect_same_map(before.get(), fresh.get());
}

TEST(MapUpdate, SceneUpdateRefusesOtherGridsAndNull) {
    TwoScenes sc = corner_boxes();
    fixtures::Scene coarse = fixtures::make_scene(sc.c1.get(), 0.2);
    Model model = random_model({0.5f, 0.5f});
    Map map = infer(model.get(), sc.s0.get()), copy = infer(model.get(), sc.s0.get());
    EXPECT_EQ(afm_map_update_scene(map.get(), sc.s0.get(), coarse.get(), nullptr), AFM_EMISMATCH);
    EXPECT_EQ(afm_map_update_scene(map.get(), coarse.get(), sc.s1.get(), nullptr), AFM_EMISMATCH);
    expect_same_map(map.get(), copy.get());
    EXPECT_EQ(afm_map_update_scene(nullptr, sc.s0.get(), sc.s1.get(), nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_map_update_scene(map.get(), nullptr, sc.s1.get(), nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_map_update_scene(map.get(), sc.s0.get(), nullptr, nullptr), AFM_EINVAL);
}
