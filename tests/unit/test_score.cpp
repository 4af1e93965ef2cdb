// Pose scores: the canonical order, and the whole-iterator scorer against
// scoring each pose's feature vector one by one, for any thread count.
#include "afm/score.h"

#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

std::vector<float> random_weights(size_t n, unsigned seed) {
    std::mt19937 rng(seed); // only the values matter, not their portability
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<float> w(n);
    for (float &x : w)
        x = u(rng);
    return w;
}

afm_skeleton_t builtin(int i) {
    afm_skeleton_t sk;
    EXPECT_EQ(afm_skeleton_builtin(i, &sk), AFM_OK);
    return sk;
}

} // namespace

TEST(Score, FeaturesFollowTheDocumentedOrder) {
    std::vector<float> w = random_weights(3030, 1), x = random_weights(3030, 2);
    float a[4] = {0, 0, 0, 0};
    for (int i = 0; i < 3030; ++i)
        a[i % 4] = std::fmaf(w[i], x[i], a[i % 4]);
    const float want = ((a[0] + a[1]) + (a[2] + a[3])) + 0.25f;
    const float got = afm_score_features(w.data(), 0.25f, x.data(), 3030);
    EXPECT_EQ(std::memcmp(&got, &want, sizeof got), 0);
    double exact = 0.25;
    for (int i = 0; i < 3030; ++i)
        exact += static_cast<double>(w[i]) * x[i];
    EXPECT_NEAR(got, exact, 1e-3);
    EXPECT_EQ(afm_score_features(w.data(), -1.5f, x.data(), 0), -1.5f);
}

// Every pose of a room, border poses included (a small margin makes kernels
// leave the grid, so both the vector path and the feature path run), with
// the raw features and with their squares.
TEST(Score, AllPosesEqualTheFeaturePathBitForBit) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    for (int squares : {0, 1}) {
        for (double margin : {1.0, 0.3}) {
            auto s = fixtures::make_scene(cloud.get(), 0.1, margin);
            for (int k = 0; k < afm_skeleton_builtin_count(); ++k) {
                afm_skeleton_t sk = builtin(k);
                afm_pose_grid_t g;
                afm_pose_grid_default(&g);
                g.theta_steps = 5; // keeps the test fast (it runs under ASan too); all code paths are per θ
                g.region_min[0] = 0.0; // 20 columns: a vector block of 16, the shifted last block, the border
                g.region_min[1] = 0.0;
                g.region_max[0] = 2.0;
                g.region_max[1] = 3.0;
                afm_feature_layout_t l;
                afm_feature_layout_default(&l);
                ASSERT_EQ(afm_feature_layout_set_squares(&l, squares), AFM_OK);
                afm_pose_iter_t *it = afm_pose_iter_create(s.get(), &sk, &l, &g);
                ASSERT_NE(it, nullptr);
                const int nf = afm_pose_iter_layout(it)->n_features;
                std::vector<float> w = random_weights(nf, 7 + k);
                const uint64_t n = afm_pose_iter_count(it);
                std::vector<float> fast(n, NAN), x(nf);
                ASSERT_EQ(afm_score_poses(it, w.data(), 0.125f, 2, fast.data()), AFM_OK) << afm_error_detail();
                uint64_t bad = 0;
                for (uint64_t i = 0; i < n; ++i) {
                    ASSERT_EQ(afm_pose_iter_get(it, i, nullptr, x.data()), AFM_OK);
                    const float slow = afm_score_features(w.data(), 0.125f, x.data(), nf);
                    bad += std::memcmp(&slow, &fast[i], sizeof slow) != 0;
                }
                EXPECT_EQ(bad, 0u) << sk.name << ", margin " << margin << ", squares " << squares << " (engine "
                                   << afm_score_engine() << ")";
                afm_pose_iter_destroy(it);
            }
        }
    }
}

TEST(Score, ThreadCountDoesNotChangeAnyBit) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    auto s = fixtures::make_scene(cloud.get());
    afm_skeleton_t sk = builtin(1);
    afm_pose_iter_t *it = afm_pose_iter_create(s.get(), &sk, nullptr, nullptr);
    ASSERT_NE(it, nullptr);
    std::vector<float> w = random_weights(afm_pose_iter_layout(it)->n_features, 3);
    const uint64_t n = afm_pose_iter_count(it);
    std::vector<float> one(n), other(n);
    ASSERT_EQ(afm_score_poses(it, w.data(), 0.0f, 1, one.data()), AFM_OK);
    for (int threads : {2, 3, 0}) {
        ASSERT_EQ(afm_score_poses(it, w.data(), 0.0f, threads, other.data()), AFM_OK);
        EXPECT_EQ(std::memcmp(one.data(), other.data(), n * sizeof(float)), 0) << threads << " threads";
    }
    EXPECT_EQ(afm_score_poses(it, nullptr, 0.0f, 1, one.data()), AFM_EINVAL);
    EXPECT_EQ(afm_score_poses(it, w.data(), NAN, 1, one.data()), AFM_EINVAL);
    w[100] = INFINITY; // fma(inf, 0, a) is NaN: the engines' skipping of zero normals needs finite weights
    EXPECT_EQ(afm_score_poses(it, w.data(), 0.0f, 1, one.data()), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("weight 100"), std::string::npos) << afm_error_detail();
    afm_pose_iter_destroy(it);
}
