// Linear models and feature standardisation shared by the learners.
#ifndef AFM_SRC_LEARN_LINEAR_H
#define AFM_SRC_LEARN_LINEAR_H

#include "learn/dataset.h"

#include <cstdint>
#include <vector>

namespace afm {
namespace learn {

// score(x) = w·x + b over raw features (afm_score_features order).
struct LinearModel {
    std::vector<float> w;
    float b = 0;
};

// Per-feature mean and spread, so that learners work on standardised
// features x' = (x − μ)/σ while models stay in raw-feature space.
struct Standardizer {
    std::vector<double> mu, sigma;
    // From all positives and up to max_negatives negatives spread evenly over
    // the dataset's poses (deterministic).
    static Standardizer fit(const Dataset &d, size_t max_negatives = 20000);
    // A model over standardised features (weights ws, one more for a bias
    // feature of constant value bias_feature) as a model over raw features.
    LinearModel to_raw(const std::vector<double> &ws, double bias_feature = 1.0) const;
    // The inverse: a raw model m as standardised weights (bias weight last,
    // for a bias feature of value bias_feature); to_raw(from_raw(m)) == m up
    // to rounding.
    std::vector<double> from_raw(const LinearModel &m, double bias_feature = 1.0) const;
};

} // namespace learn
} // namespace afm

#endif
