// Any learner as a classifier (afm/learn.h) on the seat rooms of
// learn_fixtures.h: a linear one counts as the model afm_train makes of the
// same training, naive Bayes trains here though a model cannot hold it, the
// S-SVM reports every iteration and the one it kept, the sweep's imbalance
// reaches the learner, and what does not fit is refused.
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
using Set = std::unique_ptr<afm_trainset_t, SetDeleter>;
struct ClassifierDeleter {
    void operator()(afm_classifier_t *c) const { afm_classifier_destroy(c); }
};
using Classifier = std::unique_ptr<afm_classifier_t, ClassifierDeleter>;

const fixtures::SeatRooms &rooms() {
    static fixtures::SeatRooms *r = [] {
        auto *x = new fixtures::SeatRooms;
        x->add_four();
        return x;
    }();
    return *r;
}

Set set_of(size_t from, size_t to, const afm_pose_grid_t *g = nullptr) {
    const fixtures::SeatRooms &r = rooms();
    Set s(afm_trainset_create(&r.sk, g ? g : &r.g));
    for (size_t i = from; i < to; ++i)
        EXPECT_EQ(afm_trainset_add(s.get(), r.scenes[i].get(), r.labels[i].get(), nullptr), AFM_OK);
    return s;
}

Classifier train(const afm_trainset_t *tr, const afm_trainset_t *va, const afm_train_params_t &p,
                 afm_train_report_t *rep = nullptr) {
    afm_classifier_t *c = nullptr;
    EXPECT_EQ(afm_classifier_train(tr, va, &p, &c, rep), AFM_OK) << afm_error_detail();
    return Classifier(c);
}

void expect_same_counts(const afm_eval_t &a, const afm_eval_t &b) {
    EXPECT_EQ(a.predicted, b.predicted);
    EXPECT_EQ(a.true_positives, b.true_positives);
    EXPECT_EQ(a.truth, b.truth);
    EXPECT_EQ(a.found, b.found);
    EXPECT_EQ(a.cells, b.cells);
    EXPECT_EQ(a.f1, b.f1);
}

struct Iterations {
    std::vector<afm_train_iteration_t> seen;
};
void record(const afm_train_iteration_t *it, void *user) { static_cast<Iterations *>(user)->seen.push_back(*it); }

} // namespace

TEST(ClassifierApi, ALinearOneCountsAsTheModelOfTheSameTraining) {
    Set tr = set_of(0, 3), va = set_of(3, 4), all = set_of(0, 4);
    afm_train_params_t p;
    afm_train_params_default(&p);
    p.learner = "logreg-f1";
    const double c = 1;
    p.c = &c;
    p.n_c = 1;
    afm_train_report_t rep;
    Classifier k = train(tr.get(), va.get(), p, &rep);
    ASSERT_NE(k, nullptr);
    EXPECT_STREQ(afm_classifier_learner(k.get()), "logreg-f1");
    EXPECT_EQ(rep.c, 1);
    EXPECT_EQ(rep.ssvm_iteration, -1);
    EXPECT_GT(rep.rows, rep.positives);
    afm_model_t *model = afm_model_create();
    ASSERT_EQ(afm_train(tr.get(), va.get(), &p, model, nullptr), AFM_OK) << afm_error_detail();
    afm_model_affordance_t a;
    ASSERT_EQ(afm_model_get(model, 0, &a), AFM_OK);
    EXPECT_EQ(afm_classifier_threshold(k.get()), a.threshold);
    afm_eval_t from_model, from_classifier;
    ASSERT_EQ(afm_evaluate(model, all.get(), 1, &from_model), AFM_OK);
    ASSERT_EQ(afm_classifier_evaluate(k.get(), all.get(), 1, &from_classifier), AFM_OK);
    expect_same_counts(from_classifier, from_model);
    afm_model_destroy(model);
    // The threshold is the classifier's to move.
    ASSERT_EQ(afm_classifier_set_threshold(k.get(), -1e30f), AFM_OK);
    afm_eval_t everything;
    ASSERT_EQ(afm_classifier_evaluate(k.get(), all.get(), 1, &everything), AFM_OK);
    EXPECT_EQ(everything.predicted, everything.cells);
    EXPECT_EQ(afm_classifier_set_threshold(k.get(), NAN), AFM_EINVAL);
}

TEST(ClassifierApi, NaiveBayesTrainsThoughAModelCannotHoldIt) {
    Set tr = set_of(0, 3), va = set_of(3, 4);
    afm_train_params_t p;
    afm_train_params_default(&p);
    p.learner = "nb-gauss";
    afm_model_t *model = afm_model_create();
    EXPECT_EQ(afm_train(tr.get(), va.get(), &p, model, nullptr), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("unknown learner 'nb-gauss'"), std::string::npos);
    afm_model_destroy(model);
    afm_train_report_t rep;
    Classifier k = train(tr.get(), va.get(), p, &rep);
    ASSERT_NE(k, nullptr);
    EXPECT_EQ(rep.c, 0);
    EXPECT_EQ(rep.positives, afm_trainset_positives(tr.get()));
    EXPECT_EQ(rep.rows, rep.positives + 10000); // the sample it asks for
    afm_eval_t e;
    ASSERT_EQ(afm_classifier_evaluate(k.get(), va.get(), 1, &e), AFM_OK);
    EXPECT_GT(e.true_positives, 0u);
}

TEST(ClassifierApi, TheSsvmReportsEveryIterationAndTheOneItKept) {
    Set tr = set_of(0, 3), va = set_of(3, 4);
    afm_train_params_t p;
    afm_train_params_default(&p);
    p.iterations = 4;
    const double cs[2] = {0.5, 4};
    p.c = cs;
    p.n_c = 2;
    Iterations its;
    p.iteration = record;
    p.user = &its;
    p.monitor = va.get(); // the validation rooms again: the monitor must agree with them
    afm_train_report_t rep;
    Classifier k = train(tr.get(), va.get(), p, &rep);
    ASSERT_NE(k, nullptr);
    ASSERT_FALSE(its.seen.empty());
    int kept_at_chosen = -1;
    for (size_t i = 0; i < its.seen.size(); ++i) {
        const afm_train_iteration_t &it = its.seen[i];
        const bool first = i == 0 || its.seen[i - 1].c != it.c;
        EXPECT_EQ(it.iteration, first ? 0 : its.seen[i - 1].iteration + 1);
        EXPECT_LE(it.kept, it.iteration);
        EXPECT_EQ(it.squares, 0);
        expect_same_counts(it.monitor, it.valid);
        // kept is the first iteration of the best validation F1 so far.
        const size_t run = i - static_cast<size_t>(it.iteration);
        size_t best = run;
        for (size_t j = run; j <= i; ++j)
            if (its.seen[j].valid.f1 > its.seen[best].valid.f1)
                best = j;
        EXPECT_EQ(it.kept, static_cast<int>(best - run));
        if (it.c == rep.c)
            kept_at_chosen = it.kept;
    }
    EXPECT_EQ(rep.ssvm_iteration, kept_at_chosen);
    EXPECT_TRUE(rep.c == 0.5 || rep.c == 4);
    EXPECT_TRUE(std::isnan(rep.f1_raw) && std::isnan(rep.f1_squares)); // one map: nothing compared
}

TEST(ClassifierApi, TheSweepsImbalanceReachesTheLearner) {
    Set tr = set_of(0, 3), va = set_of(3, 4);
    afm_train_params_t p;
    afm_train_params_default(&p);
    p.learner = "svm-undersample";
    const double c = 1;
    p.c = &c;
    p.n_c = 1;
    p.imbalance = 2;
    afm_train_report_t rep;
    Classifier k = train(tr.get(), va.get(), p, &rep);
    ASSERT_NE(k, nullptr);
    EXPECT_EQ(rep.rows, 3 * rep.positives);
    EXPECT_DOUBLE_EQ(rep.imbalance, 2.0);
    p.learner = "nb-gauss";
    p.max_negatives = 100;
    Classifier nb = train(tr.get(), va.get(), p, &rep);
    ASSERT_NE(nb, nullptr);
    EXPECT_EQ(rep.rows, rep.positives + std::min<uint64_t>(100, 2 * rep.positives));
}

TEST(ClassifierApi, WhatDoesNotFitIsRefused) {
    Set tr = set_of(0, 3), va = set_of(3, 4);
    afm_classifier_t *c = reinterpret_cast<afm_classifier_t *>(&tr); // must stay untouched
    afm_train_params_t p;
    afm_train_params_default(&p);
    p.imbalance = 2; // not for the S-SVM
    EXPECT_EQ(afm_classifier_train(tr.get(), va.get(), &p, &c, nullptr), AFM_EINVAL);
    EXPECT_EQ(c, reinterpret_cast<afm_classifier_t *>(&tr));
    afm_train_params_default(&p);
    p.learner = "logreg-f1";
    p.monitor = va.get(); // for the S-SVM only
    EXPECT_EQ(afm_classifier_train(tr.get(), va.get(), &p, &c, nullptr), AFM_EINVAL);
    p.monitor = nullptr;
    p.imbalance = -1;
    EXPECT_EQ(afm_classifier_train(tr.get(), va.get(), &p, &c, nullptr), AFM_EINVAL);
    p.imbalance = 0;
    Classifier k = train(tr.get(), va.get(), p);
    afm_pose_grid_t g = rooms().g;
    g.theta_steps = 4;
    Set other(afm_trainset_create(&rooms().sk, &g));
    afm_eval_t e;
    EXPECT_EQ(afm_classifier_evaluate(k.get(), other.get(), 1, &e), AFM_EMISMATCH);
    EXPECT_EQ(afm_classifier_evaluate(nullptr, va.get(), 1, &e), AFM_EINVAL);
    EXPECT_EQ(afm_classifier_learner(nullptr), nullptr);
    afm_classifier_destroy(nullptr);
}
