// What every learner produces: a classifier that scores poses (higher = more
// likely the affordance) and the threshold above which a pose is predicted
// positive. Linear classifiers expose their weights so that the scorer
// (afm_score_poses) can evaluate whole rooms at once; the others (naive
// Bayes) score each pose from its feature vector.
#ifndef AFM_SRC_LEARN_CLASSIFIER_H
#define AFM_SRC_LEARN_CLASSIFIER_H

#include "learn/dataset.h"
#include "learn/linear.h"

#include <memory>
#include <string>
#include <vector>

namespace afm {
namespace learn {

class Classifier {
  public:
    virtual ~Classifier() = default;
    // The learner's name, e.g. "ssvm", "logreg-f1", "nb-gauss".
    virtual std::string name() const = 0;
    // The decision value of one feature vector x[dims].
    virtual float score(const float *x) const = 0;
    // The decision values of n feature vectors of dims() features stored one
    // after another; the same values as score(), faster where a learner can
    // batch.
    virtual void score_many(const float *x, size_t n, float *out) const;
    // The length of the feature vectors it scores.
    virtual size_t dims() const = 0;
    // Fills *out and returns true when the classifier is linear.
    virtual bool linear(LinearModel *out) const {
        (void)out;
        return false;
    }
    // Scores of every pose of scene s of d, into out[d.scene(s).count()]:
    // through the scorer when linear, else pose by pose.
    void score_scene(const Dataset &d, size_t s, float *out, int nthreads = 0) const;

    float threshold = 0.0f; // predicted positive when score > threshold
};

// A linear classifier (any learner whose decision function is w·x + b).
class LinearClassifier : public Classifier {
  public:
    LinearClassifier(std::string name, LinearModel m) : name_(std::move(name)), m_(std::move(m)) {}
    std::string name() const override { return name_; }
    float score(const float *x) const override;
    size_t dims() const override { return m_.w.size(); }
    bool linear(LinearModel *out) const override {
        *out = m_;
        return true;
    }
    const LinearModel &model() const { return m_; }

  private:
    std::string name_;
    LinearModel m_;
};

// A sample of a dataset held in memory, for the learners that need one
// (liblinear, naive Bayes): all positives and up to max_negatives negatives
// drawn uniformly without replacement with a fixed seed.
struct Sample {
    int dims = 0;
    std::vector<float> x; // rows of dims features
    std::vector<int8_t> y; // +1 / −1
    size_t rows() const { return y.size(); }
    double negatives_total = 0; // negatives in the dataset the sample came from
};
Sample draw_sample(const Dataset &d, size_t max_negatives, uint64_t seed);

// The threshold that maximises the thesis's F1 (metrics.h) on d, searched
// over the scores' quantiles; returns it and stores the F1 in *f1.
float tune_threshold(const Classifier &c, const Dataset &d, double tolerance, double *f1, int nthreads = 0);

} // namespace learn
} // namespace afm

#endif
