// The cutting-plane dual QP: feasibility and the KKT conditions on random
// problems, a known closed-form case, and the optimum of a brute-force
// enumeration of every face of the feasible set on small problems.
#include "learn/qp.h"

#include <gtest/gtest.h>

#include <random>

using afm::learn::DualSolution;
using afm::learn::solve_dual;

namespace {

// max Δᵀα − ½αᵀGα over α ≥ 0, Σα ≤ C by enumeration: on every support S,
// with Σα free or = C, the stationary point of the face (least squares on
// its KKT system, so a singular G_SS is fine); the best feasible one.
double brute_force_dual(const Eigen::MatrixXd &g, const Eigen::VectorXd &delta, double c) {
    const int k = static_cast<int>(delta.size());
    double best = 0; // α = 0
    for (int mask = 1; mask < (1 << k); ++mask) {
        std::vector<int> s;
        for (int i = 0; i < k; ++i)
            if (mask >> i & 1)
                s.push_back(i);
        const int n = static_cast<int>(s.size());
        for (int sum_active = 0; sum_active < 2; ++sum_active) {
            Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + sum_active, n + sum_active);
            Eigen::VectorXd rhs(n + sum_active);
            for (int a = 0; a < n; ++a) {
                for (int b = 0; b < n; ++b)
                    kkt(a, b) = g(s[a], s[b]);
                rhs[a] = delta[s[a]];
                if (sum_active)
                    kkt(a, n) = kkt(n, a) = 1;
            }
            if (sum_active)
                rhs[n] = c;
            const Eigen::VectorXd x = kkt.completeOrthogonalDecomposition().solve(rhs);
            if ((kkt * x - rhs).norm() > 1e-8 * (1 + rhs.norm()))
                continue; // no stationary point on this face
            Eigen::VectorXd alpha = Eigen::VectorXd::Zero(k);
            for (int a = 0; a < n; ++a)
                alpha[s[a]] = x[a];
            if (alpha.minCoeff() < -1e-12 || alpha.sum() > c + 1e-12)
                continue;
            best = std::max(best, alpha.dot(delta) - 0.5 * alpha.dot(g * alpha));
        }
    }
    return best;
}

} // namespace

TEST(CuttingPlaneQp, EqualsTheBruteForceOptimumOnSmallProblems) {
    std::mt19937 rng(7);
    std::normal_distribution<double> g(0, 1);
    for (int trial = 0; trial < 120; ++trial) {
        const int k = 1 + trial % 7;
        const int d = 1 + trial % 5; // often fewer features than planes: G singular
        Eigen::MatrixXd v(k, d);
        for (int i = 0; i < k; ++i)
            for (int j = 0; j < d; ++j)
                v(i, j) = g(rng) * (trial % 3 == 0 && j == 0 ? 100.0 : 1.0);
        const Eigen::MatrixXd gram = v * v.transpose();
        Eigen::VectorXd delta(k);
        for (int i = 0; i < k; ++i)
            delta[i] = trial % 4 == 1 ? g(rng) : std::abs(g(rng)); // some planes never bind
        const double c = 0.01 * std::pow(10.0, trial % 5);
        Eigen::VectorXd alpha;
        DualSolution info;
        const double dual = solve_dual(gram, delta, c, alpha, &info);
        const double oracle = brute_force_dual(gram, delta, c);
        EXPECT_TRUE(info.converged) << trial;
        EXPECT_LE(dual, oracle + 1e-9 * (1 + std::abs(oracle))) << trial; // feasible: never above
        EXPECT_NEAR(dual, oracle, 1e-8 * (1 + std::abs(oracle))) << trial;
    }
}

TEST(CuttingPlaneQp, ConvergesWithManyMorePlanesThanFeatures) {
    // As late in a training: 80 planes in 12 dimensions, one direction
    // 100 times the others (standardised features; the old bias feature of
    // value 100 was such a direction).
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0, 1);
    const int k = 80, d = 12;
    Eigen::MatrixXd v(k, d);
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < d; ++j)
            v(i, j) = g(rng) * (j == 3 ? 1e2 : 1.0);
    Eigen::VectorXd delta(k);
    for (int i = 0; i < k; ++i)
        delta[i] = std::abs(g(rng)) * 50;
    for (double c : {1e-3, 1.0, 1e3, 1e6}) {
        Eigen::VectorXd alpha;
        DualSolution info;
        const double dual = solve_dual(v * v.transpose(), delta, c, alpha, &info);
        EXPECT_TRUE(info.converged) << c;
        EXPECT_LT(info.steps, 100) << c;
        const Eigen::VectorXd w = v.transpose() * alpha;
        double xi = 0;
        for (int i = 0; i < k; ++i)
            xi = std::max(xi, delta[i] - v.row(i).dot(w));
        const double primal = 0.5 * w.squaredNorm() + c * xi;
        EXPECT_LE(dual, primal * (1 + 1e-12) + 1e-12) << c;
        EXPECT_NEAR(dual, primal, 1e-6 * (1 + primal)) << c;
    }
}

TEST(CuttingPlaneQp, SatisfiesKktOnRandomProblems) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0, 1);
    for (int trial = 0; trial < 50; ++trial) {
        const int k = 1 + trial % 12, d = 5;
        Eigen::MatrixXd v(k, d);
        for (int i = 0; i < k; ++i)
            for (int j = 0; j < d; ++j)
                v(i, j) = g(rng) * (trial % 2 && i % 3 == 0 ? 1e4 : 1.0); // ill-conditioned, as in training
        Eigen::MatrixXd gram = v * v.transpose();
        Eigen::VectorXd delta(k);
        for (int i = 0; i < k; ++i)
            delta[i] = std::abs(g(rng));
        const double c = 0.1 + (trial % 5);
        Eigen::VectorXd alpha;
        solve_dual(gram, delta, c, alpha);
        ASSERT_EQ(alpha.size(), k);
        EXPECT_GE(alpha.minCoeff(), 0.0);
        EXPECT_LE(alpha.sum(), c + 1e-9);
        // KKT: with λ ≥ 0 the multiplier of Σα ≤ C, every coordinate's
        // gradient is ≤ λ, with equality where α > 0; λ = 0 unless Σα = C.
        Eigen::VectorXd grad = delta - gram * alpha;
        const double lambda = std::max(0.0, grad.maxCoeff());
        const double tol = 1e-6 * std::max(1.0, gram.diagonal().maxCoeff() * c);
        for (int i = 0; i < k; ++i) {
            EXPECT_LE(grad[i], lambda + tol) << trial;
            if (alpha[i] > 1e-8) {
                EXPECT_NEAR(grad[i], lambda, tol) << trial;
            }
        }
        if (lambda > 1e-6) {
            EXPECT_NEAR(alpha.sum(), c, 1e-6) << trial;
        }
    }
}

TEST(CuttingPlaneQp, OneConstraintHasTheClosedForm) {
    // max αΔ − ½α²‖g‖², 0 ≤ α ≤ C: α = min(C, Δ/‖g‖²).
    Eigen::MatrixXd gram(1, 1);
    gram(0, 0) = 4.0;
    Eigen::VectorXd delta(1);
    delta[0] = 1.0;
    Eigen::VectorXd alpha;
    solve_dual(gram, delta, 10.0, alpha);
    EXPECT_NEAR(alpha[0], 0.25, 1e-9);
    solve_dual(gram, delta, 0.1, alpha);
    EXPECT_NEAR(alpha[0], 0.1, 1e-9);
}

TEST(CuttingPlaneQp, DualObjectiveMeetsThePrimalOfTheWorkingSet) {
    // The returned dual is what the S-SVM's duality gap subtracts: it must be
    // the QP's optimum, i.e. equal to the primal ½‖w‖² + C·max(0, max_k Δ_k − w·v_k)
    // at w = Σ α_k v_k (strong duality), up to the solver's tolerance.
    std::mt19937 rng(11);
    std::normal_distribution<double> g(0, 1);
    for (int trial = 0; trial < 20; ++trial) {
        const int k = 1 + trial % 8, d = 6;
        Eigen::MatrixXd v(k, d);
        for (int i = 0; i < k; ++i)
            for (int j = 0; j < d; ++j)
                v(i, j) = g(rng);
        Eigen::VectorXd delta(k);
        for (int i = 0; i < k; ++i)
            delta[i] = std::abs(g(rng));
        const double c = 0.05 + 0.5 * (trial % 4);
        Eigen::VectorXd alpha;
        const double dual = solve_dual(v * v.transpose(), delta, c, alpha);
        const Eigen::VectorXd w = v.transpose() * alpha;
        double xi = 0;
        for (int i = 0; i < k; ++i)
            xi = std::max(xi, delta[i] - v.row(i).dot(w));
        const double primal = 0.5 * w.squaredNorm() + c * xi;
        EXPECT_NEAR(dual, alpha.dot(delta) - 0.5 * w.squaredNorm(), 1e-9) << trial;
        EXPECT_LE(dual, primal + 1e-9) << trial;
        EXPECT_NEAR(dual, primal, 1e-6 * (1 + primal)) << trial;
    }
}
