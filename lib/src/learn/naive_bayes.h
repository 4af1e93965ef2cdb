// The thesis's naive Bayes baselines (§3.2.1–3.2.3, §3.3.3–3.3.4) as
// classifiers whose score is the log-likelihood ratio
//
//   s(x) = Σ_k [log p(x_k | +) − log p(x_k | −)] + log P(+)/P(−)
//
// (eqs. 3.9–3.10 in log form), so that s > 0 is the MAP rule of eq. 3.10.
//
// "nb-gauss": continuous features Gaussian per class (eq. 3.11).
// "nb-kde":   continuous features by a Gaussian KDE per class (eq. 3.12),
//             bandwidth by Silverman's rule of thumb ([37], §3.3.4); the
//             positives' KDE over every positive of the sample, the
//             negatives' over k-means centres of the negatives, as many as
//             there are positives (§3.3.3).
// In both, the collision features c_j ∈ {0, 1} (eq. 3.24) are Bernoulli with
// Laplace's rule of succession: a density on a variable that only takes two
// values would be a pair of spikes whose heights depend on the bandwidth
// floor, not on the data.
//
// Both are fitted on all positives of the training set and a uniform sample
// of its negatives (draw_sample). Which class priors enter s is a parameter;
// see NbPrior.
//
// Thread contract: fitted classifiers are immutable; score() may run
// concurrently.
#ifndef AFM_SRC_LEARN_NAIVE_BAYES_H
#define AFM_SRC_LEARN_NAIVE_BAYES_H

#include "learn/classifier.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace afm {
namespace learn {

enum class NbPrior {
    // P(±) of the training set: positives against every negative of the
    // dataset, not only the sampled ones (the Bayes rule for the rooms; with
    // ~1 positive in 10³ poses it predicts few positives).
    kDataset,
    // P(±) of the sample the model was fitted on (depends on max_negatives).
    kSample,
    // P(+) = P(−): the thesis's balanced classes (§3.3.3, the "uninformative
    // prior" of §3.2.1.2).
    kEqual,
};

struct NaiveBayesParams {
    size_t max_negatives = 10000; // negatives sampled for fitting (all positives are kept)
    uint64_t seed = 1;            // of the negative sample
    int nthreads = 1;             // fitting threads over features; <= 0: one per core
    NbPrior prior = NbPrior::kDataset;
    // Spread floors: for feature k, with σ_k its standard deviation over the
    // whole sample (both classes), each class's σ (nb-gauss) and bandwidth h
    // (nb-kde) is at least max(min_sigma, min_sigma_rel · σ_k). A feature
    // constant in one class (an always-empty normal-cube cell, a distance
    // quantised to one voxel) would otherwise give a zero-width density.
    // min_sigma is in the feature's units: metres for d_j, none for normals.
    double min_sigma = 0.01;
    double min_sigma_rel = 0.05;
    // nb-kde: nodes of each feature's log-ratio table over the sample's
    // [min, max] of the feature (linear interpolation, clamped outside).
    int bins = 512;
    // nb-kde: class densities are at least this over the feature's range
    // (1e-6 of a uniform density), so that log p stays finite where the
    // truncated kernel sum vanishes; one feature's vote is then bounded by
    // about 13 + log(range / h).
    double density_floor = 1e-6;
    int kmeans_iterations = 100;
    // If set, the threshold is tuned on this dataset for the thesis's F1
    // (tune_threshold, heading tolerance `tolerance` radians) instead of 0.
    const Dataset *tune = nullptr;
    double tolerance = M_PI / 6;
    // Called from the calling thread with one-line progress messages.
    std::function<void(const std::string &)> progress;
};

// s(x) = c + Σ_k [q⁻_k (x_k − μ⁻_k)² − q⁺_k (x_k − μ⁺_k)²] with q = 1/(2σ²):
// the Gaussian log-ratio is exactly quadratic, so nb-gauss needs no table
// (four flops per feature, no cache misses). A Bernoulli feature is exactly
// linear in x ∈ {0, 1} and is written with q⁺ = 0, μ⁺ = 0 and q⁻ = 0,
// folding its slope into lin (s += lin_k · x_k).
class GaussianNaiveBayes : public Classifier {
  public:
    std::string name() const override { return "nb-gauss"; }
    float score(const float *x) const override;
    size_t dims() const override { return mu_pos.size(); }
    // Scores of n feature vectors x[i · dims …] into out[n] (as score()).
    void score_many(const float *x, size_t n, float *out) const override;
    // log p(v | +) − log p(v | −) of feature k alone.
    double log_ratio(int k, double v) const;
    // Call after changing the parameters below: score() reads a packed
    // single-precision copy (eight partial sums that the compiler keeps in
    // vector registers; the order is fixed, so scores are deterministic).
    void pack();
    double log_prior_ratio = 0; // included in score()
    double constant = 0;        // Σ_k of the per-feature constants (without the prior)
    std::vector<double> mu_pos, q_pos, mu_neg, q_neg, lin, c;

  private:
    std::vector<float> packed_; // per block of 8 features: μ⁺, q⁺, μ⁻, q⁻, lin, 8 each
};

// s(x) = c + Σ_k T_k(x_k), T_k the per-feature log-ratio tabulated on
// n_k nodes over [lo_k, lo_k + (n_k − 1)/inv_step_k], read by linear
// interpolation and clamped to the end nodes outside. Bernoulli features
// are the two nodes 0 and 1 (exact: their log-ratio is linear in x).
class TableNaiveBayes : public Classifier {
  public:
    std::string name() const override { return "nb-kde"; }
    float score(const float *x) const override;
    size_t dims() const override { return lo.size(); }
    // Scores of n feature vectors x[i · dims …] into out[n], bit-identical to
    // score(). Tiled over features and poses so that each feature's table
    // (2 KB at 512 nodes) stays in L1 while a block of poses reads it; one by
    // one, the 6 MB of tables miss the cache on every lookup.
    void score_many(const float *x, size_t n, float *out) const override;
    double log_ratio(int k, double v) const;
    double log_prior_ratio = 0;
    std::vector<float> lo, inv_step;
    std::vector<int32_t> last;      // n_k − 1 (≥ 1)
    std::vector<uint32_t> offset;   // of T_k in table
    std::vector<float> table;
};

// Fits on all positives of train and a sample of its negatives; the
// collision features are those of train.layout(). Throws afm::Error
// (AFM_EINVAL) when the training set has no positive or no negative.
std::unique_ptr<Classifier> fit_nb_gauss(const Dataset &train, const NaiveBayesParams &p);
std::unique_ptr<Classifier> fit_nb_kde(const Dataset &train, const NaiveBayesParams &p);

// The same from a sample already drawn (so both can share one), with the
// features [binary_begin, binary_end) Bernoulli. p.tune and p.max_negatives
// are not used.
std::unique_ptr<GaussianNaiveBayes> fit_nb_gauss(const Sample &s, int binary_begin, int binary_end,
                                                 const NaiveBayesParams &p);
std::unique_ptr<TableNaiveBayes> fit_nb_kde(const Sample &s, int binary_begin, int binary_end,
                                            const NaiveBayesParams &p);

// log P(+)/P(−) of a sample under a prior choice.
double nb_log_prior_ratio(const Sample &s, NbPrior prior);

} // namespace learn
} // namespace afm

#endif
