// The cutting-plane dual QP: feasibility and the KKT conditions on random
// problems, and a known closed-form case.
#include "learn/qp.h"

#include <gtest/gtest.h>

#include <random>

using afm::learn::solve_dual;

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
