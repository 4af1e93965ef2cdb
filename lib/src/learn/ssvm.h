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
    double c = 1.0;        // C of min ½‖w‖² + C ξ
    double epsilon = 0.01; // stop when the most violated constraint is within ξ + ε
    int max_iterations = 60;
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

struct SsvmIteration {
    int iteration = 0;
    double objective = 0; // ½‖w‖² + C ξ after the QP
    double slack = 0;     // ξ
    double violation = 0; // of the constraint added, before the QP
    double loss = 0;      // mean Δ of the most violated labellings
    double norm = 0;      // ‖w − w₀‖ after the QP (standardised; 0 = collapsed onto w₀)
    Counts train, valid;  // evaluation at threshold 0 of the model this iteration started with
    double seconds = 0;   // since training started
    // Where this iteration's time went: scoring the training poses, the
    // argmax (with splitting the scores by class and evaluating them on the
    // training rooms), summing features into the new plane, the QP, and
    // evaluating on the validation rooms.
    double t_score = 0, t_argmax = 0, t_plane = 0, t_qp = 0, t_valid = 0;
    LinearModel model;    // the model this iteration started with
};

struct SsvmResult {
    std::vector<SsvmIteration> history;
    bool converged = false;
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
