// The liblinear learners (liblinear_learners.h).
#include "learn/liblinear_learners.h"

#include "common/internal.h"
#include "learn/liblinear_problem.h"
#include "learn/metrics.h"
#include "learn/ssvm.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <tuple>

namespace afm {
namespace learn {
namespace {

void say(const LinearLearnerParams &p, const std::string &msg) {
    if (p.progress)
        p.progress(msg);
}

// Parameters are chosen on valid; with no validation scenes, on train.
const Dataset &selection_set(const Dataset &train, const Dataset &valid) {
    return valid.size() > 0 ? valid : train;
}

size_t count_positive(const std::vector<RowRef> &rows) {
    size_t n = 0;
    for (const RowRef &r : rows)
        n += r.y > 0;
    return n;
}

void check_trainable(const Dataset &train, const char *name) {
    if (train.positives() == 0 || train.positives() == train.poses())
        fail(AFM_EINVAL, "%s: the training scenes need positive and negative poses (%llu of %llu positive)", name,
             static_cast<unsigned long long>(train.positives()), static_cast<unsigned long long>(train.poses()));
}

struct Problem {
    std::vector<double> scale;
    std::unique_ptr<SparseProblem> sp;
    size_t positives = 0, negatives = 0;
};

Problem build(const Dataset &train, const std::vector<RowRef> &rows, std::vector<double> scale,
              const LinearLearnerParams &p, const char *name) {
    Problem pr;
    pr.scale = std::move(scale);
    pr.sp.reset(new SparseProblem(train, rows, pr.scale, p.bias));
    pr.positives = count_positive(rows);
    pr.negatives = rows.size() - pr.positives;
    say(p, format("%s: %zu rows (%zu positive), %.1f non-zero features a row", name, rows.size(), pr.positives,
                  rows.empty() ? 0.0 : static_cast<double>(pr.sp->nonzeros()) / rows.size()));
    return pr;
}

void fill_report(LinearLearnerReport *r, const Problem &pr, double c, double z, double f1, double neg_weight) {
    if (!r)
        return;
    r->negative_weight = neg_weight;
    r->imbalance = neg_weight * static_cast<double>(pr.negatives) / static_cast<double>(std::max<size_t>(1, pr.positives));
    r->c = c;
    r->z = z;
    r->select_f1 = f1;
    r->rows = pr.sp->rows();
    r->positives = pr.positives;
    r->nonzeros = pr.sp->nonzeros();
}

// Grid search over C for an SVM with threshold 0 (§3.3.4): the C whose model
// has the highest F1 on the selection set; the smallest such C on ties (the
// most regularised).
std::unique_ptr<Classifier> svm_grid(const char *name, const Problem &pr, LinearTrainOptions o, const Dataset &sel,
                                     const LinearLearnerParams &p, LinearLearnerReport *report) {
    if (o.weight_neg != 1.0)
        say(p, format("%s: negatives weighted %.4g", name, o.weight_neg));
    if (p.c_grid.empty())
        fail(AFM_EINVAL, "%s: empty C grid", name);
    double best_f1 = -1, best_c = 0;
    LinearModel best;
    for (double c : p.c_grid) {
        o.c = c;
        const LinearModel m = scaled_to_raw(train_liblinear(*pr.sp, o), pr.scale, p.bias);
        const Counts k = evaluate_linear(sel, m, 0.0f, p.tolerance, p.nthreads);
        say(p, format("%s: C = 2^%g: F1 %.4f (P %.4f, R %.4f)", name, std::log2(c), k.f1(), k.precision(),
                      k.recall()));
        if (k.f1() > best_f1) {
            best_f1 = k.f1();
            best_c = c;
            best = m;
        }
    }
    fill_report(report, pr, best_c, 1.0, best_f1, o.weight_neg);
    return std::unique_ptr<Classifier>(new LinearClassifier(name, std::move(best)));
}

LinearTrainOptions svm_options(const LinearLearnerParams &p) {
    LinearTrainOptions o;
    o.solver = p.l1_loss ? L2R_L1LOSS_SVC_DUAL : L2R_L2LOSS_SVC_DUAL;
    o.eps = p.eps_svm;
    return o;
}

// The class weight that makes the sampled negatives stand for all of them.
double negative_weight(const LinearLearnerParams &p, uint64_t neg_total, const Problem &pr) {
    if (!p.undo_subsampling || pr.negatives == 0)
        return 1.0;
    return static_cast<double>(neg_total) / static_cast<double>(pr.negatives);
}

// How many negatives stand for `ratio` negatives per positive of train
// (capped at train's own ratio), and the weight of each when they are more
// than `cap` rows (LinearLearnerParams::imbalance).
struct NegativePlan {
    size_t draw = 0;     // rows to keep
    double weight = 1;   // weight of each
    double ratio = 0;    // negatives per positive they stand for
};

NegativePlan plan_negatives(const Dataset &train, double ratio, size_t cap) {
    const double pos = static_cast<double>(train.positives());
    const double neg = static_cast<double>(train.poses() - train.positives());
    const double want = std::min(std::ceil(ratio * pos), neg);
    NegativePlan n;
    n.draw = static_cast<size_t>(std::min(want, static_cast<double>(std::max<size_t>(1, cap))));
    n.weight = n.draw > 0 && static_cast<double>(n.draw) < want ? want / static_cast<double>(n.draw) : 1.0;
    n.ratio = pos > 0 ? want / pos : 0;
    return n;
}

// The negatives of undersampling and of focused resampling's second stage.
NegativePlan balanced_negatives(const Dataset &train, const LinearLearnerParams &p) {
    return plan_negatives(train, p.imbalance > 0 ? p.imbalance : p.negatives_per_positive, p.max_negatives);
}

} // namespace

std::vector<double> LinearLearnerParams::default_c_grid() {
    std::vector<double> g;
    for (int e = -5; e <= 15; e += 2)
        g.push_back(std::ldexp(1.0, e));
    return g;
}

std::vector<double> LinearLearnerParams::default_z_grid() {
    std::vector<double> g;
    for (int k = -8; k <= 16; ++k)
        g.push_back(std::exp2(k / 2.0));
    return g;
}

std::unique_ptr<Classifier> train_svm_undersample(const Dataset &train, const Dataset &valid,
                                                  const LinearLearnerParams &p, LinearLearnerReport *report) {
    const char *name = "svm-undersample";
    check_trainable(train, name);
    const NegativePlan neg = balanced_negatives(train, p);
    const Problem pr = build(train, sample_rows(train, neg.draw, p.seed), feature_scale(train), p, name);
    LinearTrainOptions o = svm_options(p);
    o.weight_neg = neg.weight;
    return svm_grid(name, pr, o, selection_set(train, valid), p, report);
}

std::unique_ptr<Classifier> train_svm_focused(const Dataset &train, const Dataset &valid,
                                              const LinearLearnerParams &p, LinearLearnerReport *report) {
    const char *name = "svm-focused";
    check_trainable(train, name);
    const std::vector<double> scale = feature_scale(train);
    LinearModel first;
    {
        // Stage 1: the hyperplane of the imbalanced data. Its problem is
        // freed before stage 2 is built, so the two never coexist.
        uint64_t neg_total = 0;
        const Problem pr = build(train, sample_rows(train, p.max_negatives, p.seed, &neg_total), scale, p, name);
        LinearTrainOptions o = svm_options(p);
        o.c = p.focus_c;
        o.weight_neg = negative_weight(p, neg_total, pr);
        first = scaled_to_raw(train_liblinear(*pr.sp, o), scale, p.bias);
    }
    // Stage 2: every negative pose of train scored by it; keep the k closest
    // to the boundary with a bounded max-heap on (|f|, scene, index) — the
    // whole key, so that ties break the same way every run.
    const NegativePlan neg = balanced_negatives(train, p);
    const size_t k = neg.draw;
    using Key = std::tuple<float, uint32_t, uint32_t>;
    std::priority_queue<Key> heap;
    std::vector<float> f;
    for (size_t s = 0; s < train.size(); ++s) {
        const SceneData &sd = train.scene(s);
        f.resize(sd.count());
        train.score(s, first.w.data(), first.b, f.data(), p.nthreads);
        for (uint64_t i = 0; i < sd.count(); ++i) {
            if (sd.positive[i])
                continue;
            const Key key{std::fabs(f[i]), static_cast<uint32_t>(s), static_cast<uint32_t>(i)};
            if (heap.size() < k) {
                heap.push(key);
            } else if (k > 0 && key < heap.top()) {
                heap.pop();
                heap.push(key);
            }
        }
    }
    std::vector<RowRef> rows;
    for (size_t s = 0; s < train.size(); ++s)
        for (uint32_t i : train.scene(s).positives)
            rows.push_back(RowRef{static_cast<uint32_t>(s), i, 1});
    const float reach = heap.empty() ? 0.0f : std::get<0>(heap.top());
    std::vector<RowRef> near;
    while (!heap.empty()) {
        near.push_back(RowRef{std::get<1>(heap.top()), std::get<2>(heap.top()), -1});
        heap.pop();
    }
    std::sort(near.begin(), near.end(),
              [](const RowRef &a, const RowRef &b) { return std::tie(a.scene, a.index) < std::tie(b.scene, b.index); });
    say(p, format("%s: %zu negatives nearest the first hyperplane (|f| <= %.4f)", name, near.size(),
                  static_cast<double>(reach)));
    rows.insert(rows.end(), near.begin(), near.end());
    const Problem pr = build(train, rows, scale, p, name);
    LinearTrainOptions o = svm_options(p);
    o.weight_neg = neg.weight;
    return svm_grid(name, pr, o, selection_set(train, valid), p, report);
}

std::unique_ptr<Classifier> train_zsvm(const Dataset &train, const Dataset &valid, const LinearLearnerParams &p,
                                       LinearLearnerReport *report) {
    const char *name = "zsvm";
    check_trainable(train, name);
    if (p.c_grid.empty() || p.z_grid.empty())
        fail(AFM_EINVAL, "%s: empty C or z grid", name);
    uint64_t neg_total = 0;
    const NegativePlan neg = plan_negatives(train, p.imbalance, p.max_negatives);
    const Problem pr = build(train, sample_rows(train, p.imbalance > 0 ? neg.draw : p.max_negatives, p.seed, &neg_total),
                             feature_scale(train), p, name);
    const Dataset &sel = selection_set(train, valid);
    const SparseProblem &sp = *pr.sp;
    const size_t n1 = static_cast<size_t>(sp.dims()) + 1;
    LinearTrainOptions o;
    o.solver = L2R_L2LOSS_SVC_DUAL; // the multipliers are recoverable only for the squared hinge
    o.eps = p.eps_svm;
    o.weight_neg = p.imbalance > 0 ? neg.weight : negative_weight(p, neg_total, pr);
    if (o.weight_neg != 1.0)
        say(p, format("%s: negatives weighted %.4g", name, o.weight_neg));
    double best_f1 = -1, best_c = 0, best_z = 1;
    std::vector<double> best_w, best_wpos;
    std::vector<float> sz;
    for (double c : p.c_grid) {
        o.c = c;
        const std::vector<double> w = train_liblinear(sp, o);
        // w₊ = Σ_{y_i = +1} α_i x_i in scaled space. With the bias learnt as a
        // feature, the bias too is a sum over support vectors; eq. 4.3 keeps
        // b out of the scaling, so w₊'s bias entry is dropped.
        std::vector<double> wpos(n1, 0.0);
        for (size_t r = 0; r < sp.rows(); ++r) {
            if (sp.label(r) < 0)
                continue;
            const double alpha = 2 * c * o.weight_pos * std::max(0.0, 1 - sp.dot(r, w.data()));
            if (alpha > 0)
                sp.axpy(r, alpha, wpos.data());
        }
        wpos.back() = 0;
        const LinearModel mf = scaled_to_raw(w, pr.scale, p.bias), mg = scaled_to_raw(wpos, pr.scale, p.bias);
        // f_z = f + (z − 1)·w₊·x: two scoring passes per C, then every z is
        // a sum and an evaluation.
        std::vector<std::vector<float>> fs(sel.size()), gs(sel.size());
        for (size_t s = 0; s < sel.size(); ++s) {
            fs[s].resize(sel.scene(s).count());
            gs[s].resize(sel.scene(s).count());
            sel.score(s, mf.w.data(), mf.b, fs[s].data(), p.nthreads);
            sel.score(s, mg.w.data(), mg.b, gs[s].data(), p.nthreads);
        }
        auto at = [&](double z) {
            Counts k;
            const float zm1 = static_cast<float>(z - 1);
            for (size_t s = 0; s < sel.size(); ++s) {
                const SceneData &sd = sel.scene(s);
                sz.resize(sd.count());
                for (uint64_t i = 0; i < sd.count(); ++i)
                    sz[i] = fs[s][i] + zm1 * gs[s][i];
                int dims[4];
                afm_pose_iter_dims(sd.it.get(), dims, nullptr);
                k += evaluate(dims, sz.data(), sd.positive.data(), 0.0f, p.tolerance, sd.ignore());
            }
            return k;
        };
        // The coarse grid, then 16 geometric steps across the neighbours of
        // its best z: the scaled features are not centred, so w₊·x is large
        // for every pose and F1 is sharply peaked in z (the sensitivity the
        // thesis reports, §4.3.2.1).
        std::vector<double> zs = p.z_grid;
        std::sort(zs.begin(), zs.end());
        std::vector<Counts> per_z;
        for (double z : zs)
            per_z.push_back(at(z));
        size_t zb = 0;
        for (size_t zi = 1; zi < per_z.size(); ++zi)
            if (per_z[zi].f1() > per_z[zb].f1())
                zb = zi;
        double zbest = zs[zb];
        Counts kbest = per_z[zb];
        const double lo = zs[zb > 0 ? zb - 1 : zb], hi = zs[zb + 1 < zs.size() ? zb + 1 : zb];
        for (int k = 1; hi > lo && lo > 0 && k < 16; ++k) {
            const double z = lo * std::pow(hi / lo, k / 16.0);
            const Counts kz = at(z);
            if (kz.f1() > kbest.f1()) {
                kbest = kz;
                zbest = z;
            }
        }
        say(p, format("%s: C = 2^%g: F1 %.4f at z = %.4g (P %.4f, R %.4f)", name, std::log2(c), kbest.f1(), zbest,
                      kbest.precision(), kbest.recall()));
        if (kbest.f1() > best_f1) {
            best_f1 = kbest.f1();
            best_c = c;
            best_z = zbest;
            best_w = w;
            best_wpos = wpos;
        }
    }
    for (size_t k = 0; k < n1; ++k)
        best_w[k] += (best_z - 1) * best_wpos[k];
    fill_report(report, pr, best_c, best_z, best_f1, o.weight_neg);
    return std::unique_ptr<Classifier>(new LinearClassifier(name, scaled_to_raw(best_w, pr.scale, p.bias)));
}

std::unique_ptr<Classifier> train_svm_cost(const Dataset &train, const Dataset &valid, const LinearLearnerParams &p,
                                           LinearLearnerReport *report) {
    const char *name = "svm-cost";
    check_trainable(train, name);
    const NegativePlan neg = plan_negatives(train, p.imbalance, p.max_negatives);
    const Problem pr =
        build(train, sample_rows(train, p.imbalance > 0 ? neg.draw : p.max_negatives, p.seed), feature_scale(train), p,
              name);
    LinearTrainOptions o = svm_options(p);
    o.weight_pos = static_cast<double>(pr.negatives) / static_cast<double>(std::max<size_t>(1, pr.positives));
    if (p.imbalance > 0) {
        // The ratio the (weighted) negatives stand for.
        o.weight_neg = neg.weight;
        o.weight_pos *= neg.weight;
    }
    say(p, format("%s: C+/C- = %.3f", name, o.weight_pos));
    return svm_grid(name, pr, o, selection_set(train, valid), p, report);
}

std::unique_ptr<Classifier> train_logreg_f1(const Dataset &train, const Dataset &valid,
                                            const LinearLearnerParams &p, LinearLearnerReport *report) {
    const char *name = "logreg-f1";
    check_trainable(train, name);
    if (p.c_grid.empty())
        fail(AFM_EINVAL, "%s: empty C grid", name);
    uint64_t neg_total = 0;
    const NegativePlan neg = plan_negatives(train, p.imbalance, p.max_negatives);
    const std::vector<RowRef> rows = sample_rows(train, p.imbalance > 0 ? neg.draw : p.max_negatives, p.seed, &neg_total);
    const Problem pr = build(train, rows, feature_scale(train), p, name);
    LinearTrainOptions o;
    o.solver = L2R_LR;
    o.eps = p.eps_logreg;
    o.weight_neg = p.imbalance > 0
                       ? neg.weight
                       : static_cast<double>(neg_total) / static_cast<double>(std::max<size_t>(1, pr.negatives));
    say(p, format("%s: negatives weighted %.3f", name, o.weight_neg));
    const Dataset &sel = selection_set(train, valid);
    // Ascending C with each solution as the next one's start: the primal
    // Newton solver then needs a few iterations per C.
    std::vector<double> c_sorted = p.c_grid;
    std::sort(c_sorted.begin(), c_sorted.end());
    std::vector<double> w;
    double best_f1 = -1, best_c = 0;
    std::unique_ptr<LinearClassifier> best;
    for (double c : c_sorted) {
        o.c = c;
        w = train_liblinear(*pr.sp, o, w.empty() ? nullptr : &w);
        std::unique_ptr<LinearClassifier> m(new LinearClassifier(name, scaled_to_raw(w, pr.scale, p.bias)));
        double f1 = 0;
        m->threshold = tune_threshold(*m, sel, p.tolerance, &f1, p.nthreads);
        say(p, format("%s: C = 2^%g: F1 %.4f at threshold %.4f", name, std::log2(c), f1, m->threshold));
        if (f1 > best_f1) {
            best_f1 = f1;
            best_c = c;
            best = std::move(m);
        }
    }
    fill_report(report, pr, best_c, 1.0, best_f1, o.weight_neg);
    return std::unique_ptr<Classifier>(best.release());
}

const std::vector<std::string> &linear_learner_names() {
    static const std::vector<std::string> names = {"svm-undersample", "svm-focused", "zsvm", "svm-cost", "logreg-f1"};
    return names;
}

std::unique_ptr<Classifier> train_linear_learner(const std::string &name, const Dataset &train,
                                                 const Dataset &valid, const LinearLearnerParams &p,
                                                 LinearLearnerReport *report) {
    if (name == "svm-undersample")
        return train_svm_undersample(train, valid, p, report);
    if (name == "svm-focused")
        return train_svm_focused(train, valid, p, report);
    if (name == "zsvm")
        return train_zsvm(train, valid, p, report);
    if (name == "svm-cost")
        return train_svm_cost(train, valid, p, report);
    if (name == "logreg-f1")
        return train_logreg_f1(train, valid, p, report);
    return nullptr;
}

} // namespace learn
} // namespace afm
