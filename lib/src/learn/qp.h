// The dual of the 1-slack QP over the cutting-plane working set:
//     max_α  Σ_k α_k Δ_k − ½ αᵀ G α   s.t. α_k ≥ 0, Σ_k α_k ≤ C,
// with G_kl = g_k·g_l. It is small (one row per cutting plane) and dense.
//
// Solved by a primal-dual interior-point method (path following) until the
// working set's duality gap stops falling, about 1e-12 of the dual on
// well-conditioned problems (1e-7 is called converged). Written here because no
// Debian package ships a C/C++ QP solver (OSQP, qpOASES, quadprog are not
// packaged), and because the problem is tiny and fixed in shape: one
// K×K Cholesky per step, 20–60 steps. An interior-point method needs no
// conditioning from G (a cutting-plane Gram matrix is singular once there
// are more planes than features, and its entries span many orders of
// magnitude), which is where the pairwise coordinate method it replaces
// stalled short of the optimum. Every iterate is feasible, so the dual
// objective returned is always a valid lower bound on the primal.
#ifndef AFM_SRC_LEARN_QP_H
#define AFM_SRC_LEARN_QP_H

#include <Eigen/Dense>

namespace afm {
namespace learn {

struct DualSolution {
    double dual = 0;   // Σ α Δ − ½ αᵀGα at the returned α
    double theta = 0;  // the multiplier of Σ α ≤ C: the primal slack ξ
    double gap = 0;    // the working set's primal − dual at α (≥ 0)
    int steps = 0;     // interior-point steps taken
    bool converged = false; // gap ≤ 1e-7 of the dual (rounding allows ~1e-12 when G is well conditioned)
};

// alpha (size K on return) for Gram matrix g (K×K, symmetric positive
// semidefinite) and losses delta (K). alpha's input is ignored (an interior-
// point method starts from the centre). Returns the dual objective.
double solve_dual(const Eigen::MatrixXd &g, const Eigen::VectorXd &delta, double c, Eigen::VectorXd &alpha,
                  DualSolution *info = nullptr);

} // namespace learn
} // namespace afm

#endif
