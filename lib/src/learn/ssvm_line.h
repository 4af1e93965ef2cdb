// The S-SVM's 1-slack risk along a line, for the line search of the cutting-
// plane loop (BMRM-LS, Teo et al., JMLR 2010; OCAS, Franc & Sonnenburg 2009).
//
// The risk is R(w) = mean over scenes of max_ȳ [Δ(y, ȳ) − w·(ψ(y) − ψ(ȳ))],
// each max the exact loss-augmented argmax (f1_argmax.h). Scores are linear
// in w, so along w(λ) = w_b + λ d every pose scores s_b + λ s_d: one scoring
// of the scenes at w_b and one of the direction d give R(w(λ)) for every λ
// without touching the features again. R is a max of functions linear in λ,
// hence convex, and the argmax's labelling gives its slope, so the primal
// J(λ) = ½‖w(λ) − w₀‖² + C·R(w(λ)) is minimised by a bracketing search on
// values and slopes (minimise_convex).
#ifndef AFM_SRC_LEARN_SSVM_LINE_H
#define AFM_SRC_LEARN_SSVM_LINE_H

#include "learn/dataset.h"
#include "learn/f1_argmax.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace afm {
namespace learn {

// One scene's poses along the line, for λ in [0, 1]: all positives, and only
// the negatives that the argmax could label positive somewhere on [0, 1]
// (the others score below its pruning bound at both ends, hence everywhere).
struct LineScene {
    double kappa = 1; // 1 / max(P, 1), the scene's weight in ψ
    std::vector<float> pos_b, pos_d;   // scores at w_b and of d, in sd.positives order
    std::vector<float> neg_b, neg_d;   // the kept negatives'
    std::vector<uint32_t> neg_index;   // their pose indices, ascending
};

// The risk at one λ, with its slope there (a subgradient of R along d: the
// slope of the maximising labellings).
struct RiskAt {
    double lambda = 0;
    double risk = 0;  // R(w(λ))
    double slope = 0; // dR/dλ
};

// The labelling the argmax chose for one scene, as pose indices (missed
// positives, chosen negatives): what a cutting plane is summed from.
struct SceneLabelling {
    std::vector<uint32_t> missed, chosen;
    double loss = 0; // Δ of this labelling
};

// Runs fn(i) for i in [0, n) on up to nthreads threads (<= 0: every core).
// Callers write results per i and combine them in order afterwards, so the
// outcome does not depend on the thread count.
void for_each_index(size_t n, int nthreads, const std::function<void(size_t)> &fn);

class Line {
  public:
    // Scene s of d with scores sb (at w_b) and sd (of the direction; NULL
    // for d = 0), both over every pose of the scene.
    void add(const SceneData &sd, const float *sb, const float *sdir);
    // The same along a shift of every score: base sb + lo, direction hi − lo
    // (a line along the bias weight alone).
    void add_shift(const SceneData &sd, const float *sb, double lo, double hi);
    size_t size() const { return scenes_.size(); }
    const LineScene &scene(size_t s) const { return scenes_[s]; }

    // R and its slope at λ, scenes in parallel (results do not depend on
    // nthreads). labellings, if set, receives every scene's argmax.
    RiskAt at(double lambda, int nthreads, std::vector<SceneLabelling> *labellings = nullptr) const;

  private:
    template <typename B, typename D> void add_with(const SceneData &sd, B base, D dir);
    std::vector<LineScene> scenes_;
};

// The quadratic part of J along the line, ½‖u + λd‖² with u = w_b − w₀.
struct LineQuadratic {
    double uu = 0, ud = 0, dd = 0;
    double value(double lambda) const { return 0.5 * (uu + 2 * lambda * ud + lambda * lambda * dd); }
    double slope(double lambda) const { return ud + lambda * dd; }
};

// A convex function of x in [0, 1] at one x: its value and a subgradient.
struct ConvexPoint {
    double x = 0, value = 0, slope = 0;
};

struct ConvexMinimum {
    ConvexPoint at;          // the evaluated point of least value
    double lower = 0;        // a lower bound on the minimum over [0, 1]
    int evaluations = 0;
};

// Minimises a convex f on [0, 1] by a bracketing search: the slopes at 0 and
// 1 settle the ends; inside, each step evaluates where the tangents at the
// bracket's ends meet (exact at a kink of a piecewise-linear f, secant-fast
// where it is smooth), with a bisection when two such steps have not halved
// the bracket. Stops when the best value is within tolerance·(f(0) − best)
// of the tangents' lower bound, or after `evaluations` evaluations.
ConvexMinimum minimise_convex(const std::function<ConvexPoint(double)> &f, int evaluations, double tolerance);

struct LineMinimum {
    RiskAt at;              // at the λ chosen
    double objective = 0;   // J there
    double lower = 0;       // a lower bound on min J over [0, 1]
    int evaluations = 0;    // risk evaluations spent
};

// The λ in [0, 1] minimising J(λ) = q(λ) + C·R(λ) (minimise_convex).
LineMinimum minimise_on_line(const Line &line, const LineQuadratic &q, double c, int evaluations, int nthreads,
                             double tolerance = 1e-3);

} // namespace learn
} // namespace afm

#endif
