// The bridge to liblinear (Fan et al., "LIBLINEAR: a library for large linear
// classification", JMLR 2008): rows of a Dataset as liblinear's sparse
// problem, training one model, and its weights back as a LinearModel over
// raw features.
//
// Features are scaled, not centred: x'_k = x_k / s_k with s_k the feature's
// root mean square, so that a zero stays a zero and the many empty cells of
// the normal cube (features.h) cost nothing in the sparse rows. Centring
// would only move the bias, which the constant bias feature absorbs.
//
// The bias: liblinear learns it as the weight of a constant feature of value
// B and so regularises it by ½(b/B)². B = 10 (LinearTrainOptions) makes that
// penalty a hundredth of a unit weight's while the bias feature's B² = 100
// stays small next to ‖x'‖² ≈ 3 000 of a scaled row, so the dual solver's
// conditioning is unchanged.
//
// Thread contract: not thread-safe. liblinear's dual solvers draw their
// coordinate order from the C library's rand(), which train_liblinear()
// reseeds (srand) before each run so that training is deterministic, and the
// print hook is process-wide; run one training at a time per process.
#ifndef AFM_SRC_LEARN_LIBLINEAR_PROBLEM_H
#define AFM_SRC_LEARN_LIBLINEAR_PROBLEM_H

#include "learn/dataset.h"
#include "learn/linear.h"

#include <linear.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace afm {
namespace learn {

// One training row: pose `index` of scene `scene`, label +1 / −1.
struct RowRef {
    uint32_t scene = 0;
    uint32_t index = 0;
    int8_t y = 0;
};

// All positives of d, then up to max_negatives negatives drawn uniformly
// without replacement (selection sampling, Knuth's Algorithm S) with a
// splitmix64 stream seeded by seed; deterministic for the seed. Positives
// come first so that liblinear's first label is +1. negatives_total, if not
// NULL, receives the number of negatives in d.
std::vector<RowRef> sample_rows(const Dataset &d, size_t max_negatives, uint64_t seed,
                                uint64_t *negatives_total = nullptr);

// Per-feature scale s_k (root mean square over Standardizer::fit's sample;
// 1 for features that are always zero).
std::vector<double> feature_scale(const Dataset &d);

// Rows as liblinear's problem. Each row holds the non-zero scaled features
// (1-based indices) and the bias feature (index dims + 1, value bias); it is
// stored contiguously in chunks, so building never copies what was built.
class SparseProblem {
  public:
    SparseProblem(const Dataset &d, const std::vector<RowRef> &rows, const std::vector<double> &scale,
                  double bias);
    SparseProblem(const SparseProblem &) = delete;
    SparseProblem &operator=(const SparseProblem &) = delete;

    const problem &get() const { return prob_; }
    size_t rows() const { return y_.size(); }
    int dims() const { return dims_; }       // features, without the bias
    double bias() const { return prob_.bias; }
    uint64_t nonzeros() const { return nnz_; } // stored nodes, bias nodes and terminators excluded
    int8_t label(size_t r) const { return y_[r] > 0 ? 1 : -1; }
    // w·x_r for a liblinear weight vector w[dims + 1] (bias weight last).
    double dot(size_t r, const double *w) const;
    // out[dims + 1] += a · x_r.
    void axpy(size_t r, double a, double *out) const;

  private:
    int dims_ = 0;
    uint64_t nnz_ = 0;
    std::vector<std::unique_ptr<feature_node[]>> chunks_;
    std::vector<feature_node *> x_;
    std::vector<double> y_;
    problem prob_{};
};

struct LinearTrainOptions {
    int solver = L2R_L2LOSS_SVC_DUAL; // a liblinear solver_type
    double c = 1.0;
    double weight_pos = 1.0; // C+ = c · weight_pos
    double weight_neg = 1.0; // C− = c · weight_neg
    double eps = 0.1;        // liblinear's stopping tolerance (its default for the dual solvers)
};

// Trains one liblinear model. Returns its weights w[dims + 1] in scaled
// space, the bias weight last (the bias is w[dims] · bias), with the sign
// that makes positive scores mean the +1 class. init (w[dims + 1] or NULL) is
// a warm start for the primal solvers (L2R_LR, L2R_L2LOSS_SVC); the dual
// solvers ignore it. Fails with AFM_EINVAL when liblinear refuses the
// parameters or the problem has one class only.
std::vector<double> train_liblinear(const SparseProblem &p, const LinearTrainOptions &o,
                                    const std::vector<double> *init = nullptr);

// Weights w[dims + 1] in scaled space (as train_liblinear returns them) as a
// model over raw features.
LinearModel scaled_to_raw(const std::vector<double> &w, const std::vector<double> &scale, double bias);

} // namespace learn
} // namespace afm

#endif
