// The C API for learning (afm/learn.h) on the seat rooms of learn_fixtures.h:
// a trained affordance lands in the model with what inference needs and how
// it was trained, afm_evaluate agrees with what afm_train reported and with
// the saved and reloaded model, and bad input is refused by name.
#include "afm/learn.h"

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
using Set = std::unique_ptr<afm_trainset_t, SetDeleter>;
struct ModelDeleter {
    void operator()(afm_model_t *m) const { afm_model_destroy(m); }
};
using Model = std::unique_ptr<afm_model_t, ModelDeleter>;

const fixtures::SeatRooms &rooms() {
    static fixtures::SeatRooms *r = [] {
        auto *x = new fixtures::SeatRooms;
        x->add_four();
        return x;
    }();
    return *r;
}

// Rooms [from, to) as a set.
Set set_of(size_t from, size_t to) {
    const fixtures::SeatRooms &r = rooms();
    Set s(afm_trainset_create(&r.sk, &r.g));
    EXPECT_NE(s, nullptr) << afm_error_detail();
    for (size_t i = from; i < to; ++i) {
        const std::string name = "seat-" + std::to_string(i);
        EXPECT_EQ(afm_trainset_add(s.get(), r.scenes[i].get(), r.labels[i].get(), name.c_str()), AFM_OK)
            << afm_error_detail();
    }
    return s;
}

void collect(const char *line, void *user) { static_cast<std::vector<std::string> *>(user)->push_back(line); }

bool same_counts(const afm_eval_t &a, const afm_eval_t &b) {
    return a.predicted == b.predicted && a.true_positives == b.true_positives && a.truth == b.truth &&
           a.found == b.found;
}

} // namespace

TEST(LearnApi, TrainedAffordanceHoldsWhatInferenceNeedsAndHowItWasTrained) {
    const Set train = set_of(0, 3), valid = set_of(3, 4);
    EXPECT_EQ(afm_trainset_rooms(train.get()), 3u);
    EXPECT_GT(afm_trainset_positives(train.get()), 0u);
    EXPECT_GT(afm_trainset_poses(train.get()), afm_trainset_positives(train.get()));
    const double cs[] = {0.125, 8.0};
    for (const char *learner : {"logreg-f1", "ssvm"}) {
        SCOPED_TRACE(learner);
        afm_train_params_t p;
        afm_train_params_default(&p);
        p.learner = learner;
        p.c = cs;
        p.n_c = 2;
        p.iterations = 4;
        p.nthreads = 1;
        std::vector<std::string> lines;
        p.progress = collect;
        p.user = &lines;
        Model m(afm_model_create());
        afm_eval_t on_valid;
        ASSERT_EQ(afm_train(train.get(), valid.get(), &p, m.get(), &on_valid), AFM_OK) << afm_error_detail();
        EXPECT_FALSE(lines.empty()) << "progress lines";
        ASSERT_EQ(afm_model_count(m.get()), 1u);
        afm_model_affordance_t a;
        ASSERT_EQ(afm_model_get(m.get(), 0, &a), AFM_OK);
        EXPECT_STREQ(a.skeleton.name, "sitting-test");
        EXPECT_STREQ(a.learner, learner);
        EXPECT_TRUE(a.c == 0.125 || a.c == 8.0) << a.c;
        EXPECT_EQ(a.theta_steps, 8);
        EXPECT_EQ(a.z_levels, 1);
        EXPECT_TRUE(std::isfinite(a.platt_a) && std::isfinite(a.platt_b));
        EXPECT_DOUBLE_EQ(a.valid_f1, on_valid.f1);
        EXPECT_GT(on_valid.f1, 0.0) << "a seat this plain should be found";
        EXPECT_NE(std::string(a.trained_on).find("3 training and 1 validation rooms from seat-0"), std::string::npos)
            << a.trained_on;
        EXPECT_EQ(std::string(a.trained_at).size(), 20u) << a.trained_at; // 2026-12-17T06:00:00Z

        // afm_evaluate on the validation rooms is what afm_train reported,
        // and so is the model saved and loaded back.
        afm_eval_t e;
        ASSERT_EQ(afm_evaluate(m.get(), valid.get(), 2, &e), AFM_OK) << afm_error_detail();
        EXPECT_TRUE(same_counts(e, on_valid));
        EXPECT_DOUBLE_EQ(e.f1, on_valid.f1);
        const std::string path = ::testing::TempDir() + "afm-learn-api-" + learner + ".afm";
        ASSERT_EQ(afm_model_save(m.get(), path.c_str()), AFM_OK) << afm_error_detail();
        afm_model_t *loaded = nullptr;
        ASSERT_EQ(afm_model_load(path.c_str(), &loaded), AFM_OK) << afm_error_detail();
        Model back(loaded);
        afm_eval_t e2;
        ASSERT_EQ(afm_evaluate(back.get(), valid.get(), 1, &e2), AFM_OK);
        EXPECT_TRUE(same_counts(e2, on_valid));
        std::remove(path.c_str());
    }
}

// squares = -1 trains on both feature maps and keeps the one with the better
// validation F1; the model carries its layout, and afm_evaluate scores the
// (layout-free) set with it.
TEST(LearnApi, ChoosingTheFeaturesKeepsTheBetterMapOnValidation) {
    const Set train = set_of(0, 3), valid = set_of(3, 4);
    afm_train_params_t p;
    afm_train_params_default(&p);
    p.learner = "logreg-f1";
    const double cs[] = {1.0};
    p.c = cs;
    p.n_c = 1;
    p.nthreads = 1;
    p.squares = -1;
    std::vector<std::string> lines;
    p.progress = collect;
    p.user = &lines;
    Model m(afm_model_create());
    afm_eval_t on_valid;
    ASSERT_EQ(afm_train(train.get(), valid.get(), &p, m.get(), &on_valid), AFM_OK) << afm_error_detail();
    double f1[2] = {-1, -1};
    for (const std::string &l : lines) {
        if (l.rfind("features raw: validation F1 ", 0) == 0)
            f1[0] = std::stod(l.substr(l.rfind(' ') + 1));
        if (l.rfind("features with squares: validation F1 ", 0) == 0)
            f1[1] = std::stod(l.substr(l.rfind(' ') + 1));
    }
    ASSERT_GE(f1[0], 0.0) << "no line for the raw features";
    ASSERT_GE(f1[1], 0.0) << "no line for the squares";
    afm_model_affordance_t a;
    ASSERT_EQ(afm_model_get(m.get(), 0, &a), AFM_OK);
    EXPECT_EQ(a.layout.squares, f1[1] > f1[0] ? 1 : 0) << f1[0] << " " << f1[1];
    EXPECT_EQ(a.layout.n_features, a.layout.squares ? 6045 : 3030);
    EXPECT_NEAR(on_valid.f1, std::max(f1[0], f1[1]), 5e-4); // the lines print three digits
    afm_eval_t e;
    ASSERT_EQ(afm_evaluate(m.get(), valid.get(), 1, &e), AFM_OK) << afm_error_detail();
    EXPECT_TRUE(same_counts(e, on_valid));
    // Forced to the squares, the model holds them and evaluates the same way.
    p.squares = 1;
    p.progress = nullptr;
    Model sq(afm_model_create());
    ASSERT_EQ(afm_train(train.get(), valid.get(), &p, sq.get(), &on_valid), AFM_OK) << afm_error_detail();
    ASSERT_EQ(afm_model_get(sq.get(), 0, &a), AFM_OK);
    EXPECT_EQ(a.layout.squares, 1);
    ASSERT_EQ(afm_evaluate(sq.get(), valid.get(), 1, &e), AFM_OK) << afm_error_detail();
    EXPECT_TRUE(same_counts(e, on_valid));
}

TEST(LearnApi, BadInputIsRefusedByName) {
    const fixtures::SeatRooms &r = rooms();
    const Set train = set_of(0, 3), valid = set_of(3, 4);
    Model m(afm_model_create());
    afm_train_params_t p;
    afm_train_params_default(&p);
    const auto refused = [&](const afm_train_params_t &q, const char *what) {
        EXPECT_EQ(afm_train(train.get(), valid.get(), &q, m.get(), nullptr), AFM_EINVAL) << what;
        EXPECT_NE(std::string(afm_error_detail()).find(what), std::string::npos) << afm_error_detail();
    };
    afm_train_params_t q = p;
    q.learner = "nope";
    refused(q, "unknown learner 'nope'");
    q = p;
    q.n_c = 2;
    refused(q, "no array");
    const double bad_c[] = {1.0, -1.0};
    q = p;
    q.c = bad_c;
    q.n_c = 2;
    refused(q, "positive");
    q = p;
    q.learner = "logreg-f1";
    q.ssvm_init = "logreg-f1";
    refused(q, "for the ssvm learner");
    q = p;
    q.squares = 2;
    refused(q, "squares is -1 (choose), 0 or 1, got 2");
    q = p;
    q.ssvm_init = "nb-kde";
    refused(q, "linear baseline");
    q = p;
    q.ssvm_cv = 1;
    refused(q, "ssvm_cv");
    q = p;
    q.iterations = 0;
    refused(q, "iterations");
    EXPECT_EQ(afm_model_count(m.get()), 0u) << "nothing trained, nothing added";

    // Sets of another affordance, or without positives.
    afm_skeleton_t other = r.sk;
    std::snprintf(other.name, sizeof other.name, "standing-test");
    Set wrong(afm_trainset_create(&other, &r.g));
    EXPECT_EQ(afm_train(train.get(), wrong.get(), &p, m.get(), nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_train(wrong.get(), nullptr, &p, m.get(), nullptr), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("no positive pose"), std::string::npos) << afm_error_detail();

    // A region grid, NULLs, and labels expanded for a floor elsewhere.
    afm_pose_grid_t region = r.g;
    region.region_min[0] = region.region_min[1] = 0;
    region.region_max[0] = region.region_max[1] = 1;
    EXPECT_EQ(afm_trainset_create(&r.sk, &region), nullptr);
    EXPECT_EQ(afm_trainset_create(nullptr, nullptr), nullptr);
    afm_skeleton_t taller = r.sk; // its torso levels are not those the labels were expanded on
    taller.torso_height += 0.5f;
    Set lifted(afm_trainset_create(&taller, &r.g));
    EXPECT_EQ(afm_trainset_add(lifted.get(), r.scenes[0].get(), r.labels[0].get(), "seat-0"), AFM_EMISMATCH);
    EXPECT_EQ(afm_trainset_add(nullptr, r.scenes[0].get(), r.labels[0].get(), nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_train(nullptr, nullptr, &p, m.get(), nullptr), AFM_EINVAL);

    // Evaluation: an affordance the model lacks, and a model on another grid.
    afm_eval_t e;
    EXPECT_EQ(afm_evaluate(m.get(), valid.get(), 1, &e), AFM_ENOTFOUND);
    p.learner = "logreg-f1";
    ASSERT_EQ(afm_train(train.get(), valid.get(), &p, m.get(), nullptr), AFM_OK) << afm_error_detail();
    EXPECT_EQ(afm_evaluate(m.get(), valid.get(), 1, &e), AFM_OK);
    Set other_grid(afm_trainset_create(&r.sk, nullptr));
    EXPECT_EQ(afm_evaluate(m.get(), other_grid.get(), 1, &e), AFM_EMISMATCH);
    EXPECT_EQ(afm_evaluate(m.get(), valid.get(), 1, nullptr), AFM_EINVAL);
}
