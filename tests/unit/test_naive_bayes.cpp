// Naive Bayes baselines (learn/naive_bayes.h, learn/density1d.h): the 1D
// estimators against their formulas, the log-ratio of both models against
// hand-computed densities, Bernoulli collision features, determinism, and a
// small labelled scene where both models rank positives above negatives.
#include "learn/density1d.h"
#include "learn/naive_bayes.h"

#include "afm/labels.h"
#include "common/internal.h"
#include "label_fixtures.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

using namespace afm::learn;

namespace {

double gauss(double v, double mu, double sd) {
    return std::exp(-0.5 * (v - mu) * (v - mu) / (sd * sd)) / (sd * std::sqrt(2 * M_PI));
}

// A sample of `dims` features from rows of positives and negatives.
Sample make_sample(int dims, const std::vector<std::vector<float>> &pos, const std::vector<std::vector<float>> &neg,
                   double negatives_total = 0) {
    Sample s;
    s.dims = dims;
    for (const auto &r : pos) {
        s.x.insert(s.x.end(), r.begin(), r.end());
        s.y.push_back(1);
    }
    for (const auto &r : neg) {
        s.x.insert(s.x.end(), r.begin(), r.end());
        s.y.push_back(-1);
    }
    s.negatives_total = negatives_total > 0 ? negatives_total : static_cast<double>(neg.size());
    return s;
}

NaiveBayesParams equal_prior() {
    NaiveBayesParams p;
    p.prior = NbPrior::kEqual;
    return p;
}

} // namespace

TEST(NaiveBayesDensity, SilvermanRuleOfThumb) {
    EXPECT_NEAR(silverman_bandwidth(2.0, 4.0, 32), 0.9 * 2.0 * std::pow(32.0, -0.2), 1e-12);
    EXPECT_NEAR(silverman_bandwidth(2.0, 1.34, 32), 0.9 * 1.0 * 0.5, 1e-12);
    EXPECT_NEAR(silverman_bandwidth(2.0, 0.0, 1), 1.8, 1e-12) << "IQR 0 falls back to σ";
    Weighted1d x = compress_1d({1, 2, 3, 4, 5});
    EXPECT_DOUBLE_EQ(iqr_1d(x), 2.0);
    double m, sd;
    mean_sd_1d(x, &m, &sd);
    EXPECT_DOUBLE_EQ(m, 3.0);
    EXPECT_NEAR(sd, std::sqrt(2.0), 1e-12);
}

TEST(NaiveBayesDensity, KdeOfThreePointsIsTheSumOfGaussians) {
    Weighted1d c;
    c.v = {0.0, 0.3, 1.0};
    c.w = {1.0, 1.0, 2.0};
    const double h = 0.2, lo = -1, hi = 2;
    const int n = 301;
    const std::vector<double> d = kde_grid_1d(c, h, lo, hi, n);
    ASSERT_EQ(d.size(), static_cast<size_t>(n));
    double peak = 0;
    for (int j = 0; j < n; ++j) {
        const double v = lo + j * (hi - lo) / (n - 1);
        const double want = (gauss(v, 0.0, h) + gauss(v, 0.3, h) + 2 * gauss(v, 1.0, h)) / 4;
        peak = std::max(peak, want);
        EXPECT_NEAR(d[j], want, 2e-3 * want + 1e-5) << "at " << v;
    }
    // A coarse grid (node spacing 0.5 > h) is still exact at the nodes.
    const std::vector<double> coarse = kde_grid_1d(c, h, 0.0, 1.0, 3);
    EXPECT_NEAR(coarse[2], (gauss(1, 0, h) + gauss(1, 0.3, h) + 2 * gauss(1, 1, h)) / 4, 2e-3 * peak);
}

TEST(NaiveBayesDensity, KmeansFindsTheKnownOptimum) {
    const Weighted1d x = compress_1d({0, 1, 2, 10, 11, 12, 20, 21});
    const Weighted1d c = kmeans_1d(x, 3);
    ASSERT_EQ(c.v.size(), 3u);
    EXPECT_DOUBLE_EQ(c.v[0], 1.0);
    EXPECT_DOUBLE_EQ(c.v[1], 11.0);
    EXPECT_DOUBLE_EQ(c.v[2], 20.5);
    EXPECT_EQ(c.w, (std::vector<double>{3, 3, 2}));
    // Repeated values weigh their count; k ≥ distinct values keeps them all.
    const Weighted1d r = kmeans_1d(compress_1d({5, 5, 5, 7}), 4);
    EXPECT_EQ(r.v, (std::vector<double>{5, 7}));
    EXPECT_EQ(r.w, (std::vector<double>{3, 1}));
    // One cluster is the mean.
    EXPECT_DOUBLE_EQ(kmeans_1d(x, 1).v[0], 77.0 / 8);
}

// Against the optimum found by enumerating every split into contiguous runs
// (the optimum of 1D k-means is contiguous): Lloyd's iterations reach it on
// clustered data and always stop at a fixed point (each value nearest its
// centre, each centre its cluster's mean) no better than the optimum; on
// powers of two they stop at a local optimum, which is why kmeans_1d
// documents itself as Lloyd's, not as exact.
TEST(NaiveBayesDensity, KmeansAgainstBruteForceOnSmallSets) {
    const std::vector<std::vector<double>> sets = {
        {0.1, 0.4, 0.5, 2.0, 2.2, 2.3, 5.0}, {0, 0, 0, 1, 3, 3, 9, 10, 10}, {1, 2, 4, 8, 16, 32, 64, 128}};
    for (size_t n = 0; n < sets.size(); ++n) {
        const Weighted1d x = compress_1d(sets[n]);
        const size_t u = x.v.size();
        auto sse = [&](const std::vector<size_t> &b) {
            double e = 0;
            for (size_t j = 0; j + 1 < b.size(); ++j) {
                double w = 0, s = 0;
                for (size_t i = b[j]; i < b[j + 1]; ++i) {
                    w += x.w[i];
                    s += x.w[i] * x.v[i];
                }
                for (size_t i = b[j]; i < b[j + 1]; ++i)
                    e += x.w[i] * (x.v[i] - s / w) * (x.v[i] - s / w);
            }
            return e;
        };
        double best = INFINITY;
        for (size_t a = 1; a < u; ++a)
            for (size_t b = a + 1; b < u; ++b)
                best = std::min(best, sse({0, a, b, u}));
        const Weighted1d c = kmeans_1d(x, 3);
        ASSERT_EQ(c.v.size(), 3u);
        double got = 0;
        std::vector<double> w(3, 0.0), s(3, 0.0);
        for (size_t i = 0; i < u; ++i) {
            size_t nearest = 0;
            for (size_t j = 1; j < 3; ++j)
                if (std::abs(x.v[i] - c.v[j]) < std::abs(x.v[i] - c.v[nearest]))
                    nearest = j;
            got += x.w[i] * (x.v[i] - c.v[nearest]) * (x.v[i] - c.v[nearest]);
            w[nearest] += x.w[i];
            s[nearest] += x.w[i] * x.v[i];
        }
        for (size_t j = 0; j < 3; ++j) {
            EXPECT_NEAR(c.v[j], s[j] / w[j], 1e-12) << "set " << n << ": not a fixed point";
            EXPECT_DOUBLE_EQ(c.w[j], w[j]);
        }
        EXPECT_GE(got, best - 1e-9);
        if (n < 2) {
            EXPECT_NEAR(got, best, 1e-9) << "set " << n;
        }
    }
}

// Two 1D Gaussian classes: the log-ratio is eq. 3.11 of each class.
TEST(NaiveBayesGauss, LogRatioOfTwoGaussianClasses) {
    const Sample s = make_sample(1, {{1}, {2}, {3}}, {{-2}, {0}, {2}, {4}});
    auto m = fit_nb_gauss(s, 0, 0, equal_prior());
    const double mp = 2, sp = std::sqrt(2.0 / 3), mn = 1, sn = std::sqrt(5.0);
    for (double v : {-3.0, 0.0, 1.5, 2.0, 7.0}) {
        const double want = std::log(gauss(v, mp, sp)) - std::log(gauss(v, mn, sn));
        EXPECT_NEAR(m->log_ratio(0, v), want, 1e-9) << v;
        const float x = static_cast<float>(v);
        EXPECT_NEAR(m->score(&x), want, 1e-5 * (1 + std::abs(want))) << v;
    }
    // Priors: the sample's 3 : 4, the dataset's 3 : 4000.
    NaiveBayesParams p;
    p.prior = NbPrior::kSample;
    EXPECT_NEAR(fit_nb_gauss(s, 0, 0, p)->log_prior_ratio, std::log(3.0 / 4), 1e-12);
    const Sample big = make_sample(1, {{1}, {2}, {3}}, {{-2}, {0}, {2}, {4}}, 4000);
    p.prior = NbPrior::kDataset;
    EXPECT_NEAR(fit_nb_gauss(big, 0, 0, p)->log_prior_ratio, std::log(3.0 / 4000), 1e-12);
}

// KDE classes: positives' kernels on every positive, negatives' on the
// k-means centres (here the values themselves: 3 distinct negatives, 3
// positives), bandwidths by Silverman's rule with n = 3.
TEST(NaiveBayesKde, LogRatioIsTheRatioOfKernelSums) {
    const Sample s = make_sample(1, {{1}, {2}, {4}}, {{-2}, {0}, {0}, {3}});
    NaiveBayesParams p = equal_prior();
    p.bins = 2048;
    auto m = fit_nb_kde(s, 0, 0, p);
    auto h_of = [](const std::vector<double> &v) {
        Weighted1d x = compress_1d(v);
        double mean, sd;
        mean_sd_1d(x, &mean, &sd);
        return silverman_bandwidth(sd, iqr_1d(x), 3);
    };
    const double hp = h_of({1, 2, 4}), hn = h_of({-2, 0, 0, 3});
    for (double v : {-1.0, 0.5, 1.0, 2.5, 3.0}) {
        const double pp = (gauss(v, 1, hp) + gauss(v, 2, hp) + gauss(v, 4, hp)) / 3;
        const double pn = (gauss(v, -2, hn) + 2 * gauss(v, 0, hn) + gauss(v, 3, hn)) / 4;
        EXPECT_NEAR(m->log_ratio(0, v), std::log(pp / pn), 0.01) << v;
    }
    // Outside the sample's range the table is clamped to its end nodes.
    EXPECT_NEAR(m->log_ratio(0, 100), m->log_ratio(0, 4), 1e-6);
    EXPECT_NEAR(m->log_ratio(0, -100), m->log_ratio(0, -2), 1e-6);
}

TEST(NaiveBayesBinary, CollisionFeaturesAreBernoulli) {
    // Feature 0 continuous, feature 1 binary: 3 of 4 positives and 1 of 6
    // negatives collide; Laplace's rule gives 4/6 and 2/8.
    const Sample s = make_sample(2, {{0.5f, 1}, {0.6f, 1}, {0.7f, 1}, {0.5f, 0}},
                                 {{0.1f, 0}, {0.9f, 0}, {0.3f, 0}, {0.2f, 1}, {0.4f, 0}, {0.8f, 0}});
    const double pp = 4.0 / 6, pn = 2.0 / 8;
    const double at1 = std::log(pp / pn), at0 = std::log((1 - pp) / (1 - pn));
    auto g = fit_nb_gauss(s, 1, 2, equal_prior());
    auto k = fit_nb_kde(s, 1, 2, equal_prior());
    EXPECT_NEAR(g->log_ratio(1, 1), at1, 1e-12);
    EXPECT_NEAR(g->log_ratio(1, 0), at0, 1e-12);
    EXPECT_NEAR(k->log_ratio(1, 1), at1, 1e-6);
    EXPECT_NEAR(k->log_ratio(1, 0), at0, 1e-6);
    // Flipping the collision bit moves the score by exactly the difference.
    float a[2] = {0.5f, 1}, b[2] = {0.5f, 0};
    EXPECT_NEAR(g->score(a) - g->score(b), at1 - at0, 1e-5);
    EXPECT_NEAR(k->score(a) - k->score(b), at1 - at0, 1e-5);
}

TEST(NaiveBayesBinary, ConstantFeaturesAreFlooredNotInfinite) {
    // Feature 0 is constant in the positives: σ⁺ = 0 before the floor.
    const Sample s = make_sample(1, {{0}, {0}, {0}}, {{0}, {0.5f}, {1}, {0.25f}});
    NaiveBayesParams p = equal_prior();
    auto g = fit_nb_gauss(s, 0, 0, p);
    auto k = fit_nb_kde(s, 0, 0, p);
    for (double v : {0.0, 0.5, 1.0}) {
        EXPECT_TRUE(std::isfinite(g->log_ratio(0, v)));
        EXPECT_TRUE(std::isfinite(k->log_ratio(0, v)));
    }
    EXPECT_GT(g->log_ratio(0, 0), 0);
    EXPECT_GT(k->log_ratio(0, 0), 0);
    EXPECT_LT(k->log_ratio(0, 1), 0);
    EXPECT_THROW(fit_nb_kde(make_sample(1, {}, {{0}, {1}}), 0, 0, p), afm::Error);
}

namespace {

using fixtures::rect;
using fixtures::seated;

// Two seats facing +x in a 3 m × 2 m room, one labelled each; 8 headings.
struct SeatData {
    fixtures::Cloud cloud;
    fixtures::Scene scene;
    fixtures::Labels labels{afm_labels_create()};
    afm_skeleton_t sk = seated();
    afm_pose_grid_t grid;
    SeatData() {
        std::vector<float> xyz;
        const double f_lo[2] = {0.02, 0.02}, f_hi[2] = {2.98, 1.98};
        fixtures::add_plane(xyz, 2, 0.02, f_lo, f_hi, 0.02);
        fixtures::add_box(xyz, 0.82, 0.22, 0.02, 1.18, 0.58, 0.42, 0.02);
        fixtures::add_box(xyz, 0.82, 1.22, 0.02, 1.18, 1.58, 0.42, 0.02);
        cloud = fixtures::make_cloud(xyz);
        scene = fixtures::make_scene(cloud.get());
        for (double y0 : {0.2, 1.2}) {
            afm_region_label_t l;
            std::memset(&l, 0, sizeof l);
            std::snprintf(l.affordance, sizeof l.affordance, "sitting-test");
            l.hips = rect(0.8, y0, 1.2, y0 + 0.4, 0.40, 0.62);
            l.feet = rect(1.2, y0 - 0.1, 1.9, y0 + 0.5, -0.03, 0.27);
            EXPECT_EQ(afm_labels_add_region(labels.get(), &l), AFM_OK);
        }
        afm_pose_grid_default(&grid);
        grid.theta_steps = 8;
        EXPECT_EQ(afm_labels_expand(labels.get(), scene.get(), &sk, 1, &grid), AFM_OK) << afm_error_detail();
    }
};

// The fraction of (positive, negative) pose pairs ranked positive first.
double auc(const Dataset &d, const Classifier &c) {
    std::vector<float> s(d.scene(0).count());
    c.score_scene(d, 0, s.data());
    std::vector<float> pos, neg;
    for (size_t i = 0; i < s.size(); ++i)
        (d.scene(0).positive[i] ? pos : neg).push_back(s[i]);
    std::sort(neg.begin(), neg.end());
    double above = 0;
    for (float p : pos)
        above += static_cast<double>(std::lower_bound(neg.begin(), neg.end(), p) - neg.begin());
    return above / (static_cast<double>(pos.size()) * neg.size());
}

} // namespace

TEST(NaiveBayesDataset, BothModelsRankSeatPositivesFirst) {
    SeatData sd;
    Dataset d(sd.sk, &sd.grid, nullptr);
    d.add(sd.scene.get(), sd.labels.get(), "seats");
    ASSERT_GT(d.positives(), 8u);
    NaiveBayesParams p;
    p.max_negatives = 2000;
    std::vector<std::string> log;
    p.progress = [&log](const std::string &m) { log.push_back(m); };
    auto g = fit_nb_gauss(d, p);
    auto k = fit_nb_kde(d, p);
    EXPECT_EQ(g->name(), "nb-gauss");
    EXPECT_EQ(k->name(), "nb-kde");
    EXPECT_GE(log.size(), 4u);
    EXPECT_GT(auc(d, *g), 0.9);
    EXPECT_GT(auc(d, *k), 0.9);
    // The tuning option sets a threshold with a useful F1 on the data.
    p.tune = &d;
    auto t = fit_nb_kde(d, p);
    double f1 = 0;
    const float thr = tune_threshold(*t, d, M_PI / 6, &f1);
    EXPECT_FLOAT_EQ(t->threshold, thr);
    EXPECT_GT(f1, 0.5);
}

TEST(NaiveBayesDataset, FitsAreDeterministicAndThreadCountFree) {
    SeatData sd;
    Dataset d(sd.sk, &sd.grid, nullptr);
    d.add(sd.scene.get(), sd.labels.get(), "seats");
    NaiveBayesParams p;
    p.max_negatives = 1500;
    auto k1 = fit_nb_kde(d, p);
    auto g1 = fit_nb_gauss(d, p);
    p.nthreads = 2;
    auto k2 = fit_nb_kde(d, p);
    auto g2 = fit_nb_gauss(d, p);
    std::vector<float> x(d.dims());
    for (uint64_t i = 0; i < d.scene(0).count(); i += 997) {
        d.features(0, i, x.data());
        EXPECT_EQ(k1->score(x.data()), k2->score(x.data()));
        EXPECT_EQ(g1->score(x.data()), g2->score(x.data()));
    }
    // Batches score as one by one, and the sum of per-feature log-ratios.
    const size_t batch = 300;
    std::vector<float> xs(batch * d.dims()), gk(batch), kk(batch);
    for (size_t i = 0; i < batch; ++i)
        d.features(0, i * 37, xs.data() + i * d.dims());
    auto *kt = dynamic_cast<TableNaiveBayes *>(k1.get());
    auto *gt = dynamic_cast<GaussianNaiveBayes *>(g1.get());
    ASSERT_TRUE(kt && gt);
    kt->score_many(xs.data(), batch, kk.data());
    gt->score_many(xs.data(), batch, gk.data());
    for (size_t i = 0; i < batch; i += 13) {
        const float *xi = xs.data() + i * d.dims();
        EXPECT_EQ(kk[i], kt->score(xi));
        EXPECT_EQ(gk[i], gt->score(xi));
        double sk = kt->log_prior_ratio, sg = gt->log_prior_ratio;
        for (int f = 0; f < d.dims(); ++f) {
            sk += kt->log_ratio(f, xi[f]);
            sg += gt->log_ratio(f, xi[f]);
        }
        EXPECT_NEAR(kt->score(xi), sk, 1e-3 * (1 + std::abs(sk)));
        EXPECT_NEAR(gt->score(xi), sg, 1e-3 * (1 + std::abs(sg)));
    }
    // Another seed draws other negatives: another model.
    p.seed = 2;
    auto k3 = fit_nb_kde(d, p);
    d.features(0, d.scene(0).positives[0], x.data());
    EXPECT_NE(k1->score(x.data()), k3->score(x.data()));
}
