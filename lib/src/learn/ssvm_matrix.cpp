// The 1-slack cutting-plane S-SVM for F1 on a feature matrix (ssvm_matrix.h).
#include "learn/ssvm_matrix.h"

#include "common/internal.h"
#include "afm_support/parallel.h"
#include "learn/f1_argmax.h"
#include "learn/qp.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

namespace afm {
namespace learn {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Column means and spreads over every row; inv_sigma 0 drops a constant column.
struct Columns {
    std::vector<double> mu, inv_sigma;
};

Columns standardise(const FeatureMatrix &m) {
    const size_t d = static_cast<size_t>(m.dims);
    Columns c;
    c.mu.assign(d, 0.0);
    c.inv_sigma.assign(d, 0.0);
    std::vector<double> sq(d, 0.0);
    for (uint64_t i = 0; i < m.rows; ++i) {
        const float *x = m.row(i);
        for (size_t j = 0; j < d; ++j) {
            c.mu[j] += x[j];
            sq[j] += static_cast<double>(x[j]) * x[j];
        }
    }
    const double n = static_cast<double>(m.rows);
    for (size_t j = 0; j < d; ++j) {
        c.mu[j] /= n;
        const double var = std::max(0.0, sq[j] / n - c.mu[j] * c.mu[j]);
        const double sigma = std::sqrt(var);
        c.inv_sigma[j] = sigma > 1e-12 * std::max(1.0, std::abs(c.mu[j])) ? 1.0 / sigma : 0.0;
    }
    return c;
}

// Standardised weights (bias weight last) as a model over raw features.
MatrixModel to_raw(const std::vector<double> &v, const Columns &c, double bias) {
    const size_t d = c.mu.size();
    MatrixModel out;
    out.w.resize(d);
    out.b = v[d] * bias;
    for (size_t j = 0; j < d; ++j) {
        out.w[j] = v[j] * c.inv_sigma[j];
        out.b -= out.w[j] * c.mu[j];
    }
    return out;
}

struct Plane {
    std::vector<double> g; // ψ(y) − ψ(ȳ), standardised, bias last
    double loss = 0;       // Δ(ȳ), percent
};

// ψ(y) − ψ(ȳ) = (100/n)(Σ_missed x' − Σ_chosen x'): summed raw, in row
// order, standardised once. Serial, so no thread count changes a bit.
Plane plane_of(const FeatureMatrix &m, const std::vector<uint64_t> &missed, const std::vector<uint64_t> &chosen,
               const Columns &c, double bias, double loss) {
    const size_t d = static_cast<size_t>(m.dims);
    std::vector<double> sm(d, 0.0), sc(d, 0.0);
    for (uint64_t r : missed)
        for (size_t j = 0; j < d; ++j)
            sm[j] += m.row(r)[j];
    for (uint64_t r : chosen)
        for (size_t j = 0; j < d; ++j)
            sc[j] += m.row(r)[j];
    const double k = 100.0 / static_cast<double>(m.rows);
    const double nm = static_cast<double>(missed.size()), nc = static_cast<double>(chosen.size());
    Plane pl;
    pl.g.resize(d + 1);
    for (size_t j = 0; j < d; ++j)
        pl.g[j] = k * ((sm[j] - nm * c.mu[j]) - (sc[j] - nc * c.mu[j])) * c.inv_sigma[j];
    pl.g[d] = k * (nm - nc) * bias;
    pl.loss = 100.0 * loss;
    return pl;
}

double dot(const std::vector<double> &a, const std::vector<double> &b) {
    double v = 0;
    for (size_t i = 0; i < a.size(); ++i)
        v += a[i] * b[i];
    return v;
}

} // namespace

std::vector<float> score_rows(const FeatureMatrix &m, const MatrixModel &model, int nthreads) {
    std::vector<float> out(m.rows);
    const size_t d = static_cast<size_t>(m.dims);
    afm_support::parallel_for(m.rows, afm_support::thread_count(nthreads), [&](size_t b, size_t e, int) {
        for (size_t i = b; i < e; ++i) {
            const float *x = m.row(i);
            double s = model.b;
            for (size_t j = 0; j < d; ++j)
                s += model.w[j] * x[j];
            out[i] = static_cast<float>(s);
        }
    });
    return out;
}

MatrixSsvmResult train_matrix_ssvm(const FeatureMatrix &m, const MatrixSsvmParams &p,
                                   const std::function<void(const MatrixSsvmIteration &)> &progress) {
    if (!(p.c > 0) || !std::isfinite(p.c))
        fail(AFM_EINVAL, "ssvm: C must be positive and finite, got %g", p.c);
    if (!(p.epsilon > 0) || !std::isfinite(p.epsilon))
        fail(AFM_EINVAL, "ssvm: epsilon must be positive and finite, got %g", p.epsilon);
    if (!std::isfinite(p.bias))
        fail(AFM_EINVAL, "ssvm: the bias feature must be finite, got %g", p.bias);
    if (p.max_iterations < 1)
        fail(AFM_EINVAL, "ssvm: max_iterations must be at least 1, got %d", p.max_iterations);
    const uint64_t npos = m.positives();
    if (m.rows == 0 || m.dims < 1 || npos == 0 || npos == m.rows)
        fail(AFM_EINVAL, "ssvm: training needs positive and negative rows (%llu of %llu positive)",
             static_cast<unsigned long long>(npos), static_cast<unsigned long long>(m.rows));
    const auto t0 = Clock::now();
    const Columns cols = standardise(m);
    const size_t d = static_cast<size_t>(m.dims);
    // Rows by class, for the argmax.
    std::vector<uint64_t> pos_rows, neg_rows;
    pos_rows.reserve(npos);
    neg_rows.reserve(m.rows - npos);
    for (uint64_t i = 0; i < m.rows; ++i)
        (m.y[i] > 0 ? pos_rows : neg_rows).push_back(i);
    std::vector<float> pos_s(pos_rows.size()), neg_s(neg_rows.size());
    // f1_argmax scores ψ with ±1 labels and Δ in [0, 1]; here ψ has ±50/n and
    // Δ is in percent, so its scores are s · 0.5/n and its value R/100.
    const double kappa = 0.5 / static_cast<double>(m.rows);

    std::vector<Plane> planes;
    Eigen::MatrixXd gram;
    std::vector<double> v(d + 1, 0.0); // w_0 = 0
    MatrixSsvmResult result;
    double best = INFINITY, last_dual = -INFINITY;
    for (int t = 0; t < p.max_iterations; ++t) {
        MatrixSsvmIteration it;
        it.iteration = t;
        const MatrixModel model = to_raw(v, cols, p.bias);
        auto tt = Clock::now();
        const std::vector<float> s = score_rows(m, model, p.nthreads);
        it.t_score = since(tt);
        tt = Clock::now();
        for (size_t i = 0; i < pos_rows.size(); ++i)
            pos_s[i] = static_cast<float>(s[pos_rows[i]] * kappa);
        for (size_t i = 0; i < neg_rows.size(); ++i)
            neg_s[i] = static_cast<float>(s[neg_rows[i]] * kappa);
        const F1Argmax am = f1_argmax(pos_s.data(), pos_s.size(), neg_s.data(), neg_s.size());
        it.t_argmax = since(tt);
        tt = Clock::now();
        std::vector<uint64_t> missed(am.missed.size()), chosen(am.chosen.size());
        for (size_t i = 0; i < missed.size(); ++i)
            missed[i] = pos_rows[am.missed[i]];
        for (size_t i = 0; i < chosen.size(); ++i)
            chosen[i] = neg_rows[am.chosen[i]];
        std::sort(missed.begin(), missed.end());
        std::sort(chosen.begin(), chosen.end());
        Plane pl = plane_of(m, missed, chosen, cols, p.bias, am.loss);
        it.t_plane = since(tt);
        // The exact risk at w_t is the new plane's violation there.
        it.risk = std::max(0.0, pl.loss - dot(v, pl.g));
        it.loss = pl.loss;
        it.primal = 0.5 * dot(v, v) + p.c * it.risk;
        best = std::min(best, it.primal);
        it.best_primal = best;
        // w_t is the optimum of the last working set, whose dual D_{t−1}
        // bounds min J from below: J(w_t) − D_{t−1} ≤ C·ε certifies w_t.
        // (Not the best J so far: near w = 0 the F1 objective is flat, and
        // the best J is often w = 0 itself, within C·ε but useless.)
        it.gap = it.primal - last_dual;
        it.dual = last_dual;
        if (it.gap <= p.c * p.epsilon) {
            result.model = model;
            result.converged = true;
            it.seconds = since(t0);
            result.history.push_back(it);
            if (progress)
                progress(it);
            break;
        }
        tt = Clock::now();
        planes.push_back(std::move(pl));
        const Eigen::Index k = static_cast<Eigen::Index>(planes.size());
        gram.conservativeResize(k, k);
        for (Eigen::Index a = 0; a < k; ++a)
            gram(k - 1, a) = gram(a, k - 1) = dot(planes[static_cast<size_t>(k - 1)].g, planes[static_cast<size_t>(a)].g);
        Eigen::VectorXd delta(k), alpha;
        for (Eigen::Index a = 0; a < k; ++a)
            delta[a] = planes[static_cast<size_t>(a)].loss;
        DualSolution qp;
        last_dual = solve_dual(gram, delta, p.c, alpha, &qp);
        it.slack = qp.theta;
        it.qp_steps = qp.steps;
        std::fill(v.begin(), v.end(), 0.0);
        for (Eigen::Index a = 0; a < k; ++a)
            for (size_t j = 0; j <= d; ++j)
                v[j] += alpha[a] * planes[static_cast<size_t>(a)].g[j];
        it.t_qp = since(tt);
        it.seconds = since(t0);
        result.model = model; // the last model, until one is certified
        result.history.push_back(it);
        if (progress)
            progress(it);
    }
    return result;
}

BinaryCounts count_at(const std::vector<float> &scores, const std::vector<int8_t> &y, double threshold) {
    BinaryCounts c;
    for (size_t i = 0; i < scores.size(); ++i) {
        const bool pred = scores[i] > threshold;
        if (y[i] > 0)
            (pred ? c.tp : c.fn)++;
        else if (pred)
            c.fp++;
    }
    return c;
}

double best_threshold(const std::vector<float> &scores, const std::vector<int8_t> &y, double *f1) {
    std::vector<uint64_t> order(scores.size());
    std::iota(order.begin(), order.end(), uint64_t(0));
    std::sort(order.begin(), order.end(), [&](uint64_t a, uint64_t b) { return scores[a] > scores[b]; });
    uint64_t p = 0;
    for (int8_t v : y)
        p += v > 0;
    // Predict the top i rows positive, cutting only between distinct scores.
    double best_f1 = 0, best_t = order.empty() ? 0.0 : static_cast<double>(scores[order[0]]) + 1.0;
    uint64_t tp = 0;
    for (size_t i = 0; i < order.size(); ++i) {
        tp += y[order[i]] > 0;
        const bool cut = i + 1 == order.size() || scores[order[i + 1]] < scores[order[i]];
        if (!cut)
            continue;
        const double f = p ? 2.0 * static_cast<double>(tp) / static_cast<double>(p + i + 1) : 0.0;
        if (f > best_f1) {
            best_f1 = f;
            best_t = i + 1 == order.size() ? static_cast<double>(scores[order[i]]) - 1.0
                                           : 0.5 * (static_cast<double>(scores[order[i]]) + scores[order[i + 1]]);
        }
    }
    if (f1)
        *f1 = best_f1;
    return best_t;
}

} // namespace learn
} // namespace afm
