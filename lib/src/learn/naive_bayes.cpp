// Gaussian and flexible naive Bayes (naive_bayes.h).
#include "learn/naive_bayes.h"

#include "common/internal.h"
#include "learn/density1d.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace afm {
namespace learn {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Runs fn(k, positives, negatives) for every feature k of s, the feature's
// values split by class, on nthreads threads. Each thread gathers blocks of
// columns in one pass over the rows (the sample is row-major); fn must only
// write to slots of its own k, so the result does not depend on the thread
// count.
template <typename Fn> void for_each_feature(const Sample &s, int nthreads, Fn fn) {
    const int dims = s.dims, block = 16;
    const int blocks = (dims + block - 1) / block;
    std::atomic<int> next{0};
    auto work = [&] {
        std::vector<std::vector<double>> pos(block), neg(block);
        for (int b; (b = next++) < blocks;) {
            const int k0 = b * block, k1 = std::min(dims, k0 + block);
            for (int k = k0; k < k1; ++k) {
                pos[k - k0].clear();
                neg[k - k0].clear();
            }
            for (size_t r = 0; r < s.rows(); ++r) {
                const float *row = s.x.data() + r * dims;
                auto &dst = s.y[r] > 0 ? pos : neg;
                for (int k = k0; k < k1; ++k)
                    dst[k - k0].push_back(row[k]);
            }
            for (int k = k0; k < k1; ++k)
                fn(k, pos[k - k0], neg[k - k0]);
        }
    };
    int n = nthreads > 0 ? nthreads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    n = std::max(1, std::min(n, blocks));
    if (n == 1) {
        work();
        return;
    }
    std::vector<std::thread> pool;
    for (int t = 0; t < n; ++t)
        pool.emplace_back(work);
    for (auto &t : pool)
        t.join();
}

// Laplace's rule of succession for P(x = 1) of a 0/1 feature.
double bernoulli_p1(const std::vector<double> &v) {
    double ones = 0;
    for (double x : v)
        ones += x >= 0.5;
    return (ones + 1) / (static_cast<double>(v.size()) + 2);
}

// The floor on σ and h of feature k (NaiveBayesParams::min_sigma).
double spread_floor(const std::vector<double> &pos, const std::vector<double> &neg, const NaiveBayesParams &p) {
    Weighted1d all;
    all.v = pos;
    all.v.insert(all.v.end(), neg.begin(), neg.end());
    all.w.assign(all.v.size(), 1.0);
    double m, sd;
    mean_sd_1d(all, &m, &sd);
    return std::max(p.min_sigma, p.min_sigma_rel * sd);
}

Weighted1d unit(const std::vector<double> &v) {
    Weighted1d x;
    x.v = v;
    x.w.assign(v.size(), 1.0);
    return x;
}

void check_sample(const Sample &s, const char *who) {
    size_t pos = 0;
    for (int8_t y : s.y)
        pos += y > 0;
    if (pos == 0 || pos == s.rows())
        fail(AFM_EINVAL, "%s: the training sample has %zu positives and %zu negatives; both classes are needed",
             who, pos, s.rows() - pos);
}

template <typename Model>
std::unique_ptr<Classifier> fit_dataset(const Dataset &train, const NaiveBayesParams &p, const char *who,
                                        std::unique_ptr<Model> (*fit)(const Sample &, int, int,
                                                                      const NaiveBayesParams &)) {
    const auto t0 = Clock::now();
    const Sample s = draw_sample(train, p.max_negatives, p.seed);
    size_t pos = 0;
    for (int8_t y : s.y)
        pos += y > 0;
    if (p.progress)
        p.progress(format("%s: sample of %zu positives and %zu negatives (of %.0f) drawn in %.1f s", who, pos,
                          s.rows() - pos, s.negatives_total, seconds_since(t0)));
    const afm_feature_layout_t &l = train.layout();
    const auto t1 = Clock::now();
    std::unique_ptr<Classifier> c = fit(s, l.offset_collision, l.offset_collision + l.n_joints, p);
    if (p.progress)
        p.progress(format("%s: %d features fitted in %.1f s", who, s.dims, seconds_since(t1)));
    if (p.tune && p.tune->size() > 0) {
        const auto t2 = Clock::now();
        double f1 = 0;
        c->threshold = tune_threshold(*c, *p.tune, p.tolerance, &f1, p.nthreads);
        if (p.progress)
            p.progress(format("%s: threshold %.4g (F1 %.3f on the tuning set) in %.1f s", who, c->threshold, f1,
                              seconds_since(t2)));
    }
    return c;
}

} // namespace

double nb_log_prior_ratio(const Sample &s, NbPrior prior) {
    double pos = 0;
    for (int8_t y : s.y)
        pos += y > 0;
    const double neg = static_cast<double>(s.rows()) - pos;
    switch (prior) {
    case NbPrior::kDataset:
        return std::log(pos / std::max(1.0, s.negatives_total));
    case NbPrior::kSample:
        return std::log(pos / std::max(1.0, neg));
    case NbPrior::kEqual:
        break;
    }
    return 0;
}

void GaussianNaiveBayes::pack() {
    const size_t n = mu_pos.size(), blocks = (n + 7) / 8;
    packed_.assign(blocks * 40, 0.0f); // padding features have q = 0, lin = 0: no term
    for (size_t k = 0; k < n; ++k) {
        float *b = packed_.data() + (k / 8) * 40 + k % 8;
        b[0] = static_cast<float>(mu_pos[k]);
        b[8] = static_cast<float>(q_pos[k]);
        b[16] = static_cast<float>(mu_neg[k]);
        b[24] = static_cast<float>(q_neg[k]);
        b[32] = static_cast<float>(lin[k]);
    }
}

float GaussianNaiveBayes::score(const float *x) const {
    const size_t n = mu_pos.size(), full = n / 8;
    float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (size_t b = 0; b < full; ++b) {
        const float *p = packed_.data() + b * 40, *xb = x + b * 8;
        for (int j = 0; j < 8; ++j) {
            const float dp = xb[j] - p[j], dn = xb[j] - p[16 + j];
            acc[j] += p[24 + j] * dn * dn - p[8 + j] * dp * dp + p[32 + j] * xb[j];
        }
    }
    if (full * 8 < n) {
        const float *p = packed_.data() + full * 40, *xb = x + full * 8;
        for (size_t j = 0; j < n - full * 8; ++j) {
            const float dp = xb[j] - p[j], dn = xb[j] - p[16 + j];
            acc[j] += p[24 + j] * dn * dn - p[8 + j] * dp * dp + p[32 + j] * xb[j];
        }
    }
    double s = log_prior_ratio + constant;
    for (float a : acc)
        s += a;
    return static_cast<float>(s);
}

void GaussianNaiveBayes::score_many(const float *x, size_t n, float *out) const {
    const size_t dims = mu_pos.size();
    for (size_t i = 0; i < n; ++i)
        out[i] = score(x + i * dims);
}

double GaussianNaiveBayes::log_ratio(int k, double v) const {
    const double dp = v - mu_pos[k], dn = v - mu_neg[k];
    return c[k] + q_neg[k] * dn * dn - q_pos[k] * dp * dp + lin[k] * v;
}

std::unique_ptr<GaussianNaiveBayes> fit_nb_gauss(const Sample &s, int binary_begin, int binary_end,
                                                 const NaiveBayesParams &p) {
    check_sample(s, "nb-gauss");
    auto m = std::make_unique<GaussianNaiveBayes>();
    const size_t n = static_cast<size_t>(s.dims);
    m->mu_pos.assign(n, 0.0);
    m->q_pos.assign(n, 0.0);
    m->mu_neg.assign(n, 0.0);
    m->q_neg.assign(n, 0.0);
    m->lin.assign(n, 0.0);
    m->c.assign(n, 0.0);
    for_each_feature(s, p.nthreads, [&](int k, const std::vector<double> &pos, const std::vector<double> &neg) {
        if (k >= binary_begin && k < binary_end) {
            // log p(x|+)/p(x|−) = x log(p₊/p₋) + (1 − x) log((1 − p₊)/(1 − p₋)).
            const double pp = bernoulli_p1(pos), pn = bernoulli_p1(neg);
            m->c[k] = std::log((1 - pp) / (1 - pn));
            m->lin[k] = std::log(pp / pn) - m->c[k];
            return;
        }
        // Eq. 3.11 per class, σ floored.
        const double floor = spread_floor(pos, neg, p);
        double mp, sp, mn, sn;
        mean_sd_1d(unit(pos), &mp, &sp);
        mean_sd_1d(unit(neg), &mn, &sn);
        sp = std::max(sp, floor);
        sn = std::max(sn, floor);
        m->mu_pos[k] = mp;
        m->mu_neg[k] = mn;
        m->q_pos[k] = 1 / (2 * sp * sp);
        m->q_neg[k] = 1 / (2 * sn * sn);
        m->c[k] = std::log(sn / sp);
    });
    for (double ck : m->c)
        m->constant += ck;
    m->log_prior_ratio = nb_log_prior_ratio(s, p.prior);
    m->pack();
    return m;
}

namespace {

// T_k(v) by linear interpolation, clamped to the end nodes.
inline float table_lookup(const TableNaiveBayes &m, size_t k, float v) {
    float t = (v - m.lo[k]) * m.inv_step[k];
    t = t > 0 ? t : 0; // also maps NaN to node 0
    const int32_t l = m.last[k];
    const int32_t i = t < static_cast<float>(l) ? static_cast<int32_t>(t) : l - 1;
    const float fr = std::min(t - static_cast<float>(i), 1.0f);
    const float *tk = m.table.data() + m.offset[k];
    return tk[i] + fr * (tk[i + 1] - tk[i]);
}

} // namespace

float TableNaiveBayes::score(const float *x) const {
    double s = log_prior_ratio;
    const size_t n = lo.size();
    for (size_t k = 0; k < n; ++k)
        s += table_lookup(*this, k, x[k]);
    return static_cast<float>(s);
}

void TableNaiveBayes::score_many(const float *x, size_t n, float *out) const {
    // Tiles of 16 features (one cache line of each row, 32 KB of tables) by
    // 64 rows: both stay in L1 while the tile is read, and each row's line
    // and page are touched once per tile, not once per lookup. Each row's
    // terms are still added in feature order, as in score().
    const size_t dims = lo.size(), rows = 64, feats = 16;
    double s[rows];
    for (size_t i0 = 0; i0 < n; i0 += rows) {
        const size_t m = std::min(rows, n - i0);
        for (size_t i = 0; i < m; ++i)
            s[i] = log_prior_ratio;
        for (size_t k0 = 0; k0 < dims; k0 += feats) {
            const size_t k1 = std::min(dims, k0 + feats);
            for (size_t i = 0; i < m; ++i) {
                const float *xi = x + (i0 + i) * dims;
                double si = s[i];
                for (size_t k = k0; k < k1; ++k)
                    si += table_lookup(*this, k, xi[k]);
                s[i] = si;
            }
        }
        for (size_t i = 0; i < m; ++i)
            out[i0 + i] = static_cast<float>(s[i]);
    }
}

double TableNaiveBayes::log_ratio(int k, double v) const {
    const double t = std::min(std::max((v - lo[k]) * inv_step[k], 0.0), static_cast<double>(last[k]));
    const int32_t i = std::min(static_cast<int32_t>(t), last[k] - 1);
    const float *tk = table.data() + offset[k];
    return tk[i] + (t - i) * (tk[i + 1] - tk[i]);
}

std::unique_ptr<TableNaiveBayes> fit_nb_kde(const Sample &s, int binary_begin, int binary_end,
                                            const NaiveBayesParams &p) {
    check_sample(s, "nb-kde");
    if (p.bins < 2)
        fail(AFM_EINVAL, "nb-kde: bins = %d; at least 2 are needed", p.bins);
    const size_t n = static_cast<size_t>(s.dims);
    size_t positives = 0;
    for (int8_t y : s.y)
        positives += y > 0;
    std::vector<std::vector<float>> tables(n);
    auto m = std::make_unique<TableNaiveBayes>();
    m->lo.assign(n, 0.0f);
    m->inv_step.assign(n, 0.0f);
    m->last.assign(n, 1);
    for_each_feature(s, p.nthreads, [&](int k, const std::vector<double> &pos, const std::vector<double> &neg) {
        if (k >= binary_begin && k < binary_end) {
            const double pp = bernoulli_p1(pos), pn = bernoulli_p1(neg);
            m->inv_step[k] = 1.0f;
            tables[k] = {static_cast<float>(std::log((1 - pp) / (1 - pn))), static_cast<float>(std::log(pp / pn))};
            return;
        }
        const auto [mn_it, mx_it] = std::minmax_element(pos.begin(), pos.end());
        const auto [mn2, mx2] = std::minmax_element(neg.begin(), neg.end());
        const double lo = std::min(*mn_it, *mn2), hi = std::max(*mx_it, *mx2);
        m->lo[k] = static_cast<float>(lo);
        if (!(hi > lo)) { // one value in both classes: no evidence
            tables[k] = {0.0f, 0.0f};
            return;
        }
        const double floor = spread_floor(pos, neg, p);
        // Positives: one kernel per sample (eq. 3.12).
        const Weighted1d wp = compress_1d(pos);
        double mean, sd;
        mean_sd_1d(wp, &mean, &sd);
        const double hp = std::max(floor, silverman_bandwidth(sd, iqr_1d(wp), static_cast<double>(pos.size())));
        // Negatives: k-means centres weighted by their clusters' sizes, as
        // many as there are positives (§3.3.3, after [34]). Done per feature
        // in 1D rather than on whole feature vectors: the naive Bayes
        // densities are per feature anyway, and 1D k-means is cheap and
        // near-exact (runs of the sorted values). Silverman's n is the number
        // of kernels, so both classes are smoothed as if they had as many
        // samples; σ and IQR are those of every sampled negative.
        const Weighted1d wn = compress_1d(neg);
        const Weighted1d centres = kmeans_1d(wn, positives, p.kmeans_iterations);
        mean_sd_1d(wn, &mean, &sd);
        const double kernels = static_cast<double>(std::min(positives, neg.size()));
        const double hn = std::max(floor, silverman_bandwidth(sd, iqr_1d(wn), kernels));
        const std::vector<double> dp = kde_grid_1d(wp, hp, lo, hi, p.bins);
        const std::vector<double> dn = kde_grid_1d(centres, hn, lo, hi, p.bins);
        const double dfloor = p.density_floor / (hi - lo);
        tables[k].resize(static_cast<size_t>(p.bins));
        for (int j = 0; j < p.bins; ++j)
            tables[k][j] = static_cast<float>(std::log(std::max(dp[j], dfloor)) - std::log(std::max(dn[j], dfloor)));
        m->inv_step[k] = static_cast<float>((p.bins - 1) / (hi - lo));
    });
    for (size_t k = 0; k < n; ++k) {
        m->offset.push_back(static_cast<uint32_t>(m->table.size()));
        m->last[k] = static_cast<int32_t>(tables[k].size()) - 1;
        m->table.insert(m->table.end(), tables[k].begin(), tables[k].end());
    }
    m->log_prior_ratio = nb_log_prior_ratio(s, p.prior);
    return m;
}

std::unique_ptr<Classifier> fit_nb_gauss(const Dataset &train, const NaiveBayesParams &p) {
    return fit_dataset<GaussianNaiveBayes>(train, p, "nb-gauss", &fit_nb_gauss);
}

std::unique_ptr<Classifier> fit_nb_kde(const Dataset &train, const NaiveBayesParams &p) {
    return fit_dataset<TableNaiveBayes>(train, p, "nb-kde", &fit_nb_kde);
}

} // namespace learn
} // namespace afm
