// The F1 argmax against enumeration of every labelling (n <= 14), the
// thesis's O(P·N) loop (Alg. 2) on larger inputs, and its edge cases.
#include "learn/f1_argmax.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using afm::learn::f1_argmax;
using afm::learn::f1_of;

namespace {

// H(ȳ) = Δ(y, ȳ) + Σ ȳ_i s_i − Σ y_i s_i, straight from the definition.
double objective(const std::vector<int> &y, const std::vector<int> &ybar, const std::vector<float> &s) {
    size_t p = 0, tp = 0, fp = 0;
    double score = 0;
    for (size_t i = 0; i < y.size(); ++i) {
        p += y[i] > 0;
        tp += y[i] > 0 && ybar[i] > 0;
        fp += y[i] < 0 && ybar[i] > 0;
        score += (ybar[i] - y[i]) * static_cast<double>(s[i]);
    }
    return (1.0 - f1_of(tp, fp, p)) + score;
}

struct Split {
    std::vector<float> pos, neg;
    std::vector<size_t> pos_at, neg_at; // positions in the full example
};

Split split(const std::vector<int> &y, const std::vector<float> &s) {
    Split out;
    for (size_t i = 0; i < y.size(); ++i) {
        (y[i] > 0 ? out.pos : out.neg).push_back(s[i]);
        (y[i] > 0 ? out.pos_at : out.neg_at).push_back(i);
    }
    return out;
}

} // namespace

TEST(F1Argmax, EqualsEnumerationOfEveryLabelling) {
    std::mt19937 rng(12345);
    for (int trial = 0; trial < 400; ++trial) {
        const int n = 1 + trial % 14;
        std::vector<int> y(n);
        std::vector<float> s(n);
        std::normal_distribution<float> g(0.0f, trial % 3 == 0 ? 0.2f : 1.0f);
        for (int i = 0; i < n; ++i) {
            y[i] = (rng() % 4 == 0) ? 1 : -1;
            s[i] = trial % 5 == 0 ? std::round(g(rng) * 4) / 4 : g(rng); // ties too
        }
        double best = -1e300;
        for (uint32_t m = 0; m < (1u << n); ++m) {
            std::vector<int> ybar(n);
            for (int i = 0; i < n; ++i)
                ybar[i] = (m >> i) & 1 ? 1 : -1;
            best = std::max(best, objective(y, ybar, s));
        }
        Split sp = split(y, s);
        auto r = f1_argmax(sp.pos.data(), sp.pos.size(), sp.neg.data(), sp.neg.size());
        ASSERT_NEAR(r.value, best, 1e-9) << "trial " << trial << " n " << n;
        // The labelling it returns achieves the value it claims.
        std::vector<int> ybar(n, -1);
        for (size_t i = 0; i < sp.pos.size(); ++i)
            ybar[sp.pos_at[i]] = 1;
        for (uint32_t i : r.missed)
            ybar[sp.pos_at[i]] = -1;
        for (uint32_t i : r.chosen)
            ybar[sp.neg_at[i]] = 1;
        ASSERT_NEAR(objective(y, ybar, s), r.value, 1e-9) << "trial " << trial;
        ASSERT_EQ(r.tp + r.missed.size(), sp.pos.size());
        ASSERT_EQ(r.fp, r.chosen.size());
        ASSERT_NEAR(r.loss, 1.0 - f1_of(r.tp, r.fp, sp.pos.size()), 1e-12);
    }
}

// Alg. 2 as printed: every (a, b) over sorted scores.
TEST(F1Argmax, EqualsTheQuadraticLoopOnLargerExamples) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        const size_t p = 1 + rng() % 60, n = 50 + rng() % 900;
        std::normal_distribution<float> gp(0.5f, 1.0f), gn(-0.7f, 0.8f);
        std::vector<float> pos(p), neg(n);
        for (float &v : pos)
            v = gp(rng);
        for (float &v : neg)
            v = gn(rng);
        std::vector<float> ps = pos, ns = neg;
        std::sort(ps.rbegin(), ps.rend());
        std::sort(ns.rbegin(), ns.rend());
        std::vector<double> sp(p + 1, 0), sn(n + 1, 0);
        for (size_t i = 0; i < p; ++i)
            sp[i + 1] = sp[i] + ps[i];
        for (size_t i = 0; i < n; ++i)
            sn[i + 1] = sn[i] + ns[i];
        double best = -1e300;
        for (size_t a = 0; a <= p; ++a)
            for (size_t b = 0; b <= n; ++b)
                best = std::max(best, (1 - f1_of(a, b, p)) - 2 * (sp[p] - sp[a]) + 2 * sn[b]);
        auto r = f1_argmax(pos.data(), p, neg.data(), n);
        EXPECT_NEAR(r.value, best, 1e-6 * std::max(1.0, std::abs(best))) << "trial " << trial;
    }
}

TEST(F1Argmax, EdgeCases) {
    // No positives: the best is to claim nothing unless a negative scores
    // above −½ (then claiming it earns more than the loss of 1 it costs).
    std::vector<float> neg = {-2.0f, -1.0f};
    auto r = f1_argmax(nullptr, 0, neg.data(), neg.size());
    EXPECT_EQ(r.fp, 0u);
    EXPECT_DOUBLE_EQ(r.value, 0.0);
    neg.push_back(0.3f);
    r = f1_argmax(nullptr, 0, neg.data(), neg.size());
    EXPECT_EQ(r.fp, 1u);
    EXPECT_NEAR(r.value, 1.0 + 0.6, 1e-7);
    // No negatives, well-separated positives: labelling all of them +1 has
    // Δ = 0 and no score change; a violating labelling needs negative scores.
    std::vector<float> pos = {2.0f, 3.0f};
    r = f1_argmax(pos.data(), pos.size(), nullptr, 0);
    EXPECT_EQ(r.tp, 2u);
    EXPECT_DOUBLE_EQ(r.value, 0.0);
    EXPECT_DOUBLE_EQ(r.loss, 0.0);
    // w = 0: every score 0; the most violated labelling misses everything.
    std::vector<float> zp(5, 0.0f), zn(100, 0.0f);
    r = f1_argmax(zp.data(), zp.size(), zn.data(), zn.size());
    EXPECT_DOUBLE_EQ(r.value, 1.0);
    EXPECT_DOUBLE_EQ(r.loss, 1.0);
}

TEST(F1Argmax, LargeInputsChooseTheSameRowsAsAComparisonSort) {
    // Above a few thousand candidates the argmax sorts by radix: the rows it
    // labels must be exactly those of a stable comparison sort by
    // descending score, ties (many here, and −0 beside +0) by index.
    std::mt19937 rng(13);
    const size_t p = 40, n = 30000;
    std::vector<float> pos(p), neg(n);
    std::uniform_int_distribution<int> q(-60, 20);
    for (float &v : pos)
        v = static_cast<float>(q(rng)) * 1e-4f + 2e-3f;
    for (size_t i = 0; i < n; ++i)
        neg[i] = i % 97 == 0 ? (i % 2 ? -0.0f : 0.0f) : static_cast<float>(q(rng)) * 1e-5f;
    const auto r = f1_argmax(pos.data(), p, neg.data(), n);
    std::vector<uint32_t> order(n);
    for (uint32_t i = 0; i < n; ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return neg[a] > neg[b]; });
    ASSERT_GT(r.chosen.size(), 100u);
    ASSERT_LT(r.chosen.size(), n);
    for (size_t i = 0; i < r.chosen.size(); ++i)
        ASSERT_EQ(r.chosen[i], order[i]) << i;
}
