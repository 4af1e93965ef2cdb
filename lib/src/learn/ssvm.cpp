// The 1-slack cutting-plane S-SVM for F1, with a line search (ssvm.h).
#include "learn/ssvm.h"

#include "learn/qp.h"
#include "learn/ssvm_line.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>

namespace afm {
namespace learn {

Counts evaluate_linear(const Dataset &d, const LinearModel &m, float threshold, double tolerance, int nthreads) {
    Counts total;
    std::vector<float> scores;
    for (size_t s = 0; s < d.size(); ++s) {
        const SceneData &sd = d.scene(s);
        scores.resize(sd.count());
        d.score(s, m.w.data(), m.b, scores.data(), nthreads);
        int dims[4];
        afm_pose_iter_dims(sd.it.get(), dims, nullptr);
        total += evaluate(dims, scores.data(), sd.positive.data(), threshold, tolerance, sd.ignore());
    }
    return total;
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double dot(const std::vector<double> &a, const std::vector<double> &b) {
    double v = 0;
    for (size_t i = 0; i < a.size(); ++i)
        v += a[i] * b[i];
    return v;
}

struct Plane {
    std::vector<double> g; // ψ(y) − ψ(ȳ), averaged over scenes, standardised space
    double loss = 0;       // mean Δ
};

// One scene's ψ(x, y) − ψ(x, ȳ) in standardised space: +2κ x' for each
// missed positive, −2κ x' for each chosen negative. The features are summed
// raw and standardised once.
std::vector<double> scene_plane(const Dataset &d, size_t s, const SceneLabelling &l, const Standardizer &z,
                                double beta) {
    const SceneData &sd = d.scene(s);
    const int n = d.dims();
    const double kappa = 1.0 / static_cast<double>(std::max<size_t>(1, sd.positives.size()));
    std::vector<float> x(n);
    std::vector<double> sum_missed(n, 0.0), sum_chosen(n, 0.0);
    for (uint32_t m : l.missed) {
        d.features(s, sd.positives[m], x.data());
        for (int k = 0; k < n; ++k)
            sum_missed[k] += x[k];
    }
    for (uint32_t c : l.chosen) {
        d.features(s, c, x.data());
        for (int k = 0; k < n; ++k)
            sum_chosen[k] += x[k];
    }
    const double nm = static_cast<double>(l.missed.size()), nc = static_cast<double>(l.chosen.size());
    std::vector<double> g(n + 1);
    for (int k = 0; k < n; ++k)
        g[k] = 2 * kappa * (((sum_missed[k] - nm * z.mu[k]) - (sum_chosen[k] - nc * z.mu[k])) / z.sigma[k]);
    g[n] = 2 * kappa * (nm - nc) * beta;
    return g;
}

// The 1-slack plane of the labellings: scenes summed in parallel (the
// feature gathers are the cost), added up in scene order so that the thread
// count cannot change a bit.
Plane plane_of(const Dataset &d, const std::vector<SceneLabelling> &l, const Standardizer &z, double beta,
               int nthreads) {
    std::vector<std::vector<double>> per(d.size());
    for_each_index(d.size(), nthreads, [&](size_t s) { per[s] = scene_plane(d, s, l[s], z, beta); });
    Plane pl;
    pl.g.assign(d.dims() + 1, 0.0);
    for (size_t s = 0; s < d.size(); ++s) {
        for (size_t k = 0; k < pl.g.size(); ++k)
            pl.g[k] += per[s][k];
        pl.loss += l[s].loss;
    }
    const double scale = 1.0 / static_cast<double>(std::max<size_t>(1, d.size()));
    for (double &v : pl.g)
        v *= scale;
    pl.loss *= scale;
    return pl;
}

// Scores of every pose of every scene of d under the raw model m.
std::vector<std::vector<float>> score_all(const Dataset &d, const LinearModel &m, int nthreads) {
    std::vector<std::vector<float>> out(d.size());
    for (size_t s = 0; s < d.size(); ++s) {
        out[s].resize(d.scene(s).count());
        d.score(s, m.w.data(), m.b, out[s].data(), nthreads);
    }
    return out;
}

// Evaluation at threshold 0 from scores already computed.
Counts evaluate_scores(const Dataset &d, const std::vector<std::vector<float>> &scores, double tolerance) {
    Counts total;
    for (size_t s = 0; s < d.size(); ++s) {
        int dims[4];
        afm_pose_iter_dims(d.scene(s).it.get(), dims, nullptr);
        total += evaluate(dims, scores[s].data(), d.scene(s).positive.data(), 0.0f, tolerance, d.scene(s).ignore());
    }
    return total;
}

Line line_of(const Dataset &d, const std::vector<std::vector<float>> &sb,
             const std::vector<std::vector<float>> *sdir) {
    Line line;
    for (size_t s = 0; s < d.size(); ++s)
        line.add(d.scene(s), sb[s].data(), sdir ? (*sdir)[s].data() : nullptr);
    return line;
}

// The cutting-plane working set and its dual QP (qp.h), for
// min ½‖w − w₀‖² + C ξ: losses Δ_k − w₀·g_k, w = w₀ + Σ α_k g_k.
class WorkingSet {
  public:
    WorkingSet(const std::vector<double> &w0, double c) : w0_(w0), c_(c) {}
    void add(Plane pl) { planes_.push_back(std::move(pl)); }
    const Plane *last() const { return planes_.empty() ? nullptr : &planes_.back(); }
    // Solves the QP; returns its dual objective, w_qp into w.
    double solve(std::vector<double> &w) {
        const int k = static_cast<int>(planes_.size());
        gram_.conservativeResize(k, k);
        for (int b = 0; b < k; ++b)
            gram_(k - 1, b) = gram_(b, k - 1) = dot(planes_[k - 1].g, planes_[b].g);
        Eigen::VectorXd delta(k);
        for (int a = 0; a < k; ++a)
            delta[a] = planes_[a].loss - dot(w0_, planes_[a].g);
        const int old = static_cast<int>(alpha_.size());
        alpha_.conservativeResize(k);
        for (int a = old; a < k; ++a)
            alpha_[a] = 0;
        const double dual = solve_dual(gram_, delta, c_, alpha_);
        w = w0_;
        for (int a = 0; a < k; ++a)
            for (size_t j = 0; j < w.size(); ++j)
                w[j] += alpha_[a] * planes_[a].g[j];
        return dual;
    }
    // ξ at w: the most violated plane of the working set, or 0.
    double slack(const std::vector<double> &w) const {
        double xi = 0;
        for (const Plane &pl : planes_)
            xi = std::max(xi, pl.loss - dot(w, pl.g));
        return xi;
    }

  private:
    std::vector<double> w0_;
    double c_;
    std::vector<Plane> planes_;
    Eigen::MatrixXd gram_;
    Eigen::VectorXd alpha_;
};

double norm2(const std::vector<double> &a, const std::vector<double> &b) {
    double v = 0;
    for (size_t i = 0; i < a.size(); ++i)
        v += (a[i] - b[i]) * (a[i] - b[i]);
    return v;
}

// The model and what is known about it: standardised weights, scores of
// every training pose, its risk, objective and evaluations.
struct Iterate {
    std::vector<double> w;
    std::vector<std::vector<float>> scores;
    double risk = 0, objective = 0;
    Counts train, valid;
};

// ½‖u + λd‖² as a function of λ.
LineQuadratic quadratic(const std::vector<double> &u, const std::vector<double> &d) {
    LineQuadratic q;
    for (size_t j = 0; j < u.size(); ++j) {
        q.uu += u[j] * u[j];
        q.ud += u[j] * d[j];
        q.dd += d[j] * d[j];
    }
    return q;
}

// The bias bracket in raw score units: from every positive a unit below 0 up
// to 10·P negatives above it (more positives than that is never F1-optimal
// here, and the cost of an argmax grows with the negatives it may choose).
void bias_bracket(const Dataset &d, const std::vector<std::vector<float>> &scores, double &lo, double &hi) {
    float top_pos = -INFINITY;
    std::vector<float> neg;
    size_t positives = 0;
    for (size_t s = 0; s < d.size(); ++s) {
        const SceneData &sd = d.scene(s);
        positives += sd.positives.size();
        for (uint64_t i = 0; i < sd.count(); ++i)
            if (sd.positive[i])
                top_pos = std::max(top_pos, scores[s][i]);
            else
                neg.push_back(scores[s][i]);
    }
    lo = std::min(0.0, -static_cast<double>(top_pos) - 1);
    const size_t k = std::min(neg.size(), 10 * std::max<size_t>(1, positives));
    hi = 1;
    if (k > 0) {
        std::nth_element(neg.begin(), neg.begin() + static_cast<long>(k - 1), neg.end(), std::greater<float>());
        hi = -static_cast<double>(neg[k - 1]);
    }
    hi = std::max(hi, lo + 1e-3);
}

// J along w + λd with the bias weight re-optimised at every λ:
// φ(λ) = min_t J(w + λd + t·e_bias). J is jointly convex, so φ is convex,
// and by the envelope theorem its slope is J's slope along d at the best t.
// The bias step costs no scoring: it shifts every score by t·β.
struct ProfilePoint {
    double lambda = 0, shift = 0;              // λ, and the bias shift in raw score units
    double objective = 0, risk = 0, slope = 0; // φ(λ), R there, dφ/dλ
    std::vector<SceneLabelling> labellings;    // the argmax there
};

class Profile {
  public:
    Profile(const Dataset &train, const std::vector<std::vector<float>> &sb, const std::vector<std::vector<float>> &sd,
            const LineQuadratic &q, double d_bias, const std::vector<double> &u, const SsvmParams &p)
        : train_(train), sb_(sb), sd_(sd), q_(q), d_bias_(d_bias), u_bias_(u.back()), p_(p), base_(sb.size()) {}

    ProfilePoint at(double lambda) {
        for (size_t s = 0; s < sb_.size(); ++s) {
            base_[s].resize(sb_[s].size());
            for (size_t i = 0; i < sb_[s].size(); ++i)
                base_[s][i] = static_cast<float>(static_cast<double>(sb_[s][i]) + lambda * sd_[s][i]);
        }
        double lo, hi;
        bias_bracket(train_, base_, lo, hi);
        Line line;
        for (size_t s = 0; s < train_.size(); ++s)
            line.add_shift(train_.scene(s), base_[s].data(), lo, hi);
        // ½‖v + τ e‖² along τ = (lo + μ(hi − lo))/β, v = u + λd.
        const double beta = p_.bias_feature, v_bias = u_bias_ + lambda * d_bias_;
        const double t_lo = lo / beta, t_w = (hi - lo) / beta;
        LineQuadratic qb;
        qb.uu = 2 * q_.value(lambda) + 2 * v_bias * t_lo + t_lo * t_lo;
        qb.ud = (v_bias + t_lo) * t_w;
        qb.dd = t_w * t_w;
        const LineMinimum m = minimise_on_line(line, qb, p_.c, p_.line_evaluations, p_.nthreads, p_.line_tolerance);
        evaluations_ += m.evaluations + 1;
        ProfilePoint pt;
        pt.lambda = lambda;
        pt.shift = lo + m.at.lambda * (hi - lo);
        pt.objective = m.objective;
        pt.risk = m.at.risk;
        line.at(m.at.lambda, p_.nthreads, &pt.labellings);
        // dR/dλ of that labelling: 2κ (Σ_chosen s_d − Σ_missed s_d), mean over scenes.
        double slope = 0;
        for (size_t s = 0; s < train_.size(); ++s) {
            const SceneData &sd = train_.scene(s);
            double ds = 0;
            for (uint32_t c : pt.labellings[s].chosen)
                ds += sd_[s][c];
            for (uint32_t k : pt.labellings[s].missed)
                ds -= sd_[s][sd.positives[k]];
            slope += 2 * ds / static_cast<double>(std::max<size_t>(1, sd.positives.size()));
        }
        slope /= static_cast<double>(std::max<size_t>(1, train_.size()));
        pt.slope = q_.slope(lambda) + (pt.shift / beta) * d_bias_ + p_.c * slope;
        return pt;
    }
    int evaluations() const { return evaluations_; }

  private:
    const Dataset &train_;
    const std::vector<std::vector<float>> &sb_, &sd_;
    LineQuadratic q_;
    double d_bias_, u_bias_;
    const SsvmParams &p_;
    std::vector<std::vector<float>> base_;
    int evaluations_ = 0;
};

// Where a line search ended: λ along d, the bias shift (raw score units)
// on top, J and R there; and the next plane when the search cut one.
struct Step {
    double lambda = 1, shift = 0, objective = 0, risk = 0;
    int evaluations = 0;
    Plane plane; // empty: cut it on the segment to w_qp
};

// The search along d with the bias re-optimised at every λ. The next plane is
// cut at the profile's point a little further on, λ + μ(1 − λ), with its own
// best bias, unless that repeats the last plane (x and w_qp both stayed):
// then it is left to the segment rule.
Step profile_step(const Dataset &train, const Standardizer &z, const std::vector<std::vector<float>> &sb,
                  const std::vector<std::vector<float>> &sd, const LineQuadratic &q, double d_bias,
                  const std::vector<double> &u, const Plane *last, const SsvmParams &p, SsvmIteration &it) {
    Profile profile(train, sb, sd, q, d_bias, u, p);
    ProfilePoint best;
    best.objective = INFINITY;
    minimise_convex(
        [&](double l) {
            ProfilePoint pt = profile.at(l);
            const ConvexPoint cp{l, pt.objective, pt.slope};
            if (pt.objective < best.objective)
                best = std::move(pt);
            return cp;
        },
        p.line_evaluations, p.line_tolerance);
    Step st;
    st.lambda = best.lambda;
    st.shift = best.shift;
    st.objective = best.objective;
    st.risk = best.risk;
    const std::vector<SceneLabelling> cut = profile.at(best.lambda + p.plane_offset * (1 - best.lambda)).labellings;
    st.evaluations = profile.evaluations();
    const auto t = Clock::now();
    Plane pl = plane_of(train, cut, z, p.bias_feature, p.nthreads);
    it.t_plane += since(t);
    if (!last || pl.loss != last->loss || pl.g != last->g)
        st.plane = std::move(pl);
    return st;
}

// The search along d alone, or for the plain algorithm the full step, whose
// argmax at w_qp is also the next plane.
Step line_step(const Dataset &train, const Standardizer &z, const std::vector<std::vector<float>> &sb,
               const std::vector<std::vector<float>> &sd, const LineQuadratic &q, const SsvmParams &p,
               SsvmIteration &it) {
    const Line line = line_of(train, sb, &sd);
    LineMinimum m;
    Plane plane;
    if (p.line_search) {
        m = minimise_on_line(line, q, p.c, p.line_evaluations, p.nthreads, p.line_tolerance);
    } else {
        std::vector<SceneLabelling> labellings;
        m.at = line.at(1, p.nthreads, &labellings);
        m.objective = q.value(1) + p.c * m.at.risk;
        m.evaluations = 1;
        const auto t = Clock::now();
        plane = plane_of(train, labellings, z, p.bias_feature, p.nthreads);
        it.t_plane += since(t);
    }
    Step st;
    st.plane = std::move(plane);
    st.lambda = m.at.lambda;
    st.objective = m.objective;
    st.risk = m.at.risk;
    st.evaluations = m.evaluations;
    return st;
}

// x += λd + shift·e_bias, scores moved alike (no rescoring); sd becomes the
// scores of w_qp − x (sd + old x − new x), for the segment rule's plane.
void move(Iterate &x, const Step &st, const std::vector<double> &d, std::vector<std::vector<float>> &sd,
          const SsvmParams &p) {
    for (size_t j = 0; j < x.w.size(); ++j)
        x.w[j] += st.lambda * d[j];
    x.w.back() += st.shift / p.bias_feature;
    for (size_t s = 0; s < sd.size(); ++s)
        for (size_t i = 0; i < sd[s].size(); ++i) {
            const double old = x.scores[s][i];
            x.scores[s][i] = static_cast<float>(old + st.lambda * sd[s][i] + st.shift);
            sd[s][i] = static_cast<float>(old + sd[s][i] - x.scores[s][i]);
        }
    x.risk = st.risk;
    x.objective = st.objective;
}

// One step of the loop after the QP gave w_qp: the line search from x
// towards w_qp, x moved to its minimum when J falls there (always, for the
// plain algorithm), and the next cutting plane. Unless the search cut it,
// the plane is cut at (1 − μ) x + μ w_qp (OCAS; at x = w_qp for the plain
// algorithm). Sets moved when x changed; fills the iteration's timings.
Plane advance(const Dataset &train, const Standardizer &z, const std::vector<double> &w0,
              const std::vector<double> &wq, const Plane *last, const SsvmParams &p, Iterate &x, SsvmIteration &it,
              bool &moved) {
    const size_t n = x.w.size() - 1;
    std::vector<double> d(n + 1), u(n + 1);
    for (size_t j = 0; j <= n; ++j) {
        d[j] = wq[j] - x.w[j];
        u[j] = x.w[j] - w0[j];
    }
    // Score d once: then every point of the line is an argmax away.
    auto t = Clock::now();
    std::vector<std::vector<float>> sd = score_all(train, z.to_raw(d, p.bias_feature), p.nthreads);
    it.t_score += since(t);
    t = Clock::now();
    const LineQuadratic q = quadratic(u, d);
    const double plane_before = it.t_plane; // the searches may cut the plane themselves
    Step st = p.line_search && p.bias_search ? profile_step(train, z, x.scores, sd, q, d[n], u, last, p, it)
                                             : line_step(train, z, x.scores, sd, q, p, it);
    it.lambda = st.lambda;
    it.line_evaluations = st.evaluations;
    it.t_line += since(t) - (it.t_plane - plane_before);
    t = Clock::now();
    moved = (st.lambda > 0 || st.shift != 0) && (!p.line_search || st.objective < x.objective);
    if (moved) {
        move(x, st, d, sd, p);
        x.train = evaluate_scores(train, x.scores, p.tolerance);
    }
    if (st.plane.g.empty()) {
        std::vector<SceneLabelling> labellings;
        line_of(train, x.scores, &sd).at(p.line_search ? p.plane_offset : 0.0, p.nthreads, &labellings);
        it.t_argmax += since(t);
        t = Clock::now();
        st.plane = plane_of(train, labellings, z, p.bias_feature, p.nthreads);
        it.t_plane += since(t);
    } else {
        it.t_argmax += since(t);
    }
    return std::move(st.plane);
}

} // namespace

SsvmResult train_ssvm(const Dataset &train, const Dataset &valid, const SsvmParams &p,
                      const std::function<void(const SsvmIteration &)> &progress) {
    const auto t0 = Clock::now();
    const int n = train.dims();
    const Standardizer z = Standardizer::fit(train);
    // w₀, the centre of the regulariser (0 without a warm start).
    std::vector<double> w0(n + 1, 0.0);
    if (p.init) {
        w0 = z.from_raw(*p.init, p.bias_feature);
        for (double &v : w0)
            v *= p.init_scale;
    }
    WorkingSet ws(w0, p.c);
    SsvmResult result;
    SsvmIteration it;

    // The start: w₀ scored, its risk and the first plane from one argmax.
    Iterate x;
    x.w = w0;
    auto t = Clock::now();
    x.scores = score_all(train, z.to_raw(x.w, p.bias_feature), p.nthreads);
    it.t_score += since(t);
    t = Clock::now();
    std::vector<SceneLabelling> labellings;
    x.risk = line_of(train, x.scores, nullptr).at(0, p.nthreads, &labellings).risk;
    x.objective = p.c * x.risk;
    x.train = evaluate_scores(train, x.scores, p.tolerance);
    it.t_argmax += since(t);
    t = Clock::now();
    Plane next = plane_of(train, labellings, z, p.bias_feature, p.nthreads);
    it.t_plane += since(t);
    bool moved = true; // x changed since it was last evaluated on the validation rooms

    for (int iter = 0; iter < p.max_iterations; ++iter) {
        it.iteration = iter;
        it.model = z.to_raw(x.w, p.bias_feature);
        t = Clock::now();
        if (moved && valid.size() > 0)
            x.valid = evaluate_linear(valid, it.model, 0.0f, p.tolerance, p.nthreads);
        moved = false;
        it.t_valid += since(t);
        it.train = x.train;
        it.valid = x.valid;
        it.objective = x.objective;
        it.risk = x.risk;
        it.norm = std::sqrt(norm2(x.w, w0));
        it.loss = next.loss;
        it.violation = next.loss - dot(x.w, next.g);

        t = Clock::now();
        ws.add(std::move(next));
        std::vector<double> wq;
        it.dual = ws.solve(wq);
        it.slack = ws.slack(wq);
        it.gap = x.objective - it.dual;
        it.t_qp += since(t);
        const bool done = it.gap <= p.c * p.epsilon;
        if (!done && iter + 1 < p.max_iterations)
            next = advance(train, z, w0, wq, ws.last(), p, x, it, moved);
        it.seconds = since(t0);
        result.history.push_back(it);
        // Model selection (§5.3): the iteration with the best validation F1
        // (training F1 without validation rooms), the first on a tie.
        const auto f1 = [&](const SsvmIteration &x) { return (valid.size() ? x.valid : x.train).f1(); };
        if (f1(result.history.back()) > f1(result.history[result.best]))
            result.best = result.history.size() - 1;
        result.history.back().best = result.best;
        if (progress)
            progress(result.history.back());
        if (done) {
            result.converged = true;
            break;
        }
        it = SsvmIteration{};
    }
    return result;
}

} // namespace learn
} // namespace afm
