// The 1-slack cutting-plane S-SVM for F1 (ssvm.h).
#include "learn/ssvm.h"

#include "learn/f1_argmax.h"
#include "learn/qp.h"

#include <chrono>
#include <cmath>

namespace afm {
namespace learn {
namespace {

// ψ(x, y) − ψ(x, ȳ) of one scene in standardised space, from the most
// violated labelling: +2κ x' for each missed positive, −2κ x' for each chosen
// negative.
void add_constraint(const Dataset &d, size_t s, const F1Argmax &r, double kappa, const Standardizer &z,
                    double beta, std::vector<double> &g) {
    const SceneData &sd = d.scene(s);
    const int n = d.dims();
    std::vector<float> x(n);
    std::vector<double> sum_missed(n, 0.0), sum_chosen(n, 0.0);
    for (uint32_t m : r.missed) {
        d.features(s, sd.positives[m], x.data());
        for (int k = 0; k < n; ++k)
            sum_missed[k] += x[k];
    }
    for (uint32_t c : r.chosen) {
        d.features(s, c, x.data());
        for (int k = 0; k < n; ++k)
            sum_chosen[k] += x[k];
    }
    const double nm = static_cast<double>(r.missed.size()), nc = static_cast<double>(r.chosen.size());
    for (int k = 0; k < n; ++k)
        g[k] += 2 * kappa *
                (((sum_missed[k] - nm * z.mu[k]) - (sum_chosen[k] - nc * z.mu[k])) / z.sigma[k]);
    g[n] += 2 * kappa * (nm - nc) * beta;
}

} // namespace

Counts evaluate_linear(const Dataset &d, const LinearModel &m, float threshold, double tolerance, int nthreads) {
    Counts total;
    std::vector<float> scores;
    for (size_t s = 0; s < d.size(); ++s) {
        const SceneData &sd = d.scene(s);
        scores.resize(sd.count());
        d.score(s, m.w.data(), m.b, scores.data(), nthreads);
        int dims[4];
        afm_pose_iter_dims(sd.it.get(), dims, nullptr);
        total += evaluate(dims, scores.data(), sd.positive.data(), threshold, tolerance);
    }
    return total;
}

namespace {

struct Plane {
    std::vector<double> g; // ψ(y) − ψ(ȳ), averaged over scenes, standardised space
    double loss = 0;       // mean Δ
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The most violated 1-slack constraint at raw model m, and the evaluation of
// m on the training scenes (threshold 0) as a by-product of scoring them;
// the time spent in each step is added to it.
Plane most_violated(const Dataset &train, const Standardizer &z, const LinearModel &m, const SsvmParams &p,
                    Counts *eval, SsvmIteration &it) {
    const int n = train.dims();
    Plane pl;
    pl.g.assign(n + 1, 0.0);
    std::vector<float> scores, pos, neg;
    std::vector<uint32_t> neg_index;
    for (size_t s = 0; s < train.size(); ++s) {
        const SceneData &sd = train.scene(s);
        auto t = Clock::now();
        scores.resize(sd.count());
        train.score(s, m.w.data(), m.b, scores.data(), p.nthreads);
        it.t_score += since(t);
        t = Clock::now();
        if (eval) {
            int dims[4];
            afm_pose_iter_dims(sd.it.get(), dims, nullptr);
            *eval += evaluate(dims, scores.data(), sd.positive.data(), 0.0f, p.tolerance);
        }
        // Scaled scores κ·s, split into positives and negatives.
        const double kappa = 1.0 / std::max<size_t>(1, sd.positives.size());
        pos.clear();
        neg.clear();
        neg_index.clear();
        for (uint64_t i = 0; i < sd.count(); ++i) {
            const float v = static_cast<float>(kappa * scores[i]);
            if (sd.positive[i]) {
                pos.push_back(v);
            } else {
                neg.push_back(v);
                neg_index.push_back(static_cast<uint32_t>(i));
            }
        }
        F1Argmax r = f1_argmax(pos.data(), pos.size(), neg.data(), neg.size());
        for (uint32_t &c : r.chosen)
            c = neg_index[c]; // back to pose indices
        it.t_argmax += since(t);
        t = Clock::now();
        add_constraint(train, s, r, kappa, z, p.bias_feature, pl.g);
        it.t_plane += since(t);
        pl.loss += r.loss;
    }
    const double scale = 1.0 / std::max<size_t>(1, train.size());
    for (double &v : pl.g)
        v *= scale;
    pl.loss *= scale;
    return pl;
}

double dot(const std::vector<double> &a, const std::vector<double> &b) {
    double v = 0;
    for (size_t i = 0; i < a.size(); ++i)
        v += a[i] * b[i];
    return v;
}

} // namespace

SsvmResult train_ssvm(const Dataset &train, const Dataset &valid, const SsvmParams &p,
                      const std::function<void(const SsvmIteration &)> &progress) {
    const auto t0 = std::chrono::steady_clock::now();
    const int n = train.dims();
    const Standardizer z = Standardizer::fit(train);
    // w₀, the centre of the regulariser (0 without a warm start).
    std::vector<double> w0(n + 1, 0.0);
    if (p.init) {
        w0 = z.from_raw(*p.init, p.bias_feature);
        for (double &v : w0)
            v *= p.init_scale;
    }
    std::vector<double> ws = w0; // standardised weights, bias last
    std::vector<Plane> planes;
    Eigen::VectorXd alpha;
    SsvmResult result;

    auto slack_of = [&] {
        double xi = 0;
        for (const Plane &pl : planes)
            xi = std::max(xi, pl.loss - dot(ws, pl.g));
        return xi;
    };
    auto solve = [&] {
        const int k = static_cast<int>(planes.size());
        Eigen::MatrixXd gram(k, k);
        for (int a = 0; a < k; ++a)
            for (int b = 0; b <= a; ++b)
                gram(a, b) = gram(b, a) = dot(planes[a].g, planes[b].g);
        Eigen::VectorXd delta(k);
        for (int a = 0; a < k; ++a)
            delta[a] = planes[a].loss - dot(w0, planes[a].g);
        const int old = static_cast<int>(alpha.size());
        alpha.conservativeResize(k);
        for (int a = old; a < k; ++a)
            alpha[a] = 0;
        solve_dual(gram, delta, p.c, alpha);
        ws = w0;
        for (int a = 0; a < k; ++a)
            for (int j = 0; j <= n; ++j)
                ws[j] += alpha[a] * planes[a].g[j];
    };

    for (int iter = 0; iter < p.max_iterations; ++iter) {
        SsvmIteration it;
        it.iteration = iter;
        it.model = z.to_raw(ws, p.bias_feature);
        Plane pl = most_violated(train, z, it.model, p, &it.train, it);
        it.violation = pl.loss - dot(ws, pl.g);
        it.loss = pl.loss;
        double slack = slack_of();
        auto t = Clock::now();
        if (valid.size() > 0)
            it.valid = evaluate_linear(valid, it.model, 0.0f, p.tolerance, p.nthreads);
        it.t_valid = since(t);
        const bool done = it.violation <= slack + p.epsilon;
        t = Clock::now();
        if (!done) {
            planes.push_back(std::move(pl));
            solve();
            slack = slack_of();
        }
        it.t_qp = since(t);
        double d2 = 0;
        for (int j = 0; j <= n; ++j)
            d2 += (ws[j] - w0[j]) * (ws[j] - w0[j]);
        it.norm = std::sqrt(d2);
        it.slack = slack;
        it.objective = 0.5 * d2 + p.c * slack;
        it.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        result.history.push_back(it);
        if (progress)
            progress(result.history.back());
        if (done) {
            result.converged = true;
            break;
        }
    }
    // Model selection (§5.3): the iteration with the best validation F1.
    for (size_t i = 0; i < result.history.size(); ++i) {
        const Counts &a = valid.size() ? result.history[i].valid : result.history[i].train;
        const Counts &b = valid.size() ? result.history[result.best].valid : result.history[result.best].train;
        if (a.f1() > b.f1())
            result.best = i;
    }
    return result;
}

} // namespace learn
} // namespace afm
