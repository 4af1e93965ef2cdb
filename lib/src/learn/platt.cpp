// Platt scaling (platt.h), after Lin, Lin & Weng 2007, Algorithm 1.
#include "learn/platt.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace afm {
namespace learn {
namespace {

struct Targets {
    double hi, lo; // smoothed targets of positives and negatives
    double np, nn; // weighted class totals
};

Targets targets(const int8_t *y, const double *weights, size_t n) {
    double np = 0, nn = 0;
    for (size_t i = 0; i < n; ++i)
        (y[i] > 0 ? np : nn) += weights ? weights[i] : 1.0;
    return Targets{(np + 1) / (np + 2), 1 / (nn + 2), np, nn};
}

// t·f + log(1 + e^−f) for f ≥ 0, (t − 1)·f + log(1 + e^f) otherwise: the
// same value, −t·log p − (1 − t)·log(1 − p) with p = 1/(1 + e^f), written so
// that the exponential never overflows (Lin, Lin & Weng §3).
double loss(double t, double f) {
    return f >= 0 ? t * f + std::log1p(std::exp(-f)) : (t - 1) * f + std::log1p(std::exp(f));
}

double objective(double a, double b, const float *s, const int8_t *y, const double *w, size_t n, Targets t) {
    double v = 0;
    for (size_t i = 0; i < n; ++i)
        v += (w ? w[i] : 1.0) * loss(y[i] > 0 ? t.hi : t.lo, a * s[i] + b);
    return v;
}

} // namespace

double PlattModel::probability(double s) const {
    const double f = a * s + b;
    return f >= 0 ? std::exp(-f) / (1 + std::exp(-f)) : 1 / (1 + std::exp(f));
}

double platt_objective(double a, double b, const float *scores, const int8_t *y, const double *weights, size_t n) {
    return objective(a, b, scores, y, weights, n, targets(y, weights, n));
}

PlattModel platt_fit(const float *s, const int8_t *y, const double *w, size_t n) {
    const int max_iter = 100;
    const double min_step = 1e-10, sigma = 1e-12;
    const Targets t = targets(y, w, n);
    const double np = t.np, nn = t.nn;
    // The gradient is a sum over samples: its tolerance grows with their
    // weight, from Lin, Lin & Weng's 1e-5 for small sets, so that tens of
    // millions of scores do not chase rounding noise.
    const double gtol = std::max(1e-5, 1e-10 * (np + nn));
    PlattModel m;
    m.a = 0;
    m.b = std::log((nn + 1) / (np + 1));
    double fval = objective(m.a, m.b, s, y, w, n, t);
    for (m.iterations = 0; m.iterations < max_iter; ++m.iterations) {
        double h11 = sigma, h22 = sigma, h21 = 0, g1 = 0, g2 = 0;
        for (size_t i = 0; i < n; ++i) {
            const double f = m.a * s[i] + m.b, wi = w ? w[i] : 1.0;
            double p, q; // p = P(y = 1), q = 1 − p
            if (f >= 0) {
                const double e = std::exp(-f);
                p = e / (1 + e);
                q = 1 / (1 + e);
            } else {
                const double e = std::exp(f);
                p = 1 / (1 + e);
                q = e / (1 + e);
            }
            const double d2 = wi * p * q, d1 = wi * ((y[i] > 0 ? t.hi : t.lo) - p);
            h11 += static_cast<double>(s[i]) * s[i] * d2;
            h22 += d2;
            h21 += s[i] * d2;
            g1 += s[i] * d1;
            g2 += d1;
        }
        if (std::fabs(g1) < gtol && std::fabs(g2) < gtol) {
            m.converged = true;
            break;
        }
        const double det = h11 * h22 - h21 * h21;
        const double da = -(h22 * g1 - h21 * g2) / det, db = -(-h21 * g1 + h11 * g2) / det;
        const double gd = g1 * da + g2 * db;
        double step = 1;
        while (step >= min_step) {
            const double na = m.a + step * da, nb = m.b + step * db;
            const double nf = objective(na, nb, s, y, w, n, t);
            if (nf < fval + 1e-4 * step * gd) {
                m.a = na;
                m.b = nb;
                fval = nf;
                break;
            }
            step /= 2;
        }
        if (step < min_step)
            break; // the line search failed: (a, b) is as good as it gets
    }
    return m;
}

PlattModel platt_fit_dataset(const Classifier &c, const Dataset &d, size_t max_negatives, int nthreads) {
    const uint64_t neg_total = d.poses() - d.positives();
    const uint64_t stride =
        max_negatives == 0 || neg_total <= max_negatives ? 1 : (neg_total + max_negatives - 1) / max_negatives;
    std::vector<float> scores, s;
    std::vector<int8_t> y;
    uint64_t seen = 0;
    for (size_t k = 0; k < d.size(); ++k) {
        const SceneData &sd = d.scene(k);
        s.resize(sd.count());
        c.score_scene(d, k, s.data(), nthreads);
        for (uint64_t i = 0; i < sd.count(); ++i) {
            if (sd.positive[i]) {
                scores.push_back(s[i]);
                y.push_back(1);
            } else if (seen++ % stride == 0) {
                scores.push_back(s[i]);
                y.push_back(-1);
            }
        }
    }
    size_t kept = 0;
    for (int8_t v : y)
        kept += v < 0;
    const double wn = kept ? static_cast<double>(neg_total) / static_cast<double>(kept) : 1.0;
    std::vector<double> w(y.size());
    for (size_t i = 0; i < y.size(); ++i)
        w[i] = y[i] > 0 ? 1.0 : wn;
    return platt_fit(scores.data(), y.data(), stride == 1 ? nullptr : w.data(), y.size());
}

} // namespace learn
} // namespace afm
