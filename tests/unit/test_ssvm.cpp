// The S-SVM's training record and warm start (learn/ssvm.h) on the small
// seat scenes of test_learners_linear.cpp: one history entry per cutting-
// plane iteration with its curve values (objective, slack, F1s, timings);
// a warm start evaluates its start model first and is pulled back to it by a
// small C; standardised and raw models convert both ways; C chosen by
// cross-validation over scenes pools the held-out folds and keeps the best.
#include "learn/ssvm.h"
#include "learn/ssvm_cv.h"
#include "learn/ssvm_line.h"

#include "learn/linear.h"
#include "learn/liblinear_learners.h"
#include "learn/metrics.h"

#include "afm/labels.h"
#include "common/internal.h"

#include "label_fixtures.h"
#include "learn_fixtures.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace afm::learn;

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

const World &world() {
    static World *w = [] {
        World *x = new World;
        x->add_four();
        return x;
    }();
    return *w;
}

SsvmParams quick(int iterations) {
    SsvmParams p;
    p.max_iterations = iterations;
    p.nthreads = 1;
    p.epsilon = 1e-9; // never converge early: the tests count iterations
    p.line_search = true; // the tests exercise the line search unless they say otherwise
    return p;
}

} // namespace

namespace {

void check_history(bool line_search) {
    SCOPED_TRACE(line_search ? "line search" : "plain");
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    int calls = 0;
    SsvmParams p = quick(6);
    p.line_search = line_search;
    const SsvmResult r = train_ssvm(train, valid, p, [&](const SsvmIteration &it) {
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
        // The objective is the true primal ½‖w − w₀‖² + C·R(w) of the model
        // (C = 1), bounded below by the QP's dual.
        EXPECT_NEAR(it.objective, 0.5 * it.norm * it.norm + it.risk, 1e-9 * (1 + it.objective));
        EXPECT_NEAR(it.gap, it.objective - it.dual, 1e-12);
        EXPECT_GE(it.gap, -1e-6);
        EXPECT_GE(it.lambda, 0.0);
        EXPECT_LE(it.lambda, 1.0);
        EXPECT_GE(it.seconds, last);
        last = it.seconds;
        for (double t : {it.t_score, it.t_argmax, it.t_line, it.t_plane, it.t_qp, it.t_valid})
            EXPECT_GE(t, 0.0);
        EXPECT_LE(it.t_score + it.t_argmax + it.t_line + it.t_plane + it.t_qp + it.t_valid, it.seconds + 1e-6);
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
    if (!line_search) {
        EXPECT_GT(r.history[r.best].valid.f1(), 0.0);
    }
}

} // namespace

TEST(Ssvm, HistoryHasOneRowPerIterationWithItsCurve) {
    for (bool line_search : {true, false})
        check_history(line_search);
}

TEST(Ssvm, LearnsTheSeatsOnTheSmallScenes) {
    // The plain cutting planes; from w = 0 the line search does not leave 0
    // on these scenes in 30 iterations at C = 1 (J(0) = C is their optimum
    // along every QP direction so far), see docs/results.md.
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    SsvmParams p = quick(30);
    p.line_search = false;
    const SsvmResult r = train_ssvm(train, valid, p);
    // Predicting every cell positive: recall 1, precision the base rate.
    const LinearModel all{std::vector<float>(train.dims(), 0.0f), 1.0f};
    const Counts base = evaluate_linear(valid, all, 0.0f, M_PI / 6, 1);
    EXPECT_GT(r.history[r.best].valid.f1(), std::max(3 * base.f1(), base.f1() + 0.05)) << "all-positive "
                                                                                          << base.f1();
}

TEST(Ssvm, WarmStartWithTheLineSearchLowersTheObjectiveOnTheSmallScenes) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    LinearLearnerParams lp;
    lp.c_grid = {0.125, 8};
    lp.max_negatives = 2000;
    lp.nthreads = 1;
    auto lr = train_logreg_f1(train, valid, lp);
    LinearModel w0;
    ASSERT_TRUE(lr->linear(&w0));
    w0.b -= lr->threshold;
    SsvmParams p = quick(15);
    p.c = 100;
    p.init = &w0;
    const SsvmResult r = train_ssvm(train, valid, p);
    EXPECT_LT(r.history.back().objective, 0.5 * r.history.front().objective);
    EXPECT_LT(r.history.back().risk, r.history.front().risk);
    EXPECT_GE(r.history[r.best].valid.f1(), r.history.front().valid.f1());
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

// --- The line search (learn/ssvm_line.h) -------------------------------------

namespace {

// Two models of a short S-SVM run on the seat scenes, as the ends of a line
// w_b + λ d in standardised space, with the scores of w_b and of d.
struct LineFixture {
    Dataset train = world().dataset(0, 3);
    Standardizer z = Standardizer::fit(train);
    std::vector<double> wb, d;
    std::vector<std::vector<float>> sb, sd;
    Line line;

    LineFixture() {
        const SsvmResult r = train_ssvm(train, Dataset(train.skeleton(), nullptr, nullptr), quick(8));
        wb = z.from_raw(r.history[2].model, 100.0);
        const std::vector<double> w1 = z.from_raw(r.history.back().model, 100.0);
        // Twice as far as the later model: the minimum lies inside [0, 1].
        for (size_t k = 0; k < wb.size(); ++k)
            d.push_back(2 * (w1[k] - wb[k]));
        sb = scores_of(wb);
        sd = scores_of(d);
        for (size_t s = 0; s < train.size(); ++s)
            line.add(train.scene(s), sb[s].data(), sd[s].data());
    }
    std::vector<std::vector<float>> scores_of(const std::vector<double> &ws) const {
        const LinearModel m = z.to_raw(ws, 100.0);
        std::vector<std::vector<float>> out(train.size());
        for (size_t s = 0; s < train.size(); ++s) {
            out[s].resize(train.scene(s).count());
            train.score(s, m.w.data(), m.b, out[s].data(), 1);
        }
        return out;
    }
    LineQuadratic quadratic() const { // w₀ = 0
        LineQuadratic q;
        for (size_t k = 0; k < wb.size(); ++k) {
            q.uu += wb[k] * wb[k];
            q.ud += wb[k] * d[k];
            q.dd += d[k] * d[k];
        }
        return q;
    }
};

const LineFixture &line_fixture() {
    static const LineFixture *f = new LineFixture;
    return *f;
}

} // namespace

TEST(SsvmLine, RiskAlongTheLineEqualsTheRiskOfTheRescoredModel) {
    const LineFixture &f = line_fixture();
    for (double lambda : {0.0, 0.13, 0.5, 0.77, 1.0}) {
        const double along = f.line.at(lambda, 1).risk;
        std::vector<double> w(f.wb.size());
        for (size_t k = 0; k < w.size(); ++k)
            w[k] = f.wb[k] + lambda * f.d[k];
        const std::vector<std::vector<float>> s = f.scores_of(w);
        Line at_w;
        for (size_t i = 0; i < f.train.size(); ++i)
            at_w.add(f.train.scene(i), s[i].data(), nullptr);
        // Scores differ only by float rounding (s_b + λ s_d against w's own).
        EXPECT_NEAR(along, at_w.at(0, 1).risk, 1e-4 * (1 + along)) << lambda;
    }
}

TEST(SsvmLine, RiskSlopeMatchesFiniteDifferences) {
    const LineFixture &f = line_fixture();
    // R is piecewise linear: away from a kink its slope is the difference quotient.
    int agree = 0;
    for (double lambda : {0.1, 0.3, 0.45, 0.6, 0.9}) {
        const RiskAt r = f.line.at(lambda, 1);
        const double h = 1e-6;
        const double fd = (f.line.at(lambda + h, 1).risk - r.risk) / h;
        agree += std::fabs(fd - r.slope) <= 1e-3 * (1 + std::fabs(r.slope));
    }
    EXPECT_GE(agree, 3);
}

TEST(SsvmLine, SearchFindsTheGridMinimumOfTheObjective) {
    const LineFixture &f = line_fixture();
    const LineQuadratic q = f.quadratic();
    for (double c : {0.01, 1.0, 100.0}) {
        double grid_j = INFINITY, grid_l = 0;
        for (int i = 0; i <= 1000; ++i) {
            const double l = i / 1000.0;
            const double j = q.value(l) + c * f.line.at(l, 1).risk;
            if (j < grid_j) {
                grid_j = j;
                grid_l = l;
            }
        }
        const LineMinimum m = minimise_on_line(f.line, q, c, 40, 1, 1e-6);
        const double j0 = q.value(0) + c * f.line.at(0, 1).risk;
        EXPECT_LE(m.evaluations, 40);
        EXPECT_NEAR(m.objective, q.value(m.at.lambda) + c * m.at.risk, 1e-12 * (1 + m.objective));
        // At least as good as the grid, up to the grid's own resolution.
        EXPECT_LE(m.objective, grid_j + 1e-6 * (j0 - grid_j) + 1e-12) << c;
        EXPECT_LE(m.lower, m.objective + 1e-12);
        EXPECT_LE(m.lower, grid_j + 1e-9 * (1 + grid_j));
        // J is convex: its grid minimiser is next to the search's (unless flat).
        const double flat = q.value(grid_l) + c * f.line.at(m.at.lambda, 1).risk;
        if (std::fabs(m.at.lambda - grid_l) > 2e-3) {
            EXPECT_NEAR(flat, grid_j, 1e-3 * (1 + grid_j)) << c << " λ " << m.at.lambda << " grid " << grid_l;
        }
        // The default budget gets within 1% of the decrease.
        const LineMinimum quick_m = minimise_on_line(f.line, q, c, 12, 1);
        EXPECT_LE(quick_m.objective - grid_j, 0.02 * (j0 - grid_j) + 1e-9) << c;
    }
}

// --- The cutting-plane loop with the line search ----------------------------

TEST(SsvmLine, BestIterateObjectiveNeverIncreases) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    for (double c : {0.01, 1.0}) {
        SsvmParams p = quick(12);
        p.c = c;
        const SsvmResult r = train_ssvm(train, valid, p);
        ASSERT_FALSE(r.history.empty());
        for (size_t i = 1; i < r.history.size(); ++i) {
            // Scores are moved, not recomputed: allow for float rounding.
            EXPECT_LE(r.history[i].objective, r.history[i - 1].objective * (1 + 1e-6) + 1e-12) << c << " " << i;
            EXPECT_GE(r.history[i].dual, r.history[i - 1].dual - 1e-9 * (1 + r.history[i].dual)) << c << " " << i;
        }
        for (const SsvmIteration &it : r.history)
            EXPECT_LE(it.dual, it.objective * (1 + 1e-6) + 1e-12);
    }
}

namespace {

// The seat scene cut down to the poses around its seat (1 728 poses, 16
// positive): small enough for logreg-f1 to separate it exactly.
Dataset small_seat_scene(World &w) {
    w.g.region_min[0] = 0.7;
    w.g.region_min[1] = 0.7;
    w.g.region_max[0] = 1.9;
    w.g.region_max[1] = 1.3;
    w.add(0.0, 0.0);
    return w.dataset(0, 1);
}

LinearModel separating_model(const Dataset &d) {
    LinearLearnerParams lp;
    lp.c_grid = {8, 64};
    lp.max_negatives = 5000;
    lp.nthreads = 1;
    auto lr = train_logreg_f1(d, d, lp);
    LinearModel m;
    EXPECT_TRUE(lr->linear(&m));
    m.b -= lr->threshold;
    return m;
}

} // namespace

TEST(SsvmLine, ConvergesOnASeparableProblemAndFitsIt) {
    World w;
    const Dataset train = small_seat_scene(w);
    const LinearModel sep = separating_model(train);
    ASSERT_DOUBLE_EQ(evaluate_linear(train, sep, 0.0f, M_PI / 6, 1).f1(), 1.0);
    const Dataset none(train.skeleton(), nullptr, nullptr);
    for (double c : {0.01, 1.0, 100.0}) {
        // Ten times the separating model meets every margin: the gap
        // certifies it within a couple of iterations, at F1 1.
        SsvmParams p = quick(40);
        p.c = c;
        p.epsilon = 0.01;
        p.init = &sep;
        p.init_scale = 10;
        const SsvmResult r = train_ssvm(train, none, p);
        ASSERT_TRUE(r.converged) << c;
        EXPECT_LE(r.history.size(), 5u) << c;
        EXPECT_LE(r.history.back().gap, p.c * p.epsilon) << c;
        EXPECT_GE(r.history.back().gap, -1e-9) << c;
        EXPECT_DOUBLE_EQ(r.history.back().train.f1(), 1.0) << c;
    }
    // From the separating model at its own scale, C = 0.01: the margins are
    // not met, and the line search still closes the gap in a few iterations.
    SsvmParams p = quick(40);
    p.c = 0.01;
    p.epsilon = 0.01;
    p.init = &sep;
    const SsvmResult r = train_ssvm(train, none, p);
    ASSERT_TRUE(r.converged);
    EXPECT_LE(r.history.size(), 20u);
    EXPECT_LT(r.history.back().objective, r.history.front().objective);
}

TEST(SsvmLine, MatchesOrBeatsThePlainCuttingPlanesObjective) {
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    for (double c : {0.01, 1.0}) {
        SsvmParams p = quick(10);
        p.c = c;
        const SsvmResult with = train_ssvm(train, valid, p);
        p.line_search = false;
        const SsvmResult plain = train_ssvm(train, valid, p);
        ASSERT_EQ(with.history.size(), plain.history.size());
        double plain_best = INFINITY;
        for (const SsvmIteration &it : plain.history)
            plain_best = std::min(plain_best, it.objective);
        EXPECT_LE(with.history.back().objective, plain_best * (1 + 1e-6)) << c;
        // Plain cutting planes: the model is w_qp, a full step each time.
        for (size_t i = 0; i + 1 < plain.history.size(); ++i)
            EXPECT_DOUBLE_EQ(plain.history[i].lambda, 1.0);
    }
}

TEST(SsvmLine, ThreadCountDoesNotChangeABit) {
    // Scenes are scored, searched and summed into planes in parallel, and
    // combined in scene order.
    const Dataset train = world().dataset(0, 3), valid = world().dataset(3, 4);
    SsvmParams p = quick(5);
    p.c = 100;
    const SsvmResult one = train_ssvm(train, valid, p);
    p.nthreads = 3;
    const SsvmResult three = train_ssvm(train, valid, p);
    ASSERT_EQ(one.history.size(), three.history.size());
    for (size_t i = 0; i < one.history.size(); ++i) {
        EXPECT_EQ(one.history[i].objective, three.history[i].objective) << i;
        EXPECT_EQ(one.history[i].dual, three.history[i].dual) << i;
        EXPECT_EQ(one.history[i].model.w, three.history[i].model.w) << i;
        EXPECT_EQ(one.history[i].model.b, three.history[i].model.b) << i;
    }
}
