// The risk along a line and its minimisation (ssvm_line.h).
#include "learn/ssvm_line.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

namespace afm {
namespace learn {

void for_each_index(size_t n, int nthreads, const std::function<void(size_t)> &fn) {
    int k = nthreads > 0 ? nthreads : static_cast<int>(std::thread::hardware_concurrency());
    k = std::max(1, std::min<int>(k, static_cast<int>(n)));
    if (k == 1) {
        for (size_t i = 0; i < n; ++i)
            fn(i);
        return;
    }
    std::atomic<size_t> next{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
        for (size_t i; (i = next.fetch_add(1)) < n;) {
            try {
                fn(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error)
                    error = std::current_exception();
                next = n; // stop handing out work
            }
        }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < k; ++i)
        pool.emplace_back(worker);
    worker();
    for (std::thread &t : pool)
        t.join();
    if (error)
        std::rethrow_exception(error);
}

template <typename B, typename D> void Line::add_with(const SceneData &sd, B base, D dir) {
    LineScene ls;
    const size_t p = sd.positives.size();
    ls.kappa = 1.0 / static_cast<double>(std::max<size_t>(1, p));
    // f1_argmax ignores negatives scoring (κ-scaled) at most −1/(2(2P+1));
    // a negative below twice that at both ends of [0, 1] stays below it in
    // between (the score is linear in λ), whatever the rounding.
    const double bound = 2 * (p == 0 ? -0.5 : -0.5 / (2.0 * static_cast<double>(p) + 1.0));
    ls.pos_b.reserve(p);
    ls.pos_d.reserve(p);
    for (uint64_t i = 0; i < sd.count(); ++i) {
        const float b = base(i), d = dir(i);
        if (sd.positive[i]) {
            ls.pos_b.push_back(b);
            ls.pos_d.push_back(d);
        } else if (ls.kappa * std::max(static_cast<double>(b), static_cast<double>(b) + d) > bound) {
            ls.neg_b.push_back(b);
            ls.neg_d.push_back(d);
            ls.neg_index.push_back(static_cast<uint32_t>(i));
        }
    }
    scenes_.push_back(std::move(ls));
}

void Line::add(const SceneData &sd, const float *sb, const float *sdir) {
    add_with(
        sd, [sb](uint64_t i) { return sb[i]; }, [sdir](uint64_t i) { return sdir ? sdir[i] : 0.0f; });
}

void Line::add_shift(const SceneData &sd, const float *sb, double lo, double hi) {
    const float d = static_cast<float>(hi - lo);
    add_with(
        sd, [sb, lo](uint64_t i) { return static_cast<float>(sb[i] + lo); }, [d](uint64_t) { return d; });
}

namespace {

// κ-scaled scores at λ, as the plain loop computes them (float of κ·s).
void scaled(const std::vector<float> &b, const std::vector<float> &d, double kappa, double lambda,
            std::vector<float> &out) {
    out.resize(b.size());
    for (size_t i = 0; i < b.size(); ++i)
        out[i] = static_cast<float>(kappa * (lambda == 0 ? static_cast<double>(b[i])
                                                         : static_cast<double>(b[i]) + lambda * d[i]));
}

} // namespace

RiskAt Line::at(double lambda, int nthreads, std::vector<SceneLabelling> *labellings) const {
    const size_t n = scenes_.size();
    std::vector<double> risk(n, 0.0), slope(n, 0.0);
    if (labellings)
        labellings->assign(n, SceneLabelling{});
    for_each_index(n, nthreads, [&](size_t s) {
        const LineScene &ls = scenes_[s];
        std::vector<float> pos, neg;
        scaled(ls.pos_b, ls.pos_d, ls.kappa, lambda, pos);
        scaled(ls.neg_b, ls.neg_d, ls.kappa, lambda, neg);
        F1Argmax r = f1_argmax(pos.data(), pos.size(), neg.data(), neg.size());
        // H = Δ − 2 Σ_missed κs + 2 Σ_chosen κs, so dH/dλ = 2κ (Σ_chosen d − Σ_missed d).
        double ds = 0;
        for (uint32_t c : r.chosen)
            ds += ls.neg_d[c];
        for (uint32_t m : r.missed)
            ds -= ls.pos_d[m];
        risk[s] = r.value;
        slope[s] = 2 * ls.kappa * ds;
        if (labellings) {
            SceneLabelling &l = (*labellings)[s];
            l.loss = r.loss;
            l.missed = std::move(r.missed); // indices into the positives
            l.chosen.resize(r.chosen.size());
            for (size_t k = 0; k < r.chosen.size(); ++k)
                l.chosen[k] = ls.neg_index[r.chosen[k]]; // back to pose indices
        }
    });
    RiskAt out;
    out.lambda = lambda;
    for (size_t s = 0; s < n; ++s) {
        out.risk += risk[s];
        out.slope += slope[s];
    }
    const double scale = 1.0 / static_cast<double>(std::max<size_t>(1, n));
    out.risk *= scale;
    out.slope *= scale;
    return out;
}

ConvexMinimum minimise_convex(const std::function<ConvexPoint(double)> &f, int evaluations, double tolerance) {
    ConvexMinimum best;
    auto eval = [&](double x) {
        const ConvexPoint pt = f(x);
        if (best.evaluations == 0 || pt.value < best.at.value)
            best.at = pt;
        ++best.evaluations;
        return pt;
    };
    // A non-negative slope at 0 means the minimum is at 0, a non-positive
    // one at 1 that it is at 1 (convexity).
    ConvexPoint lo = eval(0);
    best.lower = lo.value;
    if (lo.slope >= 0 || evaluations < 2) {
        best.lower = lo.slope >= 0 ? lo.value : -INFINITY;
        return best;
    }
    ConvexPoint hi = eval(1);
    if (hi.slope <= 0) {
        best.lower = best.at.value;
        return best;
    }
    const double start = lo.value;
    int slow = 0; // steps in a row that did not halve the bracket
    while (best.evaluations < evaluations) {
        // The tangents at the bracket's ends bound f from below and meet
        // where that bound is least: stop once the best value is within
        // tolerance of it, else evaluate there (at a kink of a piecewise-
        // linear f that is the kink itself), or bisect when the tangents have
        // twice failed to halve the bracket.
        const double x = (hi.value - lo.value + lo.slope * lo.x - hi.slope * hi.x) / (lo.slope - hi.slope);
        best.lower = std::min(best.at.value, lo.value + lo.slope * (x - lo.x));
        if (best.at.value - best.lower <= tolerance * (start - best.at.value) + 1e-15 * std::fabs(start))
            break;
        const double w = hi.x - lo.x;
        const double next = slow >= 2 ? lo.x + 0.5 * w : std::min(std::max(x, lo.x + 1e-9 * w), hi.x - 1e-9 * w);
        const ConvexPoint m = eval(next);
        if (m.slope > 0)
            hi = m;
        else if (m.slope < 0)
            lo = m;
        else
            break;
        slow = hi.x - lo.x > 0.5 * w ? slow + 1 : 0;
    }
    return best;
}

LineMinimum minimise_on_line(const Line &line, const LineQuadratic &q, double c, int evaluations, int nthreads,
                             double tolerance) {
    RiskAt at_best;
    const ConvexMinimum m = minimise_convex(
        [&](double lambda) {
            const RiskAt r = line.at(lambda, nthreads);
            const ConvexPoint pt{lambda, q.value(lambda) + c * r.risk, q.slope(lambda) + c * r.slope};
            if (lambda == 0 || pt.value < q.value(at_best.lambda) + c * at_best.risk)
                at_best = r;
            return pt;
        },
        evaluations, tolerance);
    LineMinimum out;
    out.at = at_best;
    out.objective = m.at.value;
    out.lower = m.lower;
    out.evaluations = m.evaluations;
    return out;
}

} // namespace learn
} // namespace afm
