// Pose features against hand-computed cases, and the pose iterator against
// the one-pose path.
#include "afm/features.h"

#include "features/pose_iter_impl.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

using fixtures::make_cloud;
using fixtures::make_scene;

namespace {

// A skeleton whose joints sit at chosen offsets from the torso: joint j at
// (0.1·j, 0, 0) except where a test sets it.
afm_skeleton_t ruler_skeleton(float torso_height) {
    afm_skeleton_t sk;
    std::memset(&sk, 0, sizeof sk);
    std::snprintf(sk.name, sizeof sk.name, "ruler");
    sk.torso_height = torso_height;
    for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
        sk.joints[j][0] = 0.1f * (j - AFM_JOINT_TORSO);
        sk.joints[j][1] = 0;
        sk.joints[j][2] = 0;
    }
    return sk;
}

afm_feature_layout_t default_layout() {
    afm_feature_layout_t l;
    afm_feature_layout_default(&l);
    return l;
}

afm_scene_info_t info_of(const afm_scene_t *s) {
    afm_scene_info_t in;
    EXPECT_EQ(afm_scene_info(s, &in), AFM_OK);
    return in;
}

} // namespace

TEST(Features, DefaultLayoutIsTheThesisLayout) {
    afm_feature_layout_t l = default_layout();
    EXPECT_EQ(l.version, AFM_FEATURE_LAYOUT_VERSION);
    EXPECT_EQ(l.n_joints, 15);
    EXPECT_EQ(l.cube_cells, 10);
    EXPECT_FLOAT_EQ(l.cube_cell_size, 0.10f);
    EXPECT_EQ(l.n_features, 15 + 15 + 3000);
    EXPECT_EQ(afm_feature_layout_check(&l), AFM_OK);
    l.n_features = 12;
    EXPECT_EQ(afm_feature_layout_check(&l), AFM_EMISMATCH);
    afm_feature_layout_t bad;
    EXPECT_EQ(afm_feature_layout_init(&bad, 0, 0.1f), AFM_EINVAL);
    EXPECT_EQ(afm_feature_layout_init(&bad, 4, 0.2f), AFM_OK);
    EXPECT_EQ(bad.n_features, 30 + 3 * 64);
}

// The squared layout: each distance and cube component followed by its
// float square, everything else where the raw layout has it.
TEST(Features, SquaredLayoutAddsTheSquareOfEachDistanceAndNormal) {
    afm_feature_layout_t raw = default_layout(), sq = raw;
    EXPECT_EQ(raw.squares, 0);
    EXPECT_EQ(raw.cell_features, 3);
    EXPECT_EQ(raw.offset_distance_squared, -1);
    ASSERT_EQ(afm_feature_layout_set_squares(&sq, 1), AFM_OK);
    EXPECT_EQ(sq.n_features, 45 + 6000);
    EXPECT_EQ(sq.offset_distance_squared, 30);
    EXPECT_EQ(sq.offset_normals, 45);
    EXPECT_EQ(sq.cell_features, 6);
    EXPECT_EQ(afm_feature_layout_check(&sq), AFM_OK);
    afm_feature_layout_t bad = sq;
    bad.offset_normals = 30; // the raw layout's offset with squares on
    EXPECT_EQ(afm_feature_layout_check(&bad), AFM_EMISMATCH);
    bad = sq;
    bad.squares = 2;
    EXPECT_EQ(afm_feature_layout_check(&bad), AFM_EMISMATCH);
    EXPECT_EQ(afm_feature_layout_set_squares(&bad, 1), AFM_EMISMATCH); // not a layout to start from
    EXPECT_EQ(afm_feature_layout_set_squares(&sq, 3), AFM_EINVAL);
    EXPECT_EQ(afm_feature_layout_set_squares(nullptr, 1), AFM_EINVAL);

    auto cloud = make_cloud(fixtures::small_room());
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = ruler_skeleton(0.62f);
    sk.joints[AFM_JOINT_HEAD][1] = 0.137f;
    size_t nonzero = 0;
    for (double theta : {0.0, 0.7, 2.9}) {
        const afm_pose_t pose = {1.25, 0.85, 0.65, theta};
        std::vector<float> a(raw.n_features), b(sq.n_features);
        ASSERT_EQ(afm_features_compute(s.get(), &sk, &raw, &pose, a.data()), AFM_OK);
        ASSERT_EQ(afm_features_compute(s.get(), &sk, &sq, &pose, b.data()), AFM_OK);
        for (int j = 0; j < 15; ++j) {
            EXPECT_EQ(b[j], a[j]);
            EXPECT_EQ(b[15 + j], a[15 + j]);
            EXPECT_EQ(b[30 + j], a[j] * a[j]);
        }
        for (int c = 0; c < 1000; ++c)
            for (int k = 0; k < 3; ++k) {
                const float v = a[30 + 3 * c + k];
                EXPECT_EQ(b[45 + 6 * c + k], v) << "cell " << c;
                EXPECT_EQ(b[45 + 6 * c + 3 + k], v * v) << "cell " << c;
                nonzero += v != 0.0f;
            }
    }
    EXPECT_GT(nonzero, 50u); // the cube saw the room's walls and floor
}

// One occupied voxel; joints at known offsets: d_j is the distance between
// voxel centres, c_j marks the joint that lands in the occupied voxel.
TEST(Features, DistanceAndCollisionOfJointsAroundOneVoxel) {
    std::vector<float> xyz = {1.05f, 1.05f, 1.05f};
    auto cloud = make_cloud(xyz);
    auto s = make_scene(cloud.get(), 0.1, 2.0); // every joint inside the grid
    afm_skeleton_t sk = ruler_skeleton(0.0f);
    // Torso 0.3 m to the −x side of the occupied voxel's centre, facing +x:
    // the joint at +0.3 m hits it.
    afm_pose_t pose = {0.75, 1.05, 1.05, 0.0};
    afm_feature_layout_t l = default_layout();
    std::vector<float> f(l.n_features);
    ASSERT_EQ(afm_features_compute(s.get(), &sk, &l, &pose, f.data()), AFM_OK) << afm_error_detail();
    for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
        double dx = 0.1 * (j - AFM_JOINT_TORSO) - 0.3;
        EXPECT_NEAR(f[j], std::abs(dx), 1e-5) << "joint " << j;
        EXPECT_EQ(f[15 + j], j == AFM_JOINT_TORSO + 3 ? 1.0f : 0.0f) << "joint " << j;
    }
    // Rotated by π/2 the ruler points along +y: the occupied voxel is now
    // 0.3 m along −x... of nothing; joints are at (0.75, 1.05 + 0.1 k).
    pose.theta = M_PI / 2;
    ASSERT_EQ(afm_features_compute(s.get(), &sk, &l, &pose, f.data()), AFM_OK);
    for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
        double dy = 0.1 * (j - AFM_JOINT_TORSO);
        EXPECT_NEAR(f[j], std::sqrt(0.09 + dy * dy), 1e-5) << "joint " << j;
        EXPECT_EQ(f[15 + j], 0.0f);
    }
}

// A skeleton sitting on a box seat: its hips are in the seat's top voxels
// (collision) and its feet just above the floor (distance one voxel).
TEST(Features, SkeletonOnABoxSeat) {
    std::vector<float> xyz;
    const double f_lo[2] = {0, 0}, f_hi[2] = {2, 2};
    fixtures::add_plane(xyz, 2, 0.02, f_lo, f_hi, 0.02); // floor: voxel layer centred at 0.05
    fixtures::add_box(xyz, 0.82, 0.82, 0.02, 1.18, 1.18, 0.42, 0.02); // seat: top layer centred at 0.45
    auto cloud = make_cloud(xyz);
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk;
    std::memset(&sk, 0, sizeof sk);
    sk.torso_height = 0.75f;
    // Hips 0.3 m below the torso, knees forward, feet on the floor layer + 0.1.
    const float j[AFM_JOINT_COUNT][3] = {
        {0, 0, 0.5f},    {0, 0, 0.3f},     {0, 0, 0},         {0, 0.2f, 0.2f},  {0.1f, 0.25f, 0},
        {0, -0.2f, 0.2f}, {0.1f, -0.25f, 0}, {0, 0.1f, -0.3f},  {0.4f, 0.1f, -0.3f}, {0, -0.1f, -0.3f},
        {0.4f, -0.1f, -0.3f}, {0.3f, 0.2f, 0}, {0.3f, -0.2f, 0}, {0.42f, 0.1f, -0.6f}, {0.42f, -0.1f, -0.6f}};
    std::memcpy(sk.joints, j, sizeof j);
    afm_pose_t pose = {1.05, 1.05, 0.75, 0.0};
    afm_feature_layout_t l = default_layout();
    std::vector<float> f(l.n_features);
    ASSERT_EQ(afm_features_compute(s.get(), &sk, &l, &pose, f.data()), AFM_OK);
    EXPECT_EQ(f[15 + AFM_JOINT_LEFT_HIP], 1.0f);  // z 0.45: the seat's top layer
    EXPECT_EQ(f[15 + AFM_JOINT_RIGHT_HIP], 1.0f);
    EXPECT_FLOAT_EQ(f[AFM_JOINT_LEFT_HIP], 0.0f);
    EXPECT_EQ(f[15 + AFM_JOINT_TORSO], 0.0f);
    EXPECT_NEAR(f[AFM_JOINT_TORSO], 0.3f, 1e-5);     // torso at 0.75, seat top layer at 0.45
    EXPECT_NEAR(f[AFM_JOINT_LEFT_FOOT], 0.1f, 1e-5); // feet at z 0.15, floor layer at 0.05
    EXPECT_EQ(f[15 + AFM_JOINT_LEFT_FOOT], 0.0f);
    // Normal cube: the cell 0.3 m below the torso (i = j = 4, k = 1) is the
    // seat top's voxel: its normal points up.
    const int c = l.cube_cells;
    int cell = 4 + c * (4 + c * 1);
    const float *n = &f[l.offset_normals + 3 * cell];
    EXPECT_GT(n[2], 0.7f) << n[0] << " " << n[1] << " " << n[2];
}

// A wall in front of the person: its normal points at them, i.e. along −x in
// the skeleton frame; turned around (θ = π) the same wall is behind them and
// its normal points along +x of the skeleton frame.
TEST(Features, NormalCubeIsInTheSkeletonFrame) {
    std::vector<float> xyz;
    const double lo[2] = {0, 0}, hi[2] = {2, 2};
    fixtures::add_plane(xyz, 0, 2.02, lo, hi, 0.02); // wall x = 2.02 (voxel centred at 2.05), facing −x
    fixtures::add_plane(xyz, 2, 0.02, lo, hi, 0.02); // floor, so the room is on the −x side
    auto cloud = make_cloud(xyz);
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = ruler_skeleton(1.0f);
    afm_feature_layout_t l = default_layout();
    std::vector<float> f(l.n_features);
    const int c = l.cube_cells;
    // Torso four voxels from the wall: cube cell i = 8 (x offset +0.4 m) is
    // the wall's voxel; cell i = 0 (−0.4 m) is free space.
    afm_pose_t pose = {1.65, 1.05, 1.05, 0.0};
    ASSERT_EQ(afm_features_compute(s.get(), &sk, &l, &pose, f.data()), AFM_OK);
    int front = 8 + c * (4 + c * 4);
    EXPECT_LT(f[l.offset_normals + 3 * front], -0.9f);
    int back = 0 + c * (4 + c * 4);
    EXPECT_FLOAT_EQ(f[l.offset_normals + 3 * back], 0.0f);
    pose.theta = M_PI;
    ASSERT_EQ(afm_features_compute(s.get(), &sk, &l, &pose, f.data()), AFM_OK);
    EXPECT_GT(f[l.offset_normals + 3 * back], 0.9f); // behind: cell i = 0 → world +x
    EXPECT_FLOAT_EQ(f[l.offset_normals + 3 * front], 0.0f);
}

TEST(Features, RefusesBadArguments) {
    std::vector<float> xyz = {0, 0, 0};
    auto cloud = make_cloud(xyz);
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = ruler_skeleton(0.5f);
    std::vector<float> f(3030, 7.0f);
    afm_pose_t nan_pose = {NAN, 0, 0, 0};
    EXPECT_EQ(afm_features_compute(s.get(), &sk, nullptr, &nan_pose, f.data()), AFM_EINVAL);
    EXPECT_EQ(f[0], 7.0f); // untouched on failure
    afm_pose_t far = {1e9, 0, 0, 0};
    EXPECT_EQ(afm_features_compute(s.get(), &sk, nullptr, &far, f.data()), AFM_EINVAL);
    afm_feature_layout_t l = default_layout();
    l.version = 99;
    afm_pose_t ok = {0, 0, 0, 0};
    EXPECT_EQ(afm_features_compute(s.get(), &sk, &l, &ok, f.data()), AFM_EMISMATCH);
    EXPECT_EQ(afm_features_compute(nullptr, &sk, nullptr, &ok, f.data()), AFM_EINVAL);
}

TEST(PoseIter, VisitsTheThesisGridInDocumentedOrder) {
    auto cloud = make_cloud(fixtures::small_room());
    auto s = make_scene(cloud.get());
    afm_scene_info_t in = info_of(s.get());
    afm_skeleton_t sk = ruler_skeleton(0.62f);
    afm_pose_iter_t *it = afm_pose_iter_create(s.get(), &sk, nullptr, nullptr);
    ASSERT_NE(it, nullptr) << afm_error_detail();
    int dims[4], first[3];
    afm_pose_iter_dims(it, dims, first);
    // The room spans 4 m × 3 m: voxel centres within it are 40 × 30.
    EXPECT_EQ(dims[0], 40);
    EXPECT_EQ(dims[1], 30);
    EXPECT_EQ(dims[2], 3);
    EXPECT_EQ(dims[3], 63);
    EXPECT_EQ(afm_pose_iter_count(it), 40ull * 30 * 3 * 63);
    // The middle z level holds floor + torso height.
    double zmid = in.origin[2] + (first[2] + 1.5) * in.resolution;
    EXPECT_LE(std::abs(zmid - (in.floor_z + 0.62)), in.resolution / 2 + 1e-9);

    afm_pose_t p0, p1, plast;
    ASSERT_EQ(afm_pose_iter_get(it, 0, &p0, nullptr), AFM_OK);
    ASSERT_EQ(afm_pose_iter_get(it, 1, &p1, nullptr), AFM_OK);
    ASSERT_EQ(afm_pose_iter_get(it, afm_pose_iter_count(it) - 1, &plast, nullptr), AFM_OK);
    EXPECT_NEAR(p0.x, 0.05, 1e-9);
    EXPECT_NEAR(p0.y, 0.05, 1e-9);
    EXPECT_DOUBLE_EQ(p0.theta, 0.0);
    EXPECT_NEAR(p1.theta, 2 * M_PI / 63, 1e-12);
    EXPECT_DOUBLE_EQ(p1.x, p0.x);
    EXPECT_NEAR(plast.x, 3.95, 1e-9);
    EXPECT_NEAR(plast.y, 2.95, 1e-9);
    EXPECT_NEAR(plast.theta, 2 * M_PI * 62 / 63, 1e-12);
    EXPECT_EQ(afm_pose_iter_get(it, afm_pose_iter_count(it), &p0, nullptr), AFM_ERANGE);
    afm_pose_iter_destroy(it);
}

// The iterator's features are bit-identical to computing each pose alone,
// both by random access and by sequential batches.
TEST(PoseIter, FeaturesEqualTheOnePosePath) {
    auto cloud = make_cloud(fixtures::small_room());
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = ruler_skeleton(0.62f);
    sk.joints[AFM_JOINT_HEAD][1] = 0.137f; // off-axis joints exercise the rotation
    sk.joints[AFM_JOINT_LEFT_FOOT][2] = -0.55f;
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    g.region_min[0] = 1.0;
    g.region_min[1] = 0.5;
    g.region_max[0] = 1.5;
    g.region_max[1] = 1.2;
    afm_pose_iter_t *it = afm_pose_iter_create(s.get(), &sk, nullptr, &g);
    ASSERT_NE(it, nullptr) << afm_error_detail();
    int dims[4];
    afm_pose_iter_dims(it, dims, nullptr);
    EXPECT_EQ(dims[0], 5); // centres 1.05 … 1.45
    EXPECT_EQ(dims[1], 7); // centres 0.55 … 1.15
    const int nf = afm_pose_iter_layout(it)->n_features;
    const uint64_t n = afm_pose_iter_count(it);
    std::vector<afm_pose_t> poses(n);
    std::vector<float> batch(n * nf);
    size_t got = 0, step;
    while ((step = afm_pose_iter_next(it, 97, poses.data() + got, batch.data() + got * nf)) > 0)
        got += step;
    ASSERT_EQ(got, n);
    EXPECT_EQ(afm_pose_iter_next(it, 10, poses.data(), batch.data()), 0u);
    std::vector<float> one(nf), ra(nf);
    for (uint64_t i = 0; i < n; ++i) {
        afm_pose_t p;
        ASSERT_EQ(afm_pose_iter_get(it, i, &p, ra.data()), AFM_OK);
        ASSERT_EQ(std::memcmp(&p, &poses[i], sizeof p), 0);
        ASSERT_EQ(afm_features_compute(s.get(), &sk, nullptr, &p, one.data()), AFM_OK);
        ASSERT_EQ(std::memcmp(one.data(), &batch[i * nf], nf * sizeof(float)), 0) << "pose " << i;
        ASSERT_EQ(std::memcmp(one.data(), ra.data(), nf * sizeof(float)), 0) << "pose " << i;
    }
    afm_pose_iter_reset(it);
    EXPECT_EQ(afm_pose_iter_next(it, 1, poses.data(), nullptr), 1u);
    afm_pose_iter_destroy(it);
}

TEST(PoseIter, RegionOutsideTheSceneIsEmptyAndBadGridsAreRefused) {
    auto cloud = make_cloud(fixtures::small_room());
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = ruler_skeleton(0.62f);
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    g.region_min[0] = 50;
    g.region_min[1] = 50;
    g.region_max[0] = 60;
    g.region_max[1] = 60;
    afm_pose_iter_t *it = afm_pose_iter_create(s.get(), &sk, nullptr, &g);
    ASSERT_NE(it, nullptr);
    EXPECT_EQ(afm_pose_iter_count(it), 0u);
    EXPECT_EQ(afm_pose_iter_next(it, 10, nullptr, nullptr), 0u);
    afm_pose_iter_destroy(it);
    afm_pose_grid_default(&g);
    g.theta_steps = 0;
    EXPECT_EQ(afm_pose_iter_create(s.get(), &sk, nullptr, &g), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("theta_steps"), std::string::npos);
    EXPECT_EQ(afm_pose_iter_create(nullptr, &sk, nullptr, nullptr), nullptr);
    afm_pose_iter_destroy(nullptr);
}

// An iterator built with another's kernels (what a map update does) equals
// one built from scratch, and kernels of another grid are not taken.
TEST(PoseIter, ReusedKernelsAreTheFreshOnesAndOnlyOnTheSameGrid) {
    auto cloud = make_cloud(fixtures::small_room());
    auto a = make_scene(cloud.get()), b = make_scene(cloud.get()), wide = make_scene(cloud.get(), 0.1, 1.7);
    afm_skeleton_t sk = ruler_skeleton(0.62f);
    sk.joints[AFM_JOINT_HEAD][1] = 0.137f;
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    g.theta_steps = 7;
    afm_pose_iter_t *first = afm_pose_iter_create(a.get(), &sk, nullptr, &g);
    ASSERT_NE(first, nullptr);
    auto same = [](const afm_pose_iter &x, const afm_pose_iter &y) {
        if (x.kernels.size() != y.kernels.size())
            return false;
        for (size_t t = 0; t < x.kernels.size(); ++t)
            if (x.kernels[t].joint_steps != y.kernels[t].joint_steps ||
                x.kernels[t].cell_steps != y.kernels[t].cell_steps || x.kernels[t].cells != y.kernels[t].cells)
                return false;
        return true;
    };
    for (const afm_scene_t *s : {b.get(), wide.get()}) {
        std::unique_ptr<afm_pose_iter> reused(afm::features::create_iter(s, &sk, nullptr, &g, first));
        std::unique_ptr<afm_pose_iter> fresh(afm::features::create_iter(s, &sk, nullptr, &g, nullptr));
        EXPECT_TRUE(same(*reused, *fresh));
        EXPECT_EQ(reused->scene, s);
        EXPECT_EQ(reused->count, fresh->count);
    }
    EXPECT_NE(info_of(wide.get()).nx, info_of(a.get()).nx);
    std::unique_ptr<afm_pose_iter> other(afm::features::create_iter(wide.get(), &sk, nullptr, &g, nullptr));
    EXPECT_FALSE(same(*other, *first)) << "a wider grid has other index steps";
    afm_pose_iter_destroy(first);
}

TEST(PoseIter, IndexOfInvertsGet) {
    auto cloud = make_cloud(fixtures::small_room());
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = ruler_skeleton(0.62f);
    afm_pose_iter_t *it = afm_pose_iter_create(s.get(), &sk, nullptr, nullptr);
    ASSERT_NE(it, nullptr);
    for (uint64_t i = 0; i < afm_pose_iter_count(it); i += 977) {
        afm_pose_t p;
        ASSERT_EQ(afm_pose_iter_get(it, i, &p, nullptr), AFM_OK);
        uint64_t j = 0;
        ASSERT_EQ(afm_pose_iter_index_of(it, &p, &j), AFM_OK);
        EXPECT_EQ(i, j);
        p.theta -= 2 * M_PI; // the same heading
        ASSERT_EQ(afm_pose_iter_index_of(it, &p, &j), AFM_OK);
        EXPECT_EQ(i, j);
    }
    afm_pose_t off = {1.0, 1.05, 0.65, 0}; // x on a voxel boundary
    uint64_t j;
    EXPECT_EQ(afm_pose_iter_index_of(it, &off, &j), AFM_ENOTFOUND);
    afm_pose_t between = {1.05, 1.05, 0.65, 0.05};
    EXPECT_EQ(afm_pose_iter_index_of(it, &between, &j), AFM_ENOTFOUND);
    afm_pose_t outside = {-5.05, 1.05, 0.65, 0};
    EXPECT_EQ(afm_pose_iter_index_of(it, &outside, &j), AFM_ENOTFOUND);
    afm_pose_iter_destroy(it);
}
