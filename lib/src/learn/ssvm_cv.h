// Choosing the S-SVM's C by k-fold cross-validation over scenes (rooms).
// The scenes are dealt round-robin into k folds; for every C and fold, the
// S-SVM trains on the other folds and keeps the iteration with the best F1
// on the held-out fold (§5.3's selection, with that fold as the validation
// set); the held-out counts at that iteration are pooled over the folds, and
// the C with the highest pooled F1 wins (the smallest C on ties).
//
// Using the held-out fold for both the iteration and the score makes every
// C's figure a little optimistic, by the same mechanism for every C; a C's
// figure is not a test result.
//
// Each fold also records the selected iteration's slack ξ and ‖w − w₀‖, the
// two numbers that show when C is out of range: ξ = 0 at every iteration
// means the working set's QP never reached its bound Σα = C (C does not
// act: a larger C gives the same model), and ‖w − w₀‖ → 0 means the model
// has collapsed onto its start (w₀ = 0 without a warm start: every pose
// scores the bias alone).
#ifndef AFM_SRC_LEARN_SSVM_CV_H
#define AFM_SRC_LEARN_SSVM_CV_H

#include "learn/dataset.h"
#include "learn/metrics.h"
#include "learn/ssvm.h"

#include <functional>
#include <string>
#include <vector>

namespace afm {
namespace learn {

// Indices 0 … n−1 dealt round-robin into k folds: fold f holds i with i mod k = f.
std::vector<std::vector<size_t>> round_robin_folds(size_t n, int k);

struct SsvmCvFold {
    Counts held_out;      // at the selected iteration
    int iteration = 0;    // the selected iteration
    int iterations = 0;   // iterations run
    double slack = 0;     // ξ after that iteration's QP
    double norm = 0;      // ‖w − w₀‖ after it
    bool slack_ever_positive = false; // ξ > 1e-9 at any iteration
};

struct SsvmCvPoint {
    double c = 0;
    Counts pooled;                 // held-out counts summed over the folds
    std::vector<SsvmCvFold> folds;
    double f1() const { return pooled.f1(); }
};

struct SsvmCvResult {
    std::vector<SsvmCvPoint> points; // one per C, in the order given
    size_t best = 0;                 // index into points
};

// Cross-validates C over the scenes of d. p gives everything but C (its
// init, if set, is used in every fold). Throws afm::Error (AFM_EINVAL) when
// cs is empty or k is not in [2, d.size()]. progress, if set, gets one line
// per fold and C.
SsvmCvResult select_ssvm_c(const Dataset &d, int k, const std::vector<double> &cs, const SsvmParams &p,
                           const std::function<void(const std::string &)> &progress = {});

} // namespace learn
} // namespace afm

#endif
