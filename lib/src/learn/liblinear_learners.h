// The linear learners of the thesis built on liblinear: the SVM with random
// undersampling (§3.3.3–3.3.4), the SVM imbalance learners of chapter 4
// (focused resampling §4.3.1.1, zSVM §4.3.2.1, the different cost model
// §4.3.2.2), and logistic regression with an F1-optimal threshold (the
// plug-in rule). Every learner returns a LinearClassifier whose weights are
// over raw features, trained on `train` and with its C (and z, threshold)
// chosen by the thesis's F1 (metrics.h) on `valid` — on `train` when valid
// is empty. Deterministic for a seed.
//
// The SVMs use liblinear's L2-regularised L2-loss (squared hinge) dual
// solver unless LinearLearnerParams::l1_loss asks for the L1-loss (hinge) of
// eq. 3.15: it is liblinear's default, converges in fewer passes (Hsieh et
// al., ICML 2008), and its dual coefficients follow from the primal solution
// in closed form, which zSVM needs; using it for every SVM keeps the learners
// different only in how they treat the imbalance.
//
// Errors throw afm::Error (AFM_EINVAL: no positives or no negatives in
// train). Thread contract: not thread-safe (liblinear_problem.h): one
// training at a time per process.
#ifndef AFM_SRC_LEARN_LIBLINEAR_LEARNERS_H
#define AFM_SRC_LEARN_LIBLINEAR_LEARNERS_H

#include "learn/classifier.h"
#include "learn/dataset.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace afm {
namespace learn {

struct LinearLearnerParams {
    // Negatives sampled (uniformly, without replacement) for the learners
    // that train on the imbalanced data: focused stage 1, zsvm, svm-cost,
    // logreg-f1. 50 000 rows of 3 030 features stay well under 1 GB as
    // liblinear's sparse rows.
    size_t max_negatives = 50000;
    uint64_t seed = 1;
    // The thesis's grid (§3.3.4): 2^-5, 2^-3, …, 2^15.
    std::vector<double> c_grid = default_c_grid();
    // Threads for scoring rooms (afm_score_poses); liblinear itself is serial.
    int nthreads = 1;
    // Called with one line of text at each step (may be empty).
    std::function<void(const std::string &)> progress;

    double tolerance = M_PI / 6; // the evaluation's heading tolerance (§3.4.2)
    double bias = 10;            // value of liblinear's bias feature (liblinear_problem.h)
    double eps_svm = 0.1;        // liblinear's tolerance for the dual SVM solvers (its default)
    double eps_logreg = 0.01;    // and for the primal logistic regression (its default)
    bool l1_loss = false;        // hinge loss (eq. 3.15) for undersample, focused and cost
    // Negatives per positive kept by undersampling and focused resampling
    // (1: balanced, as §3.3.3; Fig. 4.3 varies it).
    double negatives_per_positive = 1.0;
    // C of the first, imbalanced SVM of focused resampling.
    double focus_c = 1.0;
    // zSVM and focused resampling's first SVM are "trained on the original
    // imbalanced dataset" (§4.3.1.1, §4.3.2.1). Memory allows only a sample
    // of its negatives; true weights each sampled negative by #negatives /
    // #sampled (a class weight), so that the SVM sees the real imbalance.
    bool undo_subsampling = true;
    // zSVM's z (multiplier of the positive support vectors' coefficients).
    // Below 1 as well as above: on these data the SVM of the imbalanced
    // sample can as well over- as under-predict the positives.
    std::vector<double> z_grid = default_z_grid();
    // The imbalance sweep (thesis Figs. 4.1–4.5). When > 0, the learner
    // trains at this many negatives per positive instead of its own choice
    // (capped at the training set's own ratio): svm-undersample and
    // svm-focused keep that many negatives (random, or nearest the first
    // hyperplane) in place of negatives_per_positive; zsvm, svm-cost and
    // logreg-f1 draw that many uniformly in place of their max_negatives
    // sample. Where that is more than max_negatives rows, max_negatives are
    // kept and each weighs (ratio · #positives) / max_negatives, so that the
    // learner still sees the ratio. 0: every learner's default (above).
    double imbalance = 0;

    static std::vector<double> default_c_grid();
    static std::vector<double> default_z_grid(); // 2^(k/2), k = −8 … 16
};

// What a learner chose.
struct LinearLearnerReport {
    double c = 0;            // selected C
    double z = 1;            // zsvm: selected z
    double select_f1 = 0;    // F1 on the selection set at the chosen parameters
    size_t rows = 0;         // rows of the final training problem
    size_t positives = 0;    // of those, positive
    uint64_t nonzeros = 0;   // non-zero features stored for them
    double negative_weight = 1; // weight of each negative row (class weight)
    // Negatives per positive the final problem stands for: Σ negative weights / #positives.
    double imbalance = 0;
};

// "svm-undersample": all positives and negatives_per_positive × as many
// random negatives (§3.3.3), at most max_negatives (then weighted as for
// LinearLearnerParams::imbalance); C by grid search (§3.3.4); threshold 0.
std::unique_ptr<Classifier> train_svm_undersample(const Dataset &train, const Dataset &valid,
                                                  const LinearLearnerParams &p, LinearLearnerReport *report = nullptr);

// "svm-focused": focused resampling (§4.3.1.1, after [43] of the thesis). An
// SVM (C = focus_c) on all positives and max_negatives random negatives —
// the imbalanced data, negatives weighted as undo_subsampling says — gives
// a hyperplane; every negative pose of `train` is scored by it and the
// negatives_per_positive × #positives ones closest to it (smallest |w·x + b|, the "most informative examples lying around the
// decision boundary") balance the positives for the second SVM, whose C is
// chosen by grid search. Threshold 0.
std::unique_ptr<Classifier> train_svm_focused(const Dataset &train, const Dataset &valid,
                                              const LinearLearnerParams &p, LinearLearnerReport *report = nullptr);

// "zsvm" (§4.3.2.1; Imam, Ting & Kamruzzaman, "z-SVM: an SVM for improved
// classification of imbalanced data", AI 2006): an SVM on the imbalanced
// sample (negatives weighted as undo_subsampling says); its decision
// function split as f(x) = w₊·x − w₋·x + b into the positive and negative
// support vectors' parts, and f_z(x) = z·w₊·x − w₋·x +
// b (eq. 4.3) with (C, z) chosen by F1. Always the L2-loss dual, whose
// multipliers are α_i = 2·C_i·max(0, 1 − y_i f(x_i)) exactly (KKT of
// liblinear's dual, Hsieh et al. 2008 eq. 6). Threshold 0.
std::unique_ptr<Classifier> train_zsvm(const Dataset &train, const Dataset &valid, const LinearLearnerParams &p,
                                       LinearLearnerReport *report = nullptr);

// "svm-cost": the different cost model (§4.3.2.2, eq. 4.4; Veropoulos et
// al. 1999) on the imbalanced sample with C+/C− = #neg/#pos of that sample
// (eq. 4.6) through liblinear's class weights; C by grid search. Threshold 0.
std::unique_ptr<Classifier> train_svm_cost(const Dataset &train, const Dataset &valid, const LinearLearnerParams &p,
                                           LinearLearnerReport *report = nullptr);

// "logreg-f1": L2-regularised logistic regression (liblinear -s 0) on all
// positives and max_negatives random negatives, the negatives weighted by
// #negatives in train / #sampled (liblinear 2.3 has class weights but no
// instance weights; with a uniform sample of one class they are the same),
// so that the model estimates P(y = 1 | x) under the true class balance.
// The threshold on that estimate which maximises F1 on valid is the
// consistent plug-in classifier for F1 (Nan, Chai, Lee & Chieu, "Optimizing
// F-measure: a tale of two approaches", ICML 2012; Koyejo, Natarajan,
// Ravikumar & Dhillon, "Consistent binary classification with generalized
// performance metrics", NIPS 2014). C is chosen by that tuned F1.
std::unique_ptr<Classifier> train_logreg_f1(const Dataset &train, const Dataset &valid,
                                            const LinearLearnerParams &p, LinearLearnerReport *report = nullptr);

// The learner of the given name ("svm-undersample", "svm-focused", "zsvm",
// "svm-cost", "logreg-f1"); NULL for another name.
std::unique_ptr<Classifier> train_linear_learner(const std::string &name, const Dataset &train,
                                                 const Dataset &valid, const LinearLearnerParams &p,
                                                 LinearLearnerReport *report = nullptr);

// The names train_linear_learner() knows.
const std::vector<std::string> &linear_learner_names();

} // namespace learn
} // namespace afm

#endif
