// One learner trained on training sets, for the C API (afm_train,
// afm_classifier_train): parameters checked, each feature map asked for
// trained on the same rooms, and the one with the better validation F1
// kept (thesis §5.3 chooses C, the S-SVM's iteration and thresholds the
// same way).
#ifndef AFM_SRC_LEARN_FIT_H
#define AFM_SRC_LEARN_FIT_H

#include "afm/learn.h"
#include "learn/classifier.h"
#include "learn/metrics.h"
#include "learn/platt.h"
#include "learn/trainset_impl.h"

#include <cmath>
#include <memory>

namespace afm {
namespace learn {

constexpr double kTolerance = M_PI / 6; // the protocol's heading tolerance (§3.4.2)

// What one training gave.
struct Fit {
    std::unique_ptr<Classifier> classifier;
    afm_feature_layout_t layout{}; // the features it was trained on
    Counts counts;                 // on the selection set at its threshold (when measured)
    bool measured = false;
    PlattModel platt;              // for a model only
    afm_train_report_t report{};
};

// Trains with p on train, choosing on valid (may be NULL). for_model: a
// linear learner for afm_train (names in messages say afm_train), always
// measured and calibrated; else any learner, measured only to choose
// between feature maps (afm_classifier_train). Throws Error.
Fit fit(const afm_trainset &train, const afm_trainset *valid, const afm_train_params_t &p, bool for_model);

// Scores every scene of d with c and counts at c's threshold.
Counts test(const Classifier &c, const Dataset &d, int nthreads);

} // namespace learn
} // namespace afm

#endif
