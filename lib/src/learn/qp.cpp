// A primal-dual path-following method for the cutting-plane dual (qp.h), written
// as the minimisation of f(α) = ½αᵀGα − Δᵀα with multipliers z ≥ 0 for
// α ≥ 0 and θ ≥ 0 for Σα ≤ C, whose slack is s = C − Σα:
//     Gα − Δ − z + θ1 = 0,   Σα + s = C,   α∘z = 0,   θs = 0.
// Each Newton step eliminates z, s and θ, leaving the K×K positive definite
// system (G + diag(z/α) + (θ/s)·11ᵀ) dα = r (Nocedal & Wright §16.6).
#include "learn/qp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace afm {
namespace learn {
namespace {

// The centring of each step. Mehrotra's predictor-corrector takes fewer
// steps on well-scaled problems but cycled on the ill-conditioned Gram
// matrices of training (rows 10⁴ apart); a fixed σ never did.
constexpr double kSigma = 0.1;

// Largest t ≤ 1 with v + t·dv ≥ 0.
double max_step(const Eigen::VectorXd &v, const Eigen::VectorXd &dv, double t) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
        if (dv[i] < 0)
            t = std::min(t, -v[i] / dv[i]);
    return t;
}

double max_step(double v, double dv, double t) { return dv < 0 ? std::min(t, -v / dv) : t; }

} // namespace

double solve_dual(const Eigen::MatrixXd &g, const Eigen::VectorXd &delta, double c, Eigen::VectorXd &alpha,
                  DualSolution *info) {
    const Eigen::Index k = delta.size();
    DualSolution out;
    if (k == 0 || !(c > 0)) {
        alpha = Eigen::VectorXd::Zero(k);
        out.converged = true;
        if (info)
            *info = out;
        return 0.0;
    }
    // A strictly feasible start at the centre of the simplex, with
    // multipliers on the scale of the gradient so that no side dominates.
    // α's scale is that of the unconstrained optimum, Δ/G, where that is
    // inside the simplex (a large C binds nothing).
    double a0 = c / static_cast<double>(k + 1);
    const double gmax = g.diagonal().maxCoeff(), dmax = delta.cwiseAbs().maxCoeff();
    if (gmax > 0 && dmax > 0)
        a0 = std::min(a0, dmax / (gmax * static_cast<double>(k)));
    Eigen::VectorXd a = Eigen::VectorXd::Constant(k, a0);
    double s = c - a.sum();
    const double scale = std::max({1.0, delta.cwiseAbs().maxCoeff(), (g * a).cwiseAbs().maxCoeff()});
    Eigen::VectorXd z = Eigen::VectorXd::Constant(k, scale);
    double theta = scale;
    const double n_compl = static_cast<double>(k + 1);

    // The best iterate by its gap: past the floor that rounding in Gα sets,
    // further steps only wander.
    Eigen::VectorXd best = a;
    double best_gap = INFINITY, best_theta = theta;
    int stalled = 0;
    Eigen::MatrixXd m(k, k);
    Eigen::VectorXd rd(k), rhs(k), da(k), dz(k), ga(k);
    for (int step = 0; step < 200; ++step) {
        ga.noalias() = g * a;
        rd = ga - delta - z + Eigen::VectorXd::Constant(k, theta);
        const double rp = a.sum() + s - c; // zero up to rounding: every step keeps it
        const double mu = (a.dot(z) + theta * s) / n_compl;
        // The working set's own duality gap at w = Σ α_k g_k: with the
        // gradient γ = Δ − Gα and ξ = max(0, max γ), primal − dual =
        // C·ξ − αᵀγ ≥ 0, exact and cheap; stop when it is rounding.
        const double xi = std::max(0.0, (delta - ga).maxCoeff());
        const double dual = -0.5 * a.dot(ga) + delta.dot(a);
        const double gap = c * xi - a.dot(delta - ga);
        out.steps = step;
        if (gap < best_gap) {
            best_gap = gap;
            best = a;
            best_theta = theta;
            stalled = 0;
        } else if (best_gap <= 1e-6 * std::max(1.0, std::abs(dual)) && ++stalled >= 5) {
            break; // at the floor rounding leaves (ill-conditioned G)
        }
        if (gap <= 1e-12 * std::max(1.0, std::abs(dual)))
            break;
        m = g;
        m.diagonal().array() += z.array() / a.array();
        m.array() += theta / s;
        Eigen::LLT<Eigen::MatrixXd> llt(m);
        Eigen::LDLT<Eigen::MatrixXd> ldlt;
        const bool use_llt = llt.info() == Eigen::Success;
        if (!use_llt)
            ldlt.compute(m);
        auto solve = [&](const Eigen::VectorXd &rc, double rcs) {
            // rc = target − α∘z (per coordinate), rcs = target − θs.
            rhs = -rd + (rc.array() / a.array()).matrix() - Eigen::VectorXd::Constant(k, (rcs + theta * rp) / s);
            if (use_llt)
                da = llt.solve(rhs);
            else
                da = ldlt.solve(rhs);
            dz = ((rc - z.cwiseProduct(da)).array() / a.array()).matrix();
        };
        // Aim at the point of the central path with complementarity σμ.
        const Eigen::VectorXd rc = Eigen::VectorXd::Constant(k, kSigma * mu) - a.cwiseProduct(z);
        const double rcs = kSigma * mu - theta * s;
        solve(rc, rcs);
        const double ds = -rp - da.sum();
        const double dtheta = (rcs - theta * ds) / s;
        double t = max_step(a, da, 1.0);
        t = max_step(z, dz, t);
        t = max_step(s, ds, t);
        t = max_step(theta, dtheta, t);
        t = std::min(1.0, 0.995 * t);
        if (!std::isfinite(t) || !da.allFinite() || !dz.allFinite() || !std::isfinite(dtheta))
            break;
        a += t * da;
        z += t * dz;
        s += t * ds;
        theta += t * dtheta;
        // Guard the strict interior against rounding.
        a = a.cwiseMax(std::numeric_limits<double>::min());
        z = z.cwiseMax(std::numeric_limits<double>::min());
        s = std::max(s, std::numeric_limits<double>::min());
        theta = std::max(theta, std::numeric_limits<double>::min());
    }
    // Feasible by construction; rounding may leave Σα a hair over C.
    const double used = best.sum();
    if (used > c)
        best *= c / used;
    alpha = best;
    out.theta = best_theta;
    out.dual = alpha.dot(delta) - 0.5 * alpha.dot(g * alpha);
    out.gap = best_gap;
    out.converged = best_gap <= 1e-7 * std::max(1.0, std::abs(out.dual));
    if (info)
        *info = out;
    return out.dual;
}

} // namespace learn
} // namespace afm
