// The dual of the 1-slack QP over the cutting-plane working set:
//     max_α  Σ_k α_k Δ_k − ½ αᵀ G α   s.t. α_k ≥ 0, Σ_k α_k ≤ C,
// with G_kl = g_k·g_l. It is small (one row per iteration) and dense, so a
// pairwise coordinate method on the simplex (a slack entry turns Σ ≤ C into
// Σ = C) solves it exactly enough in microseconds, warm-started each time.
#ifndef AFM_SRC_LEARN_QP_H
#define AFM_SRC_LEARN_QP_H

#include <Eigen/Dense>

namespace afm {
namespace learn {

// alpha (size K, updated in place as the warm start) for Gram matrix g (K×K)
// and losses delta (K). Returns the dual objective.
double solve_dual(const Eigen::MatrixXd &g, const Eigen::VectorXd &delta, double c, Eigen::VectorXd &alpha);

} // namespace learn
} // namespace afm

#endif
