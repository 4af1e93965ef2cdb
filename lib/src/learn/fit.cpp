// One learner trained on training sets for the C API (fit.h): the S-SVM
// at each C (ssvm.h), the liblinear baselines (liblinear_learners.h) and
// naive Bayes (naive_bayes.h), on each feature map asked for.
#include "learn/fit.h"

#include "common/internal.h"
#include "learn/liblinear_learners.h"
#include "learn/naive_bayes.h"
#include "learn/ssvm.h"
#include "learn/ssvm_cv.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace afm {
namespace learn {
namespace {

const char *const kModelLearners[] = {"ssvm", "logreg-f1", "svm-undersample", "svm-cost", "svm-focused", "zsvm"};

bool is_nb(const std::string &learner) { return learner == "nb-gauss" || learner == "nb-kde"; }

void say(const afm_train_params_t &p, const std::string &line) {
    if (p.progress)
        p.progress(line.c_str(), p.user);
}

// fn names the C entry point in messages.
void check_params(const afm_train_params_t &p, bool for_model, const char *fn) {
    const std::string learner = p.learner ? p.learner : "";
    const bool known = std::any_of(std::begin(kModelLearners), std::end(kModelLearners),
                                   [&](const char *k) { return learner == k; });
    if (!known && !(is_nb(learner) && !for_model))
        fail(AFM_EINVAL, "%s: unknown learner '%s' (ssvm, logreg-f1, svm-undersample, svm-cost, svm-focused, zsvm%s)",
             fn, learner.c_str(), for_model ? "" : ", nb-gauss, nb-kde");
    if (p.n_c > 0 && !p.c)
        fail(AFM_EINVAL, "%s: %zu C values but no array", fn, p.n_c);
    for (size_t i = 0; i < p.n_c; ++i)
        if (!(p.c[i] > 0) || !std::isfinite(p.c[i]))
            fail(AFM_EINVAL, "%s: C must be positive and finite, got %g", fn, p.c[i]);
    if (p.squares < -1 || p.squares > 1)
        fail(AFM_EINVAL, "%s: squares is -1 (choose), 0 or 1, got %d", fn, p.squares);
    if (p.iterations < 1)
        fail(AFM_EINVAL, "%s: iterations must be at least 1, got %d", fn, p.iterations);
    if (!(p.ssvm_epsilon >= 0))
        fail(AFM_EINVAL, "%s: ssvm_epsilon must be >= 0", fn);
    if (!(p.ssvm_offset >= 0 && p.ssvm_offset <= 1))
        fail(AFM_EINVAL, "%s: ssvm_offset must be in [0, 1]", fn);
    const bool ssvm = learner == "ssvm";
    if (!ssvm && (p.ssvm_init || p.ssvm_cv || p.ssvm_tune_threshold))
        fail(AFM_EINVAL, "%s: ssvm_init, ssvm_cv and ssvm_tune_threshold are for the ssvm learner", fn);
    if (!ssvm && (p.iteration || p.monitor))
        fail(AFM_EINVAL, "%s: iteration and monitor are for the ssvm learner", fn);
    if (p.ssvm_init) {
        const auto &names = linear_learner_names();
        if (std::find(names.begin(), names.end(), p.ssvm_init) == names.end())
            fail(AFM_EINVAL, "%s: ssvm_init needs a linear baseline (logreg-f1, svm-undersample, svm-cost, "
                             "svm-focused, zsvm), got '%s'",
                 fn, p.ssvm_init);
    }
    if (p.ssvm_cv < 0 || p.ssvm_cv == 1)
        fail(AFM_EINVAL, "%s: ssvm_cv is 0 or at least 2 folds, got %d", fn, p.ssvm_cv);
    if (p.ssvm_cv && p.n_c < 2)
        fail(AFM_EINVAL, "%s: ssvm_cv needs at least two C values", fn);
    if (!(p.imbalance >= 0) || !std::isfinite(p.imbalance))
        fail(AFM_EINVAL, "%s: imbalance must be finite and >= 0, got %g", fn, p.imbalance);
    if (ssvm && p.imbalance > 0)
        fail(AFM_EINVAL, "%s: imbalance is for the baselines, not the ssvm learner", fn);
}

struct Trained {
    std::unique_ptr<Classifier> classifier;
    double c = 0;
    int iteration = -1; // ssvm: the kept iteration of that C
};

afm_train_iteration_t iteration_of(int squares, double c, const SsvmIteration &it) {
    afm_train_iteration_t out;
    std::memset(&out, 0, sizeof out);
    out.squares = squares;
    out.c = c;
    out.iteration = it.iteration;
    out.kept = static_cast<int>(it.best);
    out.objective = it.objective;
    out.risk = it.risk;
    out.norm = it.norm;
    out.slack = it.slack;
    out.dual = it.dual;
    out.gap = it.gap;
    out.violation = it.violation;
    out.loss = it.loss;
    out.lambda = it.lambda;
    out.train = to_eval(it.train);
    out.valid = to_eval(it.valid);
    out.seconds = it.seconds;
    return out;
}

// The S-SVM at each C (C chosen by cross-validation over the training rooms
// first when asked); the C and iteration with the best validation F1.
// monitor (may be NULL) is evaluated at every iteration for o.iteration.
Trained train_ssvm_c(const Dataset &train, const Dataset &valid, const Dataset *monitor, std::vector<double> cs,
                     const afm_train_params_t &o, const char *fn) {
    SsvmParams base;
    base.max_iterations = o.iterations;
    base.nthreads = o.nthreads;
    base.line_search = !o.ssvm_plain && o.ssvm_init; // see SsvmParams::line_search
    base.plane_offset = o.ssvm_offset;
    base.epsilon = o.ssvm_epsilon;
    LinearModel w0;
    if (o.ssvm_init) {
        LinearLearnerParams lp;
        lp.nthreads = o.nthreads;
        std::unique_ptr<Classifier> c = train_linear_learner(o.ssvm_init, train, valid, lp);
        if (!c || !c->linear(&w0))
            fail(AFM_EINVAL, "%s: ssvm_init %s: not a linear learner", fn, o.ssvm_init);
        w0.b -= c->threshold; // decision at 0
        base.init = &w0;
        say(o, format("warm start from %s (threshold %.4g folded into the bias)", o.ssvm_init, c->threshold));
    }
    if (o.ssvm_cv > 0 && cs.size() > 1) {
        if (static_cast<size_t>(o.ssvm_cv) > train.size())
            fail(AFM_EINVAL, "%s: ssvm_cv %d: only %zu training rooms", fn, o.ssvm_cv, train.size());
        const SsvmCvResult cv =
            select_ssvm_c(train, o.ssvm_cv, cs, base, [&](const std::string &m) { say(o, "cv: " + m); });
        say(o, format("cv: C %g chosen (pooled held-out F1 %.3f over %d folds)", cv.points[cv.best].c,
                      cv.points[cv.best].f1(), o.ssvm_cv));
        cs = {cv.points[cv.best].c};
    }
    Trained best;
    double best_f1 = -1;
    for (double c : cs) {
        SsvmParams p = base;
        p.c = c;
        bool slack_positive = false;
        SsvmResult r = train_ssvm(train, valid, p, [&](const SsvmIteration &it) {
            slack_positive = slack_positive || it.slack > 1e-9;
            say(o, format("C %-8g it %3d  objective %.5g  gap %.3g  risk %.4f  slack %.4f  |w-w0| %.4g  lambda %.4f "
                          "(%d evals)  F1 train %.3f  valid %.3f  %6.1f s (score %.1f line %.1f plane %.1f valid %.1f)",
                          c, it.iteration, it.objective, it.gap, it.risk, it.slack, it.norm, it.lambda,
                          it.line_evaluations, it.train.f1(), it.valid.f1(), it.seconds, it.t_score, it.t_line,
                          it.t_plane, it.t_valid));
            if (o.iteration) {
                afm_train_iteration_t out = iteration_of(train.layout().squares, c, it);
                if (monitor)
                    out.monitor = to_eval(evaluate_linear(*monitor, it.model, 0.0f, kTolerance, o.nthreads));
                o.iteration(&out, o.user);
            }
        });
        const SsvmIteration &b = r.history[r.best];
        const double f1 = valid.size() ? b.valid.f1() : b.train.f1();
        say(o, format("C %g: best iteration %d, validation F1 %.3f, slack %.4f, |w-w0| %.4g%s%s", c, b.iteration, f1,
                      b.slack, b.norm, r.converged ? " (converged)" : "",
                      slack_positive      ? ""
                      : !base.line_search ? " (slack 0 at every iteration: C does not bind; a larger C gives the same "
                                            "model)"
                                          : " (QP slack 0 at every iteration: C acts only through the line search)"));
        if (f1 > best_f1) {
            best_f1 = f1;
            best.c = c;
            best.iteration = b.iteration;
            best.classifier = std::make_unique<LinearClassifier>("ssvm", b.model);
        }
    }
    if (o.ssvm_tune_threshold && valid.size()) {
        double f1 = 0;
        best.classifier->threshold = tune_threshold(*best.classifier, valid, kTolerance, &f1, o.nthreads);
        say(o, format("threshold %.4g: validation F1 %.3f", best.classifier->threshold, f1));
    }
    return best;
}

// Naive Bayes on all positives and a sample of negatives (imbalance and
// max_negatives, afm/learn.h), its threshold tuned on valid; one thread.
Trained train_nb(const std::string &learner, const Dataset &train, const Dataset &valid, const afm_train_params_t &o,
                 afm_train_report_t &rep) {
    NaiveBayesParams p;
    p.nthreads = 1;
    p.tune = valid.size() ? &valid : nullptr;
    if (o.progress)
        p.progress = [&](const std::string &s) { say(o, s); };
    if (o.max_negatives)
        p.max_negatives = static_cast<size_t>(o.max_negatives);
    const double pos = static_cast<double>(train.positives());
    if (o.imbalance > 0) {
        const double want = std::ceil(o.imbalance * pos);
        p.max_negatives = static_cast<size_t>(std::min(want, static_cast<double>(p.max_negatives)));
    }
    rep.rows = train.positives() + p.max_negatives;
    rep.positives = train.positives();
    rep.imbalance = static_cast<double>(p.max_negatives) / pos;
    Trained t;
    t.classifier = learner == "nb-gauss" ? fit_nb_gauss(train, p) : fit_nb_kde(train, p);
    return t;
}

Trained train_baseline(const std::string &learner, const Dataset &train, const Dataset &valid,
                       const std::vector<double> &cs, const afm_train_params_t &o, afm_train_report_t &rep) {
    LinearLearnerParams lp;
    if (!cs.empty())
        lp.c_grid = cs;
    lp.nthreads = o.nthreads;
    if (o.progress)
        lp.progress = [&](const std::string &s) { say(o, s); };
    if (o.imbalance > 0)
        lp.imbalance = o.imbalance;
    if (o.max_negatives)
        lp.max_negatives = static_cast<size_t>(o.max_negatives);
    LinearLearnerReport r;
    Trained t;
    t.classifier = train_linear_learner(learner, train, valid, lp, &r);
    t.c = r.c;
    rep.rows = r.rows;
    rep.positives = r.positives;
    rep.negative_weight = r.negative_weight;
    rep.imbalance = r.imbalance;
    return t;
}

// One learner on one feature map (train, valid and monitor of that map).
Fit fit_layout(const Dataset &train, const Dataset &valid, const Dataset *monitor, const afm_train_params_t &p,
               bool for_model, bool measure, const char *fn) {
    const std::string learner = p.learner;
    const std::vector<double> cs(p.c, p.c + p.n_c);
    Fit f;
    f.report.ssvm_iteration = -1;
    f.report.negative_weight = 1;
    Trained t;
    if (learner == "ssvm")
        t = train_ssvm_c(train, valid, monitor, cs.empty() ? std::vector<double>{1.0} : cs, p, fn);
    else if (is_nb(learner))
        t = train_nb(learner, train, valid, p, f.report);
    else
        t = train_baseline(learner, train, valid, cs, p, f.report);
    LinearModel lm;
    if (!t.classifier || (for_model && !t.classifier->linear(&lm)))
        fail(AFM_EINVAL, "%s: %s: the learner gave no linear classifier", fn, train.skeleton().name);
    const Dataset &sel = valid.size() ? valid : train;
    if (measure) {
        f.counts = test(*t.classifier, sel, p.nthreads);
        f.measured = true;
    }
    if (for_model)
        f.platt = platt_fit_dataset(*t.classifier, sel, 0, p.nthreads);
    f.classifier = std::move(t.classifier);
    f.report.c = t.c;
    f.report.ssvm_iteration = t.iteration;
    f.layout = train.layout();
    return f;
}

bool same_grid(const afm_trainset &a, const afm_trainset &b) {
    return std::strcmp(a.data.skeleton().name, b.data.skeleton().name) == 0 &&
           a.grid.theta_steps == b.grid.theta_steps && a.grid.z_levels == b.grid.z_levels;
}

} // namespace

Counts test(const Classifier &c, const Dataset &d, int nthreads) {
    Counts total;
    std::vector<float> scores;
    for (size_t s = 0; s < d.size(); ++s) {
        const SceneData &sd = d.scene(s);
        scores.resize(sd.count());
        c.score_scene(d, s, scores.data(), nthreads);
        int dims[4];
        afm_pose_iter_dims(sd.it.get(), dims, nullptr);
        total += evaluate(dims, scores.data(), sd.positive.data(), c.threshold, kTolerance, sd.ignore());
    }
    return total;
}

Fit fit(const afm_trainset &train_set, const afm_trainset *valid_set, const afm_train_params_t &p, bool for_model) {
    const char *fn = for_model ? "afm_train" : "afm_classifier_train";
    check_params(p, for_model, fn);
    const Dataset &train = train_set.data;
    const Dataset empty(train.skeleton(), &train_set.grid, nullptr);
    const Dataset &valid = valid_set ? valid_set->data : empty;
    const char *name = train.skeleton().name;
    if (valid_set && !same_grid(*valid_set, train_set))
        fail(AFM_EINVAL, "%s: the training set is of %s on %d headings, the validation set of %s on %d", fn, name,
             train_set.grid.theta_steps, valid.skeleton().name, valid_set->grid.theta_steps);
    if (p.monitor && !same_grid(*p.monitor, train_set))
        fail(AFM_EINVAL, "%s: the training set is of %s on %d headings, the monitor set of %s on %d", fn, name,
             train_set.grid.theta_steps, p.monitor->data.skeleton().name, p.monitor->grid.theta_steps);
    if (train.positives() == 0)
        fail(AFM_EINVAL, "%s: %s: the training rooms hold no positive pose", fn, name);
    // Each feature map asked for, trained on the same rooms; the one with
    // the better validation F1 is kept (the first on a tie).
    std::vector<int> maps = p.squares < 0 ? std::vector<int>{0, 1} : std::vector<int>{p.squares};
    const bool measure = for_model || maps.size() > 1;
    Fit best;
    double f1[2] = {NAN, NAN};
    for (int sq : maps) {
        afm_feature_layout_t l = train.layout();
        afm_feature_layout_set_squares(&l, sq);
        if (maps.size() > 1)
            say(p, format("features: %s", sq ? "with squares" : "raw"));
        std::unique_ptr<Dataset> monitor;
        if (p.monitor)
            monitor = std::make_unique<Dataset>(p.monitor->data.with_layout(l));
        Fit f = fit_layout(train.with_layout(l), valid.with_layout(l), monitor.get(), p, for_model, measure, fn);
        if (f.measured)
            f1[sq] = f.counts.f1();
        if (maps.size() > 1)
            say(p, format("features %s: validation F1 %.3f", sq ? "with squares" : "raw", f.counts.f1()));
        if (!best.classifier || f.counts.f1() > best.counts.f1())
            best = std::move(f);
    }
    best.report.squares = best.layout.squares;
    best.report.f1_raw = f1[0];
    best.report.f1_squares = f1[1];
    return best;
}

} // namespace learn
} // namespace afm
