// The thesis's evaluation protocol (§3.4.2): scores are maxed over z, a
// predicted positive (x, y, θ) is a true positive when a ground-truth skeleton
// stands at that x, y with an orientation within ±π/6, and a ground-truth
// (x, y, θ) counts as found when a prediction stands at its x, y within ±π/6.
#ifndef AFM_SRC_LEARN_METRICS_H
#define AFM_SRC_LEARN_METRICS_H

#include "afm/learn.h"

#include <cstdint>
#include <vector>

namespace afm {
namespace learn {

struct Counts {
    uint64_t predicted = 0; // predicted positive (x, y, θ) cells
    uint64_t tp = 0;        // of those, matching a ground-truth skeleton
    uint64_t truth = 0;     // ground-truth (x, y, θ) cells
    uint64_t found = 0;     // of those, matched by a prediction
    uint64_t cells = 0;     // all (x, y, θ) cells
    uint64_t tn = 0;        // cells neither predicted nor ground truth
    Counts &operator+=(const Counts &o);
    double precision() const { return predicted ? static_cast<double>(tp) / predicted : 0.0; }
    double recall() const { return truth ? static_cast<double>(found) / truth : 0.0; }
    double f1() const {
        double p = precision(), r = recall();
        return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
    }
    double accuracy() const { return cells ? static_cast<double>(tp + tn) / cells : 0.0; }
};

// dims = {NX, NY, NZ, NT} of the pose grid; scores, positive and ignore are
// per pose index (pose-iterator order). A cell is predicted when its best z
// scores above threshold. tolerance is in radians (the thesis: π/6).
// ignore (may be NULL) marks don't-care poses (labels.h): a prediction with
// no ground truth but a don't-care pose within the tolerance is not counted.
Counts evaluate(const int dims[4], const float *scores, const uint8_t *positive, float threshold,
                double tolerance, const uint8_t *ignore = nullptr);

// The C API's form of counts (afm/learn.h), and back.
afm_eval_t to_eval(const Counts &c);
Counts from_eval(const afm_eval_t &e);

} // namespace learn
} // namespace afm

#endif
