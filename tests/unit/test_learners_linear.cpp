// The liblinear learners and Platt scaling: on small seat scenes with region
// labels (the pattern of test_labels.cpp), every learner trains, is
// deterministic and beats the trivial all-positive baseline; logreg-f1's
// tuned threshold is no worse on validation than 0; Platt's fit matches a
// brute-force minimisation of the same likelihood.
#include "learn/liblinear_learners.h"
#include "learn/liblinear_problem.h"
#include "learn/metrics.h"
#include "learn/platt.h"
#include "learn/ssvm.h"

#include "afm/labels.h"
#include "afm/score.h"
#include "common/internal.h"

#include "label_fixtures.h"
#include "learn_fixtures.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace afm::learn;
using fixtures::Labels;
using fixtures::rect;
using fixtures::seated;

namespace {

// The seat rooms (learn_fixtures.h) as datasets of the internal interface.
struct World : fixtures::SeatRooms {
    Dataset dataset(size_t from, size_t to) const {
        Dataset d(sk, &g, nullptr);
        for (size_t i = from; i < to; ++i)
            d.add(scenes[i].get(), labels[i].get(), "scene-" + std::to_string(i));
        return d;
    }
};

// Built once for the whole file: three training scenes and one validation
// scene, seats in different places.
const World &world() {
    static World *w = [] {
        World *x = new World;
        x->add_four();
        return x;
    }();
    return *w;
}

LinearLearnerParams quick() {
    LinearLearnerParams p;
    p.c_grid = {std::ldexp(1.0, -3), std::ldexp(1.0, 3)};
    p.z_grid = {0.5, 1, 2, 4};
    p.max_negatives = 2000;
    p.seed = 7;
    p.nthreads = 1;
    return p;
}

Counts evaluate_at(const Classifier &c, const Dataset &d, float threshold) {
    Counts k;
    std::vector<float> s;
    for (size_t i = 0; i < d.size(); ++i) {
        s.resize(d.scene(i).count());
        c.score_scene(d, i, s.data(), 1);
        int dims[4];
        afm_pose_iter_dims(d.scene(i).it.get(), dims, nullptr);
        k += evaluate(dims, s.data(), d.scene(i).positive.data(), threshold, M_PI / 6);
    }
    return k;
}

class LearnLinearLearners : public ::testing::TestWithParam<std::string> {};

} // namespace

TEST(LearnLinearData, ScenesHavePositivesAndNegatives) {
    const Dataset d = world().dataset(0, 4);
    for (size_t i = 0; i < d.size(); ++i) {
        EXPECT_GT(d.scene(i).positives.size(), 0u) << i;
        EXPECT_LT(d.scene(i).positives.size(), d.scene(i).count() / 20) << i;
    }
}

TEST(LearnLinearData, DrawSampleIsDeterministicForASeed) {
    const Dataset d = world().dataset(0, 2);
    const Sample a = draw_sample(d, 200, 3), b = draw_sample(d, 200, 3), c = draw_sample(d, 200, 4);
    ASSERT_EQ(a.rows(), d.positives() + 200);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_NE(a.x, c.x) << "another seed, other negatives";
    size_t pos = 0;
    for (int8_t y : a.y)
        pos += y > 0;
    EXPECT_EQ(pos, d.positives());
    EXPECT_EQ(a.negatives_total, static_cast<double>(d.poses() - d.positives()));
}

TEST(LearnLinearData, SampleRowsAreDeterministicDistinctAndPositivesFirst) {
    const Dataset d = world().dataset(0, 3);
    uint64_t total = 0;
    const auto a = sample_rows(d, 500, 11, &total), b = sample_rows(d, 500, 11), c = sample_rows(d, 500, 12);
    EXPECT_EQ(total, d.poses() - d.positives());
    ASSERT_EQ(a.size(), d.positives() + 500);
    ASSERT_EQ(b.size(), a.size());
    bool same = true, differ = false;
    for (size_t i = 0; i < a.size(); ++i) {
        same = same && a[i].scene == b[i].scene && a[i].index == b[i].index;
        differ = differ || a[i].scene != c[i].scene || a[i].index != c[i].index;
        EXPECT_EQ(a[i].y, i < d.positives() ? 1 : -1) << i;
        EXPECT_EQ(a[i].y > 0, d.scene(a[i].scene).positive[a[i].index] == 1) << i;
        if (i > d.positives()) {
            EXPECT_LT(std::make_pair(a[i - 1].scene, a[i - 1].index), std::make_pair(a[i].scene, a[i].index));
        }
    }
    EXPECT_TRUE(same);
    EXPECT_TRUE(differ);
    // Asking for more negatives than there are takes them all.
    EXPECT_EQ(sample_rows(d, d.poses(), 1).size(), d.poses());
}

// The sparse rows hold exactly the non-zero scaled features and the bias.
TEST(LearnLinearData, SparseRowsMatchDenseFeatures) {
    const Dataset d = world().dataset(0, 1);
    const auto rows = sample_rows(d, 40, 1);
    const std::vector<double> scale = feature_scale(d);
    SparseProblem sp(d, rows, scale, 10.0);
    ASSERT_EQ(sp.rows(), rows.size());
    std::vector<float> x(d.dims());
    std::vector<double> e(d.dims() + 1);
    for (size_t r = 0; r < rows.size(); ++r) {
        d.features(rows[r].scene, rows[r].index, x.data());
        double want = 0;
        for (int k = 0; k < d.dims(); ++k) {
            e[k] = std::sin(0.37 * k + 1.0); // a dense probe vector
            want += e[k] * x[k] / scale[k];
        }
        e[d.dims()] = 0.5;
        want += 0.5 * 10.0;
        EXPECT_NEAR(sp.dot(r, e.data()), want, 1e-9 * (1 + std::fabs(want))) << r;
    }
    EXPECT_LT(sp.nonzeros(), rows.size() * static_cast<uint64_t>(d.dims()));
}

// The model liblinear returns, mapped to raw features, scores a pose as the
// scaled-space weights score its sparse row.
TEST(LearnLinearData, RawModelScoresLikeTheScaledModel) {
    const Dataset d = world().dataset(0, 1);
    const auto rows = sample_rows(d, 300, 1);
    const std::vector<double> scale = feature_scale(d);
    SparseProblem sp(d, rows, scale, 10.0);
    LinearTrainOptions o;
    o.c = 0.5;
    const std::vector<double> w = train_liblinear(sp, o);
    const LinearModel m = scaled_to_raw(w, scale, 10.0);
    std::vector<float> x(d.dims());
    for (size_t r = 0; r < rows.size(); r += 17) {
        d.features(rows[r].scene, rows[r].index, x.data());
        const double raw = afm_score_features(m.w.data(), m.b, x.data(), d.dims());
        EXPECT_NEAR(raw, sp.dot(r, w.data()), 1e-3 * (1 + std::fabs(raw))) << r;
    }
}

TEST_P(LearnLinearLearners, TrainsDeterministicallyAndBeatsAllPositive) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    const LinearLearnerParams p = quick();
    LinearLearnerReport r1, r2;
    auto a = train_linear_learner(GetParam(), train, valid, p, &r1);
    auto b = train_linear_learner(GetParam(), train, valid, p, &r2);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->name(), GetParam());
    LinearModel ma, mb;
    ASSERT_TRUE(a->linear(&ma));
    ASSERT_TRUE(b->linear(&mb));
    EXPECT_EQ(ma.w, mb.w);
    EXPECT_EQ(ma.b, mb.b);
    EXPECT_EQ(a->threshold, b->threshold);
    EXPECT_EQ(r1.c, r2.c);
    EXPECT_GT(r1.rows, r1.positives);
    EXPECT_EQ(r1.positives, train.positives());
    // Predicting every cell positive has recall 1 and the base rate as
    // precision; a trained classifier must do clearly better on its own
    // scenes. (Focused resampling, trained on the positives and the
    // negatives nearest a first hyperplane only, is the weakest here: it
    // never sees the easy negatives of these tiny scenes.)
    const Counts all = evaluate_at(*a, train, -INFINITY), got = evaluate_at(*a, train, a->threshold);
    EXPECT_GT(got.f1(), std::max(3 * all.f1(), all.f1() + 0.02)) << "all-positive F1 " << all.f1();
    EXPECT_GT(got.recall(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(All, LearnLinearLearners,
                         ::testing::Values("svm-undersample", "svm-focused", "zsvm", "svm-cost", "logreg-f1"),
                         [](const ::testing::TestParamInfo<std::string> &i) {
                             std::string s = i.param;
                             for (char &ch : s)
                                 if (ch == '-')
                                     ch = '_';
                             return s;
                         });

TEST(LearnLinearApi, UnknownNameGivesNull) {
    const Dataset d = world().dataset(0, 1);
    EXPECT_EQ(train_linear_learner("svm-magic", d, d, quick()), nullptr);
}

TEST(LearnLinearApi, NoPositivesIsAnError) {
    const World &w = world();
    Dataset d(w.sk, &w.g, nullptr);
    d.add(w.scenes[0].get(), nullptr, "unlabelled");
    EXPECT_THROW(train_svm_cost(d, d, quick()), afm::Error);
}

TEST(LearnLinearApi, SeedChangesTheUndersample) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    LinearLearnerParams p = quick();
    auto a = train_svm_undersample(train, valid, p);
    p.seed = 8;
    auto b = train_svm_undersample(train, valid, p);
    LinearModel ma, mb;
    a->linear(&ma);
    b->linear(&mb);
    EXPECT_NE(ma.w, mb.w);
}

// The plug-in threshold is chosen to maximise validation F1, so it can only
// match or beat threshold 0 there.
TEST(LearnLinearLogreg, TunedThresholdIsNoWorseThanZeroOnValidation) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    std::vector<std::string> log;
    LinearLearnerParams p = quick();
    p.progress = [&log](const std::string &m) { log.push_back(m); };
    LinearLearnerReport rep;
    auto c = train_logreg_f1(train, valid, p, &rep);
    const double tuned = evaluate_at(*c, valid, c->threshold).f1(), zero = evaluate_at(*c, valid, 0.0f).f1();
    EXPECT_GE(tuned + 1e-12, zero);
    EXPECT_NEAR(tuned, rep.select_f1, 1e-12);
    EXPECT_FALSE(log.empty());
}

// zSVM at z = 1 is the plain SVM of the imbalanced data: with only z = 1 on
// the grid it must give that liblinear model, sampled negatives weighted by
// #negatives / #sampled.
TEST(LearnLinearZsvm, UnitZIsThePlainSvm) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    LinearLearnerParams p = quick();
    p.c_grid = {0.5};
    p.z_grid = {1.0};
    auto z = train_zsvm(train, valid, p);
    uint64_t neg_total = 0;
    const auto rows = sample_rows(train, p.max_negatives, p.seed, &neg_total);
    const std::vector<double> scale = feature_scale(train);
    SparseProblem sp(train, rows, scale, p.bias);
    LinearTrainOptions o;
    o.c = 0.5;
    o.weight_neg = static_cast<double>(neg_total) / static_cast<double>(rows.size() - train.positives());
    const LinearModel plain = scaled_to_raw(train_liblinear(sp, o), scale, p.bias);
    LinearModel mz;
    z->linear(&mz);
    EXPECT_EQ(mz.w, plain.w);
    EXPECT_EQ(mz.b, plain.b);
}

// The squared-hinge dual's multipliers recovered by KKT rebuild the primal
// weights: w = Σ α_i y_i x_i with α_i = 2 C_i max(0, 1 − y_i w·x_i), C_i
// the class's cost.
TEST(LearnLinearZsvm, RecoveredMultipliersRebuildTheWeights) {
    const Dataset d = world().dataset(0, 2);
    const auto rows = sample_rows(d, 400, 2);
    const std::vector<double> scale = feature_scale(d);
    SparseProblem sp(d, rows, scale, 10.0);
    LinearTrainOptions o;
    o.c = 0.25;
    o.weight_neg = 3;
    o.eps = 1e-6; // near the optimum, where the identity is exact
    const std::vector<double> w = train_liblinear(sp, o);
    std::vector<double> back(w.size(), 0.0);
    for (size_t r = 0; r < sp.rows(); ++r) {
        const double ci = o.c * (sp.label(r) > 0 ? o.weight_pos : o.weight_neg);
        const double a = 2 * ci * std::max(0.0, 1 - sp.label(r) * sp.dot(r, w.data()));
        sp.axpy(r, a * sp.label(r), back.data());
    }
    double num = 0, den = 0;
    for (size_t k = 0; k < w.size(); ++k) {
        num += (back[k] - w[k]) * (back[k] - w[k]);
        den += w[k] * w[k];
    }
    EXPECT_LT(std::sqrt(num / den), 1e-3);
}

namespace {

struct PlattData {
    std::vector<float> s;
    std::vector<int8_t> y;
};

PlattData platt_data(unsigned seed, size_t n) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g(0.0f, 1.0f);
    PlattData d;
    for (size_t i = 0; i < n; ++i) {
        const bool pos = i % 3 == 0;
        d.s.push_back(g(rng) + (pos ? 1.2f : -0.8f));
        d.y.push_back(pos ? 1 : -1);
    }
    return d;
}

} // namespace

// Against brute force: a coarse grid over (A, B), then finer grids around
// the best cell; Newton's answer must be as good and close by.
TEST(Platt, MatchesBruteForceMinimum) {
    const PlattData d = platt_data(5, 60);
    const PlattModel m = platt_fit(d.s.data(), d.y.data(), nullptr, d.s.size());
    EXPECT_TRUE(m.converged);
    auto nll = [&](double a, double b) { return platt_objective(a, b, d.s.data(), d.y.data(), nullptr, d.s.size()); };
    double ba = 0, bb = 0, best = nll(0, 0);
    for (double span : {8.0, 0.4, 0.02}) {
        const double ca = ba, cb = bb;
        for (int i = -100; i <= 100; ++i)
            for (int j = -100; j <= 100; ++j) {
                const double a = ca + span * i / 100, b = cb + span * j / 100, v = nll(a, b);
                if (v < best) {
                    best = v;
                    ba = a;
                    bb = b;
                }
            }
    }
    EXPECT_LE(nll(m.a, m.b), best + 1e-9);
    EXPECT_NEAR(m.a, ba, 1e-3);
    EXPECT_NEAR(m.b, bb, 1e-3);
    EXPECT_LT(m.a, 0) << "higher scores are the positives here";
}

TEST(Platt, ProbabilitiesAreMonotoneAndBounded) {
    const PlattData d = platt_data(9, 500);
    const PlattModel m = platt_fit(d.s.data(), d.y.data(), nullptr, d.s.size());
    double prev = -1;
    for (double s = -50; s <= 50; s += 0.25) {
        const double p = m.probability(s);
        EXPECT_GE(p, 0.0);
        EXPECT_LE(p, 1.0);
        EXPECT_GE(p, prev) << s;
        prev = p;
    }
    EXPECT_GT(m.probability(1e6), 0.999);
    EXPECT_LT(m.probability(-1e6), 1e-3);
    EXPECT_TRUE(std::isfinite(m.probability(1e30)));
}

// A weight k on one sample is the same as k copies of it.
TEST(Platt, WeightsActLikeCopies) {
    const PlattData d = platt_data(3, 90);
    PlattData rep = d;
    std::vector<double> w(d.s.size(), 1.0);
    for (size_t i = 0; i < d.s.size(); ++i)
        if (d.y[i] < 0) {
            w[i] = 3.0;
            for (int k = 0; k < 2; ++k) {
                rep.s.push_back(d.s[i]);
                rep.y.push_back(d.y[i]);
            }
        }
    const PlattModel a = platt_fit(d.s.data(), d.y.data(), w.data(), d.s.size());
    const PlattModel b = platt_fit(rep.s.data(), rep.y.data(), nullptr, rep.s.size());
    EXPECT_NEAR(a.a, b.a, 1e-6);
    EXPECT_NEAR(a.b, b.b, 1e-6);
}

TEST(Platt, OneClassGivesTheSmoothedPrior) {
    const std::vector<float> s = {0.1f, 0.5f, -0.3f};
    const std::vector<int8_t> y = {-1, -1, -1};
    const PlattModel m = platt_fit(s.data(), y.data(), nullptr, s.size());
    for (float v : s) {
        EXPECT_TRUE(std::isfinite(m.probability(v)));
        EXPECT_LT(m.probability(v), 0.5);
    }
}

TEST(Platt, FitOnADatasetSeparatesItsPositives) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    auto c = train_svm_cost(train, valid, quick());
    const PlattModel all = platt_fit_dataset(*c, valid, 0, 1), some = platt_fit_dataset(*c, valid, 500, 1);
    EXPECT_LT(all.a, 0);
    EXPECT_LT(some.a, 0);
    // Subsampled negatives, reweighted, give nearly the same calibration.
    EXPECT_NEAR(all.probability(0.0), some.probability(0.0), 0.1);
}
