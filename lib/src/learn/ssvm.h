// The structural SVM optimised for F1 (thesis ch. 5; Joachims 2005), trained
// with the 1-slack cutting-plane algorithm (Joachims, Finley & Yu, "Cutting-
// plane training of structural SVMs", MLJ 2009), which is equivalent to the
// n-slack Alg. 1 of the thesis and needs one constraint per iteration instead
// of one per scene, so the QP stays small.
//
// Each scene is one structured example; its joint feature map is
// ψ(x, y) = κ Σ_i y_i x'_i over every pose i of the scene (x' standardised,
// with a bias feature), κ = 1 / max(P, 1) for P positive poses, so that a
// scene weighs the same whatever its size. The loss is Δ = 1 − F1 (§5.2.3.1).
//
// With a line search (the default; BMRM-LS, Teo et al. JMLR 2010, and OCAS,
// Franc & Sonnenburg 2009): the model is the best iterate w_b so far. After
// each QP gives w_qp, the primal J(w) = ½‖w − w₀‖² + C·R(w) (R the exact
// 1-slack risk, ssvm_line.h) is minimised along w_b + λ(w_qp − w_b), λ in
// [0, 1], with the bias weight re-optimised at every λ (scores are linear in
// w: no rescoring); w_b moves there, and the next cutting plane is cut a
// little beyond, at λ + μ(1 − λ). J(w_b) never increases, and the loop stops
// on the true duality gap J(w_b) − (the QP's dual objective). Without it,
// the plain cutting-plane algorithm: the model is w_qp itself.
#ifndef AFM_SRC_LEARN_SSVM_H
#define AFM_SRC_LEARN_SSVM_H

#include "learn/linear.h"
#include "learn/metrics.h"

#include <cmath>
#include <functional>
#include <vector>

namespace afm {
namespace learn {

struct SsvmParams {
    double c = 1.0;        // C of min ½‖w − w₀‖² + C·R(w)
    // Stop when the duality gap J(w_b) − D is at most C·ε: absolute, in units
    // of the loss Δ (the ε of Joachims et al.: their "violation within ξ + ε"
    // implies the same bound on the gap).
    double epsilon = 0.01;
    int max_iterations = 60;
    // The line search of BMRM-LS / OCAS (ssvm_line.h). Off by default: it
    // pays from a warm start (init), where J falls at every iteration; from
    // w = 0 it stalls there (docs/results.md), where the plain cutting
    // planes at least move. The tools turn it on with --ssvm-init.
    bool line_search = false;
    // μ: the next plane is cut at λ + μ(1 − λ) along the line (OCAS; 0: at the
    // new w_b); on the segment (1 − μ) w_b + μ w_qp when that would repeat
    // the last plane.
    double plane_offset = 0.1;
    // Re-optimise the bias weight at every λ of the line search (off: the
    // search along w_qp − w_b alone, which barely moves from w = 0).
    bool bias_search = true;
    int line_evaluations = 12;   // at most this many risk evaluations per line search
    double line_tolerance = 0.01; // a line search stops within this fraction of its decrease of the minimum
    int nthreads = 0;
    double tolerance = M_PI / 6; // the evaluation's heading tolerance
    // Value of the constant feature that carries the bias. Large, so that
    // the bias is all but unregularised: the F1 loss needs the threshold far
    // below every negative, and with a bias as costly as any weight the
    // cutting planes creep there in thousands of tiny steps.
    double bias_feature = 100.0;
    // Warm start: regularise towards w₀ = init_scale · init instead of 0,
    // i.e. min ½‖w − w₀‖² + C ξ in standardised space (biased regularisation;
    // the cutting planes are the same, the QP's losses become Δ_k − w₀·g_k
    // and w = w₀ + Σ α_k g_k). Iteration 0 then evaluates w₀ itself, so model
    // selection can never do worse on the validation rooms than the start.
    // NULL: w₀ = 0, the plain S-SVM. init is a raw model (LinearModel over
    // raw features, decision at 0: fold a threshold into its bias).
    const LinearModel *init = nullptr;
    double init_scale = 1.0;
};

// One iteration. Its model is the one it started with (w_b, or w_qp of the
// previous QP without the line search); objective, risk and norm are that
// model's; the QP is the one solved with this iteration's plane added.
struct SsvmIteration {
    int iteration = 0;
    double objective = 0; // J = ½‖w − w₀‖² + C·R(w) of the model (the true primal)
    double risk = 0;      // R(w) of the model: the exact 1-slack risk
    double norm = 0;      // ‖w − w₀‖ of the model (standardised; 0 = collapsed onto w₀)
    double slack = 0;     // ξ of the QP's solution w_qp (0: Σα < C, C does not bind)
    double dual = 0;      // the QP's dual objective: a lower bound on min J
    double gap = 0;       // objective − dual
    double violation = 0; // ℓ − w·g of the plane added, at the model (before the QP)
    double loss = 0;      // mean Δ of the plane's labellings
    double lambda = 0;    // step to the next model along w_qp − w (1 without the line search)
    int line_evaluations = 0; // risk evaluations the line search spent
    Counts train, valid;  // evaluation at threshold 0 of the model
    size_t best = 0;      // the iteration kept so far: SsvmResult::best had training stopped here
    double seconds = 0;   // since training started
    // Where this iteration's time went: scoring the training poses (the
    // direction w_qp − w), the argmax for the next plane (with splitting the
    // scores by class and the training F1 of the next model), the line
    // search's risk evaluations, summing features into the plane, the QP,
    // and evaluating on the validation rooms.
    double t_score = 0, t_argmax = 0, t_line = 0, t_plane = 0, t_qp = 0, t_valid = 0;
    LinearModel model;
};

struct SsvmResult {
    std::vector<SsvmIteration> history;
    bool converged = false; // the gap reached C·ε
    size_t best = 0; // the iteration whose model has the highest validation F1 (train F1 without validation)
};

// Trains on `train`, evaluating every iteration's model on `valid` (may be
// empty). progress, if set, is called after every iteration.
SsvmResult train_ssvm(const Dataset &train, const Dataset &valid, const SsvmParams &p,
                      const std::function<void(const SsvmIteration &)> &progress = {});

// Evaluates a linear model on every scene of d at a threshold.
Counts evaluate_linear(const Dataset &d, const LinearModel &m, float threshold, double tolerance, int nthreads);

} // namespace learn
} // namespace afm

#endif
