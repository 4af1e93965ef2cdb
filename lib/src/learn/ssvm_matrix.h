// The S-SVM for F1 on a feature matrix: SVM^perf's problem (Joachims,
// "A Support Vector Method for Multivariate Performance Measures", ICML
// 2005; `svm_perf_learn -l 1 -w 3`), trained by the 1-slack cutting-plane
// algorithm (Joachims, Finley & Yu, MLJ 2009, Alg. 4) with the exact dual QP
// of qp.h on the working set:
//     min_w ½‖w‖² + C·ξ   s.t.  w·(ψ(y) − ψ(ȳ)) ≥ Δ(ȳ) − ξ  for every ȳ,
// in SVM^perf's units: Δ = 100·(1 − F1) and ψ(x, y) = (50/n) Σ_i y_i x_i
// over the n rows, so C, ε and the bias feature mean what `-c`, `-e` and
// `--b` mean there. The features are standardised (x − μ)/σ first (σ = 0:
// the column is dropped), so no column's scale acts as a second C; the
// bias is a constant feature of value b, regularised like every weight, as
// SVM^perf's is. The loss-augmented argmax is f1_argmax.h's, exact.
//
// From w = 0, no warm start. Each iteration's model w_t is the solution of
// the last working set's QP, whose dual optimum D_{t−1} is a lower bound on
// min J; the loop stops at the first w_t with J(w_t) − D_{t−1} ≤ C·ε (SVM^perf's
// -e criterion, as a duality gap) and returns it, certified within C·ε of
// the optimum.
#ifndef AFM_SRC_LEARN_SSVM_MATRIX_H
#define AFM_SRC_LEARN_SSVM_MATRIX_H

#include "learn/feature_matrix.h"

#include <functional>
#include <vector>

namespace afm {
namespace learn {

struct MatrixSsvmParams {
    double c = 0.01;       // SVM^perf's default
    double epsilon = 0.1;  // stop at J(best) − D ≤ C·ε
    double bias = 1.0;     // the bias feature's value; 0: no bias
    int max_iterations = 1000;
    int nthreads = 0;
};

struct MatrixSsvmIteration {
    int iteration = 0;
    double primal = 0;      // J(w_t) of this iteration's model (the exact risk)
    double best_primal = 0; // min over the models so far
    double dual = 0;        // D_{t−1}: the dual optimum of the QP w_t solves (−∞ at t = 0)
    double gap = 0;         // primal − dual: w_t is within it of min J
    double risk = 0;        // R(w_t): the most violated constraint's Δ + w·(ψ(ȳ) − ψ(y))
    double loss = 0;        // Δ of that ȳ (percent)
    double slack = 0;       // ξ of the QP's solution
    double seconds = 0;     // since training started
    int qp_steps = 0;
    double t_score = 0, t_argmax = 0, t_plane = 0, t_qp = 0;
};

// A linear model over raw features: score = w·x + b, positive above threshold.
struct MatrixModel {
    std::vector<double> w;
    double b = 0;
    double threshold = 0;
};

struct MatrixSsvmResult {
    MatrixModel model; // the certified iterate (the last one if none was), over raw features
    std::vector<MatrixSsvmIteration> history;
    bool converged = false;
};

// Trains on m. progress, if set, is called after every iteration. Throws
// Error(AFM_EINVAL) on bad parameters or a matrix without both classes.
MatrixSsvmResult train_matrix_ssvm(const FeatureMatrix &m, const MatrixSsvmParams &p,
                                   const std::function<void(const MatrixSsvmIteration &)> &progress = {});

// w·x + b of every row, in parallel (any thread count gives the same bits).
std::vector<float> score_rows(const FeatureMatrix &m, const MatrixModel &model, int nthreads);

struct BinaryCounts {
    uint64_t tp = 0, fp = 0, fn = 0;
    double precision() const { return tp + fp ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 0.0; }
    double recall() const { return tp + fn ? static_cast<double>(tp) / static_cast<double>(tp + fn) : 0.0; }
    double f1() const { return tp ? 2.0 * static_cast<double>(tp) / static_cast<double>(2 * tp + fp + fn) : 0.0; }
};

// Counts at a threshold (score > threshold is positive).
BinaryCounts count_at(const std::vector<float> &scores, const std::vector<int8_t> &y, double threshold);

// The F1-best threshold over scores (halfway between two distinct scores),
// and its F1.
double best_threshold(const std::vector<float> &scores, const std::vector<int8_t> &y, double *f1);

} // namespace learn
} // namespace afm

#endif
