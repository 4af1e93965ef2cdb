// The protocol on one room's scores (afm/learn.h) on the seat rooms of
// learn_fixtures.h: each room scored, masked and counted by hand, pooled
// with afm_eval_add, equals afm_evaluate on the whole set; the mask marks
// exactly the labelled poses; pooling recomputes the ratios; and poses
// against unseen space are dropped only where a view left some.
#include "afm/afm.h"

#include "learn_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace {

struct SetDeleter {
    void operator()(afm_trainset_t *s) const { afm_trainset_destroy(s); }
};
struct ModelDeleter {
    void operator()(afm_model_t *m) const { afm_model_destroy(m); }
};
struct IterDeleter {
    void operator()(afm_pose_iter_t *it) const { afm_pose_iter_destroy(it); }
};
using Iter = std::unique_ptr<afm_pose_iter_t, IterDeleter>;

const fixtures::SeatRooms &rooms() {
    static fixtures::SeatRooms *r = [] {
        auto *x = new fixtures::SeatRooms;
        x->add_four();
        return x;
    }();
    return *r;
}

void expect_same(const afm_eval_t &a, const afm_eval_t &b) {
    EXPECT_EQ(a.predicted, b.predicted);
    EXPECT_EQ(a.true_positives, b.true_positives);
    EXPECT_EQ(a.truth, b.truth);
    EXPECT_EQ(a.found, b.found);
    EXPECT_EQ(a.cells, b.cells);
    EXPECT_EQ(a.true_negatives, b.true_negatives);
    EXPECT_EQ(a.precision, b.precision);
    EXPECT_EQ(a.recall, b.recall);
    EXPECT_EQ(a.f1, b.f1);
    EXPECT_EQ(a.accuracy, b.accuracy);
}

} // namespace

TEST(EvalApi, OneRoomAtATimePoolsToAfmEvaluate) {
    const fixtures::SeatRooms &r = rooms();
    std::unique_ptr<afm_trainset_t, SetDeleter> train(afm_trainset_create(&r.sk, &r.g));
    std::unique_ptr<afm_trainset_t, SetDeleter> all(afm_trainset_create(&r.sk, &r.g));
    for (size_t i = 0; i < r.scenes.size(); ++i) {
        if (i < 3) {
            ASSERT_EQ(afm_trainset_add(train.get(), r.scenes[i].get(), r.labels[i].get(), nullptr), AFM_OK);
        }
        ASSERT_EQ(afm_trainset_add(all.get(), r.scenes[i].get(), r.labels[i].get(), nullptr), AFM_OK);
    }
    afm_train_params_t p;
    afm_train_params_default(&p);
    p.learner = "logreg-f1";
    const double c = 1;
    p.c = &c;
    p.n_c = 1;
    std::unique_ptr<afm_model_t, ModelDeleter> model(afm_model_create());
    ASSERT_EQ(afm_train(train.get(), nullptr, &p, model.get(), nullptr), AFM_OK) << afm_error_detail();
    afm_model_affordance_t a;
    ASSERT_EQ(afm_model_get(model.get(), 0, &a), AFM_OK);
    afm_eval_t want;
    ASSERT_EQ(afm_evaluate(model.get(), all.get(), 1, &want), AFM_OK) << afm_error_detail();
    ASSERT_GT(want.true_positives, 0u);
    ASSERT_GT(want.predicted, want.true_positives); // something to tell apart

    afm_eval_t pooled{};
    for (size_t i = 0; i < r.scenes.size(); ++i) {
        Iter it(afm_pose_iter_create(r.scenes[i].get(), &r.sk, &a.layout, &r.g));
        ASSERT_NE(it, nullptr);
        const uint64_t n = afm_pose_iter_count(it.get());
        std::vector<uint8_t> positive(n), ignore(n);
        ASSERT_EQ(afm_labels_pose_mask(r.labels[i].get(), r.sk.name, it.get(), positive.data(), ignore.data()), AFM_OK);
        std::vector<float> scores(n);
        ASSERT_EQ(afm_score_poses(it.get(), a.weights, a.bias, 1, scores.data()), AFM_OK);
        ASSERT_EQ(afm_score_drop_unseen(it.get(), scores.data(), nullptr), AFM_OK);
        afm_eval_t room, without_ignore;
        ASSERT_EQ(afm_eval_scores(it.get(), scores.data(), positive.data(), ignore.data(), a.threshold, &room), AFM_OK);
        ASSERT_EQ(afm_eval_scores(it.get(), scores.data(), positive.data(), nullptr, a.threshold, &without_ignore),
                  AFM_OK);
        expect_same(room, without_ignore); // no don't-care label here
        int dims[4];
        afm_pose_iter_dims(it.get(), dims, nullptr);
        EXPECT_EQ(room.cells, static_cast<uint64_t>(dims[0]) * dims[1] * dims[3]); // (x, y, θ) cells
        afm_eval_add(&pooled, &room);
    }
    expect_same(pooled, want);
}

TEST(EvalApi, TheMaskMarksExactlyTheLabelledPoses) {
    const fixtures::SeatRooms &r = rooms();
    Iter it(afm_pose_iter_create(r.scenes[0].get(), &r.sk, nullptr, &r.g));
    ASSERT_NE(it, nullptr);
    const uint64_t n = afm_pose_iter_count(it.get());
    std::vector<uint8_t> positive(n, 7), ignore(n, 7);
    ASSERT_EQ(afm_labels_pose_mask(r.labels[0].get(), r.sk.name, it.get(), positive.data(), ignore.data()), AFM_OK);
    const afm_pose_t *poses = nullptr;
    size_t np = 0;
    ASSERT_EQ(afm_labels_poses(r.labels[0].get(), r.sk.name, &poses, &np), AFM_OK);
    ASSERT_GT(np, 0u);
    size_t marked = 0;
    for (uint64_t i = 0; i < n; ++i) {
        ASSERT_LE(positive[i], 1);
        ASSERT_EQ(ignore[i], 0);
        marked += positive[i];
    }
    EXPECT_EQ(marked, np);
    for (size_t k = 0; k < np; ++k) {
        uint64_t idx;
        ASSERT_EQ(afm_pose_iter_index_of(it.get(), &poses[k], &idx), AFM_OK);
        EXPECT_EQ(positive[idx], 1);
    }
    // Another affordance has no positive pose here.
    ASSERT_EQ(afm_labels_pose_mask(r.labels[0].get(), "flying", it.get(), positive.data(), nullptr), AFM_OK);
    for (uint64_t i = 0; i < n; ++i)
        ASSERT_EQ(positive[i], 0);

    // A grid over a corner away from the seat does not hold the labelled
    // poses: refused, and the arrays stay as they were.
    afm_pose_grid_t g7 = r.g;
    g7.region_min[0] = 2.5, g7.region_min[1] = 1.5, g7.region_max[0] = 2.9, g7.region_max[1] = 1.9;
    Iter it7(afm_pose_iter_create(r.scenes[0].get(), &r.sk, nullptr, &g7));
    ASSERT_NE(it7, nullptr) << afm_error_detail();
    std::vector<uint8_t> p7(afm_pose_iter_count(it7.get()), 7);
    EXPECT_EQ(afm_labels_pose_mask(r.labels[0].get(), r.sk.name, it7.get(), p7.data(), nullptr), AFM_EMISMATCH);
    EXPECT_NE(std::string(afm_error_detail()).find("not on this pose grid"), std::string::npos);
    for (uint8_t v : p7)
        ASSERT_EQ(v, 7);
    EXPECT_EQ(afm_labels_pose_mask(nullptr, r.sk.name, it.get(), positive.data(), nullptr), AFM_EINVAL);
}

TEST(EvalApi, PoolingAddsCountsAndRecomputesTheRatios) {
    afm_eval_t a{}, b{};
    a.predicted = 10, a.true_positives = 4, a.truth = 8, a.found = 2, a.cells = 100, a.true_negatives = 84;
    b.predicted = 0, b.true_positives = 0, b.truth = 2, b.found = 0, b.cells = 50, b.true_negatives = 48;
    afm_eval_t sum{};
    afm_eval_add(&sum, &a);
    afm_eval_add(&sum, &b);
    EXPECT_EQ(sum.predicted, 10u);
    EXPECT_EQ(sum.truth, 10u);
    EXPECT_EQ(sum.cells, 150u);
    EXPECT_DOUBLE_EQ(sum.precision, 0.4);
    EXPECT_DOUBLE_EQ(sum.recall, 0.2);
    EXPECT_DOUBLE_EQ(sum.f1, 2 * 0.4 * 0.2 / 0.6);
    EXPECT_DOUBLE_EQ(sum.accuracy, 136.0 / 150.0);
    afm_eval_t empty{};
    afm_eval_add(&empty, &empty);
    EXPECT_EQ(empty.f1, 0.0);
    afm_eval_add(nullptr, &a); // no-ops
    afm_eval_add(&sum, nullptr);
    EXPECT_EQ(sum.cells, 150u);
}

TEST(EvalApi, OnlyUnseenSpaceDropsPoses) {
    // A room scanned all round has no unseen space: nothing changes.
    const fixtures::SeatRooms &r = rooms();
    Iter it(afm_pose_iter_create(r.scenes[0].get(), &r.sk, nullptr, &r.g));
    std::vector<float> scores(afm_pose_iter_count(it.get()), 1.5f);
    size_t dropped = 99;
    ASSERT_EQ(afm_score_drop_unseen(it.get(), scores.data(), &dropped), AFM_OK);
    EXPECT_EQ(dropped, 0u);
    for (float s : scores)
        ASSERT_EQ(s, 1.5f);
    // One camera frame leaves much unseen: the poses reaching into it get
    // the unseen score and the others keep theirs.
    afm_synth_params_t sp;
    afm_synth_params_default(&sp);
    sp.seed = 101;
    sp.single_view = 4;
    afm_synth_room_t *room = afm_synth_room_create(&sp);
    ASSERT_NE(room, nullptr) << afm_error_detail();
    afm_scene_t *s = afm_scene_create(afm_synth_room_cloud(room), nullptr);
    ASSERT_NE(s, nullptr) << afm_error_detail();
    ASSERT_NE(afm_scene_unseen(s), nullptr);
    Iter view(afm_pose_iter_create(s, &r.sk, nullptr, &r.g));
    scores.assign(afm_pose_iter_count(view.get()), 1.5f);
    ASSERT_EQ(afm_score_drop_unseen(view.get(), scores.data(), &dropped), AFM_OK);
    EXPECT_GT(dropped, 0u);
    size_t set = 0;
    for (float v : scores) {
        ASSERT_TRUE(v == 1.5f || v == AFM_POSE_UNSEEN_SCORE);
        set += v == AFM_POSE_UNSEEN_SCORE;
    }
    EXPECT_EQ(set, dropped);
    // The same view with its unseen space taken as free drops nothing.
    afm_scene_params_t free_params;
    afm_scene_params_default(&free_params);
    free_params.unseen_unknown = 0;
    afm_scene_t *f = afm_scene_create(afm_synth_room_cloud(room), &free_params);
    ASSERT_NE(f, nullptr) << afm_error_detail();
    Iter free_view(afm_pose_iter_create(f, &r.sk, nullptr, &r.g));
    scores.assign(afm_pose_iter_count(free_view.get()), 1.5f);
    ASSERT_EQ(afm_score_drop_unseen(free_view.get(), scores.data(), &dropped), AFM_OK);
    EXPECT_EQ(dropped, 0u);
    afm_scene_destroy(f);
    EXPECT_EQ(afm_score_drop_unseen(nullptr, scores.data(), nullptr), AFM_EINVAL);
    afm_scene_destroy(s);
    afm_synth_room_destroy(room);
}
