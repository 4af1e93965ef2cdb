// Probability calibration of scores: P(y = 1 | s) = 1 / (1 + exp(A·s + B))
// fitted by maximum likelihood with Platt's smoothed targets (Platt,
// "Probabilistic outputs for support vector machines", 1999), solved by
// Newton's method with a backtracking line search in the numerically careful
// form of Lin, Lin & Weng, "A note on Platt's probabilistic outputs for
// support vector machines", Machine Learning 68, 2007 (their Algorithm 1,
// as LIBSVM's sigmoid_train): log(1 + e^t) is evaluated without overflow on
// either sign of t, and the Hessian is regularised by 1e-12.
//
// Samples may carry weights, so that a uniform sample of the negatives with
// weight #negatives / #sampled stands for all of them; the smoothed targets
// use the weighted class totals N₊, N₋: t₊ = (N₊ + 1)/(N₊ + 2), t₋ = 1/(N₋ + 2).
//
// Thread contract: reentrant.
#ifndef AFM_SRC_LEARN_PLATT_H
#define AFM_SRC_LEARN_PLATT_H

#include "learn/classifier.h"
#include "learn/dataset.h"

#include <cstddef>
#include <cstdint>

namespace afm {
namespace learn {

struct PlattModel {
    double a = 0, b = 0;    // P(y = 1 | s) = 1 / (1 + exp(a·s + b)); a < 0 when higher scores are likelier
    int iterations = 0;     // Newton iterations taken
    bool converged = false; // the gradient fell under the tolerance (else the line search or iteration cap stopped it)
    double probability(double s) const;
};

// The weighted negative log-likelihood of (a, b) with Platt's smoothed
// targets (the objective platt_fit minimises), in the overflow-free form.
// y[i] > 0 marks a positive; weights may be NULL (all 1).
double platt_objective(double a, double b, const float *scores, const int8_t *y, const double *weights, size_t n);

// Fits (a, b) to n scores with labels y (> 0 positive) and optional weights
// (NULL: all 1; otherwise each > 0). With no positives or no negatives the
// smoothed targets still give a finite answer (a = 0, b from the prior).
PlattModel platt_fit(const float *scores, const int8_t *y, const double *weights, size_t n);

// Fits the classifier's scores on d: every positive pose and, when d has more
// than max_negatives negatives (0: no limit), a deterministic spread of
// max_negatives of them (every k-th in pose order), each weighted by
// #negatives / #kept.
PlattModel platt_fit_dataset(const Classifier &c, const Dataset &d, size_t max_negatives = 0, int nthreads = 0);

} // namespace learn
} // namespace afm

#endif
