// The S-SVM's training record and warm start (learn/ssvm.h) on the small
// seat scenes of test_learners_linear.cpp: one history entry per cutting-
// plane iteration with its curve values (objective, slack, F1s, timings);
// a warm start evaluates its start model first and is pulled back to it by a
// small C; standardised and raw models convert both ways; C chosen by
// cross-validation over scenes pools the held-out folds and keeps the best.
#include "learn/ssvm.h"
#include "learn/ssvm_cv.h"

#include "learn/linear.h"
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

SsvmParams quick(int iterations) {
    SsvmParams p;
    p.max_iterations = iterations;
    p.nthreads = 1;
    p.epsilon = 1e-9; // never converge early: the tests count iterations
    return p;
}

} // namespace

TEST(Ssvm, HistoryHasOneRowPerIterationWithItsCurve) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    int calls = 0;
    const SsvmResult r = train_ssvm(train, valid, quick(6), [&](const SsvmIteration &it) {
        EXPECT_EQ(it.iteration, calls);
        ++calls;
    });
    ASSERT_EQ(r.history.size(), 6u);
    EXPECT_EQ(calls, 6);
    EXPECT_FALSE(r.converged);
    double last = 0;
    for (size_t i = 0; i < r.history.size(); ++i) {
        const SsvmIteration &it = r.history[i];
        EXPECT_EQ(it.iteration, static_cast<int>(i));
        EXPECT_GE(it.slack, 0.0);
        EXPECT_GE(it.objective, 0.0);
        EXPECT_GE(it.norm, 0.0);
        // The objective is ½‖w‖² + Cξ of the weights after the QP.
        EXPECT_NEAR(it.objective, 0.5 * it.norm * it.norm + it.slack, 1e-9 * (1 + it.objective));
        EXPECT_GE(it.seconds, last);
        last = it.seconds;
        for (double t : {it.t_score, it.t_argmax, it.t_plane, it.t_qp, it.t_valid})
            EXPECT_GE(t, 0.0);
        EXPECT_LE(it.t_score + it.t_argmax + it.t_plane + it.t_qp + it.t_valid, it.seconds + 1e-6);
        // Every iteration's model is evaluated on both sets; its training
        // counts are those of evaluate_linear at threshold 0.
        EXPECT_GT(it.valid.truth, 0u);
        EXPECT_EQ(it.train.truth, evaluate_linear(train, it.model, 0.0f, M_PI / 6, 1).truth);
        const Counts tr = evaluate_linear(train, it.model, 0.0f, M_PI / 6, 1);
        EXPECT_EQ(it.train.predicted, tr.predicted);
        EXPECT_EQ(it.train.tp, tr.tp);
    }
    // Iteration 0 is w = 0: the most violated labelling misses everything.
    EXPECT_DOUBLE_EQ(r.history[0].loss, 1.0);
    EXPECT_DOUBLE_EQ(r.history[0].violation, 1.0);
    // The kept iteration has the best validation F1.
    for (const SsvmIteration &it : r.history)
        EXPECT_LE(it.valid.f1(), r.history[r.best].valid.f1());
    EXPECT_GT(r.history[r.best].valid.f1(), 0.0);
}

TEST(Ssvm, StandardisedAndRawModelsConvertBothWays) {
    const Dataset d = world().dataset(0, 2);
    const Standardizer z = Standardizer::fit(d);
    std::vector<double> ws(d.dims() + 1);
    for (size_t k = 0; k < ws.size(); ++k)
        ws[k] = std::sin(0.37 * static_cast<double>(k)) * 0.1;
    const LinearModel m = z.to_raw(ws, 100.0);
    const std::vector<double> back = z.from_raw(m, 100.0);
    ASSERT_EQ(back.size(), ws.size());
    for (size_t k = 0; k + 1 < ws.size(); ++k)
        EXPECT_NEAR(back[k], ws[k], 1e-6 * (1 + std::fabs(ws[k]))) << k;
    // The bias absorbs Σ w_k μ_k in float: compare it in score units.
    EXPECT_NEAR(back.back() * 100.0, ws.back() * 100.0, 1e-3 * (1 + std::fabs(ws.back() * 100.0)));
}

TEST(Ssvm, WarmStartEvaluatesTheStartModelFirstAndSmallCStaysNearIt) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    LinearLearnerParams lp;
    lp.c_grid = {0.125, 8};
    lp.max_negatives = 2000;
    lp.nthreads = 1;
    auto lr = train_logreg_f1(train, valid, lp);
    LinearModel w0;
    ASSERT_TRUE(lr->linear(&w0));
    w0.b -= lr->threshold;

    SsvmParams p = quick(4);
    p.init = &w0;
    const SsvmResult r = train_ssvm(train, valid, p);
    ASSERT_EQ(r.history.size(), 4u);
    // Iteration 0 is the start model (up to the float round trip through
    // standardised space): its validation counts are the start's.
    const Counts start = evaluate_linear(valid, w0, 0.0f, M_PI / 6, 1);
    const Counts it0 = r.history[0].valid;
    EXPECT_NEAR(it0.f1(), start.f1(), 0.02);
    EXPECT_NEAR(static_cast<double>(it0.predicted), static_cast<double>(start.predicted),
                0.02 * static_cast<double>(start.predicted) + 2);
    // Selection can only match or beat the start on the validation scenes.
    EXPECT_GE(r.history[r.best].valid.f1(), it0.f1());

    // With a tiny C the regulariser keeps w at w₀: ‖w − w₀‖ ≤ C·max‖g‖,
    // so every later model predicts like the start.
    p.c = 1e-9;
    const SsvmResult tiny = train_ssvm(train, valid, p);
    for (const SsvmIteration &it : tiny.history) {
        EXPECT_LT(it.norm, 1e-4);
        EXPECT_NEAR(it.valid.f1(), it0.f1(), 0.02);
    }
}

TEST(Ssvm, LearnsTheSeatsOnTheSmallScenes) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    const SsvmResult r = train_ssvm(train, valid, quick(30));
    // Predicting every cell positive: recall 1, precision the base rate.
    const LinearModel all{std::vector<float>(train.dims(), 0.0f), 1.0f};
    const Counts base = evaluate_linear(valid, all, 0.0f, M_PI / 6, 1);
    EXPECT_GT(r.history[r.best].valid.f1(), std::max(3 * base.f1(), base.f1() + 0.05)) << "all-positive "
                                                                                          << base.f1();
}

TEST(SsvmCv, RoundRobinFoldsPartitionTheScenes) {
    const auto f = round_robin_folds(7, 3);
    ASSERT_EQ(f.size(), 3u);
    EXPECT_EQ(f[0], (std::vector<size_t>{0, 3, 6}));
    EXPECT_EQ(f[1], (std::vector<size_t>{1, 4}));
    EXPECT_EQ(f[2], (std::vector<size_t>{2, 5}));
}

TEST(SsvmCv, PoolsTheHeldOutFoldsAndKeepsTheBestC) {
    const Dataset d = world().dataset(0, 4);
    std::vector<std::string> log;
    const SsvmCvResult r = select_ssvm_c(d, 2, {1e-9, 1.0}, quick(5), [&](const std::string &m) { log.push_back(m); });
    ASSERT_EQ(r.points.size(), 2u);
    EXPECT_EQ(log.size(), 2u * 3u); // a line per fold and per C
    for (const SsvmCvPoint &pt : r.points) {
        ASSERT_EQ(pt.folds.size(), 2u);
        Counts sum;
        for (const SsvmCvFold &f : pt.folds) {
            sum += f.held_out;
            EXPECT_EQ(f.iterations, 5);
            EXPECT_GE(f.iteration, 0);
            EXPECT_LT(f.iteration, 5);
        }
        EXPECT_EQ(sum.truth, pt.pooled.truth);
        EXPECT_EQ(sum.tp, pt.pooled.tp);
        EXPECT_EQ(sum.truth, d.positives() > 0 ? pt.pooled.truth : 0u);
    }
    for (const SsvmCvPoint &pt : r.points)
        EXPECT_LE(pt.f1(), r.points[r.best].f1());
    // A vanishing C keeps w at 0 (the collapse the slack shows): every
    // fold's slack is the full loss and ‖w‖ is nil.
    for (const SsvmCvFold &f : r.points[0].folds) {
        EXPECT_LT(f.norm, 1e-6);
        EXPECT_TRUE(f.slack_ever_positive);
    }
}

TEST(SsvmCv, RefusesBadFoldsAndNoC) {
    const Dataset d = world().dataset(0, 3);
    EXPECT_THROW(select_ssvm_c(d, 1, {1.0}, quick(2)), afm::Error);
    EXPECT_THROW(select_ssvm_c(d, 4, {1.0}, quick(2)), afm::Error);
    EXPECT_THROW(select_ssvm_c(d, 2, {}, quick(2)), afm::Error);
}
