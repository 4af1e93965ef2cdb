// The imbalance sweep's learner side (LinearLearnerParams::imbalance): every
// liblinear learner trains at the requested number of negatives per
// positive — as many rows when they fit, weighted rows when they do not — and
// never beyond the training set's own ratio; the default (0) leaves the
// learners as they were.
#include "learn/liblinear_learners.h"

#include "learn/metrics.h"

#include "afm/labels.h"
#include "common/internal.h"

#include "label_fixtures.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace afm::learn;

namespace {

// A 3 m × 2 m floor with a seat box shifted by (dx, dy) and a taller table
// elsewhere (the scenes of test_learners_linear.cpp), with seat labels.
std::vector<float> seat_scene(double dx, double dy) {
    std::vector<float> xyz;
    const double f_lo[2] = {0.02, 0.02}, f_hi[2] = {2.98, 1.98};
    fixtures::add_plane(xyz, 2, 0.02, f_lo, f_hi, 0.04);
    fixtures::add_box(xyz, 0.82 + dx, 0.82 + dy, 0.02, 1.18 + dx, 1.18 + dy, 0.42, 0.04);
    const double tx = dx > 0.4 ? 0.12 : 2.32;
    fixtures::add_box(xyz, tx, 0.22, 0.02, tx + 0.56, 0.58, 0.74, 0.04);
    return xyz;
}

struct World {
    afm_skeleton_t sk = fixtures::seated();
    afm_pose_grid_t g;
    std::vector<fixtures::Cloud> clouds;
    std::vector<fixtures::Scene> scenes;
    std::vector<fixtures::Labels> labels;

    World() {
        afm_pose_grid_default(&g);
        g.theta_steps = 8;
        g.z_levels = 1;
    }
    void add(double dx, double dy) {
        clouds.push_back(fixtures::make_cloud(seat_scene(dx, dy)));
        scenes.push_back(fixtures::make_scene(clouds.back().get()));
        afm_region_label_t l;
        std::memset(&l, 0, sizeof l);
        std::snprintf(l.affordance, sizeof l.affordance, "sitting-test");
        l.hips = fixtures::rect(0.8 + dx, 0.8 + dy, 1.2 + dx, 1.2 + dy, 0.40, 0.62);
        l.feet = fixtures::rect(1.2 + dx, 0.7 + dy, 1.9 + dx, 1.3 + dy, -0.03, 0.27);
        labels.emplace_back(afm_labels_create());
        EXPECT_EQ(afm_labels_add_region(labels.back().get(), &l), AFM_OK);
        EXPECT_EQ(afm_labels_expand(labels.back().get(), scenes.back().get(), &sk, 1, &g), AFM_OK)
            << afm_error_detail();
    }
    Dataset dataset(size_t from, size_t to) const {
        Dataset d(sk, &g, nullptr);
        for (size_t i = from; i < to; ++i)
            d.add(scenes[i].get(), labels[i].get(), "scene-" + std::to_string(i));
        return d;
    }
};

const World &world() {
    static World *w = [] {
        World *x = new World;
        x->add(0.0, 0.0);
        x->add(0.6, -0.3);
        x->add(0.9, 0.3);
        x->add(0.3, 0.6);
        return x;
    }();
    return *w;
}

LinearLearnerParams quick() {
    LinearLearnerParams p;
    p.c_grid = {1.0};
    p.z_grid = {1.0, 2.0};
    p.seed = 7;
    p.nthreads = 1;
    return p;
}

class EvalSweep : public ::testing::TestWithParam<std::string> {};

} // namespace

TEST_P(EvalSweep, TrainsAtTheRequestedRatio) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    const double pos = static_cast<double>(train.positives());
    const double full = static_cast<double>(train.poses() - train.positives()) / pos;
    ASSERT_GT(full, 16);
    for (double ratio : {1.0, 4.0}) {
        // Fits: ratio × #positives rows, unweighted.
        LinearLearnerParams p = quick();
        p.imbalance = ratio;
        p.max_negatives = static_cast<size_t>(64 * pos);
        LinearLearnerReport rep;
        ASSERT_TRUE(train_linear_learner(GetParam(), train, valid, p, &rep));
        EXPECT_EQ(rep.positives, train.positives());
        EXPECT_EQ(rep.rows - rep.positives, static_cast<size_t>(std::ceil(ratio * pos))) << ratio;
        EXPECT_DOUBLE_EQ(rep.negative_weight, 1.0);
        EXPECT_NEAR(rep.imbalance, ratio, 1.0 / pos);

        // Does not fit: max_negatives rows, each standing for several.
        p.max_negatives = static_cast<size_t>(pos / 2);
        ASSERT_TRUE(train_linear_learner(GetParam(), train, valid, p, &rep));
        EXPECT_EQ(rep.rows - rep.positives, p.max_negatives);
        EXPECT_GT(rep.negative_weight, 1.0);
        EXPECT_NEAR(rep.imbalance, ratio, 1.0 / pos);
    }
    // Beyond the data's own ratio: the full ratio.
    LinearLearnerParams p = quick();
    p.imbalance = 1e9;
    p.max_negatives = 2000;
    LinearLearnerReport rep;
    ASSERT_TRUE(train_linear_learner(GetParam(), train, valid, p, &rep));
    EXPECT_NEAR(rep.imbalance, full, 1e-6 * full);
}

INSTANTIATE_TEST_SUITE_P(All, EvalSweep,
                         ::testing::Values("svm-undersample", "svm-focused", "zsvm", "svm-cost", "logreg-f1"),
                         [](const ::testing::TestParamInfo<std::string> &i) {
                             std::string s = i.param;
                             for (char &ch : s)
                                 if (ch == '-')
                                     ch = '_';
                             return s;
                         });

// Without a sweep ratio the imbalanced learners keep their own sample: all
// positives and max_negatives negatives, standing for every negative.
TEST(EvalSweepDefault, ImbalancedLearnersStandForEveryNegative) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    LinearLearnerParams p = quick();
    p.max_negatives = 1500;
    LinearLearnerReport rep;
    ASSERT_TRUE(train_logreg_f1(train, valid, p, &rep));
    EXPECT_EQ(rep.rows - rep.positives, 1500u);
    const double full = static_cast<double>(train.poses() - train.positives()) / static_cast<double>(train.positives());
    EXPECT_NEAR(rep.imbalance, full, 1e-6 * full);
    ASSERT_TRUE(train_svm_undersample(train, valid, p, &rep));
    EXPECT_EQ(rep.rows, 2 * rep.positives);
    EXPECT_DOUBLE_EQ(rep.negative_weight, 1.0);
}
