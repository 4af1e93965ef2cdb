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
};

struct SsvmIteration {
    int iteration = 0;
    double objective = 0; // ½‖w‖² + C ξ after the QP
    double slack = 0;     // ξ
    double violation = 0; // of the constraint added, before the QP
    double loss = 0;      // mean Δ of the most violated labellings
    Counts train, valid;  // evaluation at threshold 0 of the model this iteration started with
    double seconds = 0;   // since training started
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
