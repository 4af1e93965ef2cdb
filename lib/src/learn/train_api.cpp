// The C API for learning (afm/learn.h): training sets over the Dataset of
// learn/dataset.h, and afm_train / afm_evaluate over the learners of
// learn/ssvm.h and learn/liblinear_learners.h. afm-train is a command line
// over this.
#include "afm/learn.h"

#include "common/internal.h"
#include "learn/classifier.h"
#include "learn/liblinear_learners.h"
#include "learn/platt.h"
#include "learn/ssvm.h"
#include "learn/ssvm_cv.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

using afm::fail;
using afm::format;
using namespace afm::learn;

struct afm_trainset {
    afm_trainset(const afm_skeleton_t &sk, const afm_pose_grid_t &g) : grid(g), data(sk, &grid, nullptr) {}
    afm_pose_grid_t grid;
    Dataset data;
};

namespace {

constexpr double kTolerance = M_PI / 6; // the protocol's heading tolerance (§3.4.2)

const char *const kLearners[] = {"ssvm", "logreg-f1", "svm-undersample", "svm-cost", "svm-focused", "zsvm"};

void say(const afm_train_params_t &p, const std::string &line) {
    if (p.progress)
        p.progress(line.c_str(), p.user);
}

void check_params(const afm_train_params_t &p) {
    const std::string learner = p.learner ? p.learner : "";
    if (std::none_of(std::begin(kLearners), std::end(kLearners), [&](const char *k) { return learner == k; }))
        fail(AFM_EINVAL, "afm_train: unknown learner '%s' (ssvm, logreg-f1, svm-undersample, svm-cost, svm-focused, "
                         "zsvm)",
             learner.c_str());
    if (p.n_c > 0 && !p.c)
        fail(AFM_EINVAL, "afm_train: %zu C values but no array", p.n_c);
    for (size_t i = 0; i < p.n_c; ++i)
        if (!(p.c[i] > 0) || !std::isfinite(p.c[i]))
            fail(AFM_EINVAL, "afm_train: C must be positive and finite, got %g", p.c[i]);
    if (p.squares < -1 || p.squares > 1)
        fail(AFM_EINVAL, "afm_train: squares is -1 (choose), 0 or 1, got %d", p.squares);
    if (p.iterations < 1)
        fail(AFM_EINVAL, "afm_train: iterations must be at least 1, got %d", p.iterations);
    if (!(p.ssvm_epsilon >= 0))
        fail(AFM_EINVAL, "afm_train: ssvm_epsilon must be >= 0");
    if (!(p.ssvm_offset >= 0 && p.ssvm_offset <= 1))
        fail(AFM_EINVAL, "afm_train: ssvm_offset must be in [0, 1]");
    const bool ssvm = learner == "ssvm";
    if (!ssvm && (p.ssvm_init || p.ssvm_cv || p.ssvm_tune_threshold))
        fail(AFM_EINVAL, "afm_train: ssvm_init, ssvm_cv and ssvm_tune_threshold are for the ssvm learner");
    if (p.ssvm_init) {
        const auto &names = linear_learner_names();
        if (std::find(names.begin(), names.end(), p.ssvm_init) == names.end())
            fail(AFM_EINVAL, "afm_train: ssvm_init needs a linear baseline (logreg-f1, svm-undersample, svm-cost, "
                             "svm-focused, zsvm), got '%s'",
                 p.ssvm_init);
    }
    if (p.ssvm_cv < 0 || p.ssvm_cv == 1)
        fail(AFM_EINVAL, "afm_train: ssvm_cv is 0 or at least 2 folds, got %d", p.ssvm_cv);
    if (p.ssvm_cv && p.n_c < 2)
        fail(AFM_EINVAL, "afm_train: ssvm_cv needs at least two C values");
}

struct Trained {
    std::unique_ptr<Classifier> classifier;
    double c = 0;
};

// The S-SVM at each C (C chosen by cross-validation over the training rooms
// first when asked); the C and iteration with the best validation F1.
Trained train_ssvm_c(const Dataset &train, const Dataset &valid, std::vector<double> cs, const afm_train_params_t &o) {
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
            fail(AFM_EINVAL, "afm_train: ssvm_init %s: not a linear learner", o.ssvm_init);
        w0.b -= c->threshold; // decision at 0
        base.init = &w0;
        say(o, format("warm start from %s (threshold %.4g folded into the bias)", o.ssvm_init, c->threshold));
    }
    if (o.ssvm_cv > 0 && cs.size() > 1) {
        if (static_cast<size_t>(o.ssvm_cv) > train.size())
            fail(AFM_EINVAL, "afm_train: ssvm_cv %d: only %zu training rooms", o.ssvm_cv, train.size());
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

// One learner trained on one feature map, with its counts at its threshold
// and its calibration on the validation rooms (the training rooms without).
struct Fit {
    std::unique_ptr<Classifier> classifier;
    double c = 0;
    LinearModel lm;
    Counts counts;
    PlattModel platt;
    afm_feature_layout_t layout{};
};

Fit fit_layout(const Dataset &train, const Dataset &valid, const afm_train_params_t &p) {
    const std::string learner = p.learner;
    const std::vector<double> cs(p.c, p.c + p.n_c);
    Trained t;
    if (learner == "ssvm") {
        t = train_ssvm_c(train, valid, cs.empty() ? std::vector<double>{1.0} : cs, p);
    } else {
        LinearLearnerParams lp;
        if (!cs.empty())
            lp.c_grid = cs;
        lp.nthreads = p.nthreads;
        if (p.progress)
            lp.progress = [&](const std::string &s) { say(p, s); };
        LinearLearnerReport rep;
        t.classifier = train_linear_learner(learner, train, valid, lp, &rep);
        t.c = rep.c;
    }
    Fit f;
    if (!t.classifier || !t.classifier->linear(&f.lm))
        fail(AFM_EINVAL, "afm_train: %s: the learner gave no linear classifier", train.skeleton().name);
    const Dataset &sel = valid.size() ? valid : train;
    f.counts = evaluate_linear(sel, f.lm, t.classifier->threshold, kTolerance, p.nthreads);
    f.platt = platt_fit_dataset(*t.classifier, sel, 0, p.nthreads);
    f.classifier = std::move(t.classifier);
    f.c = t.c;
    f.layout = train.layout();
    return f;
}

std::string now_utc() {
    char buf[32];
    std::time_t t = std::time(nullptr);
    std::tm tm;
    gmtime_r(&t, &tm);
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

void fill_eval(const Counts &c, afm_eval_t *out) {
    if (out)
        *out = to_eval(c);
}

} // namespace

extern "C" {

afm_trainset_t *afm_trainset_create(const afm_skeleton_t *sk, const afm_pose_grid_t *g) {
    return afm::guard_ptr<afm_trainset_t>([&]() -> afm_trainset_t * {
        if (!sk)
            fail(AFM_EINVAL, "afm_trainset_create: NULL skeleton");
        afm_pose_grid_t grid;
        afm_pose_grid_default(&grid);
        if (g)
            grid = *g;
        for (int a = 0; a < 2; ++a)
            if (!std::isnan(grid.region_min[a]) || !std::isnan(grid.region_max[a]))
                fail(AFM_EINVAL, "afm_trainset_create: a model covers whole scenes: the grid's region must be NaN");
        if (grid.theta_steps < 1 || grid.z_levels < 0)
            fail(AFM_EINVAL, "afm_trainset_create: %d headings and %d torso levels", grid.theta_steps, grid.z_levels);
        return new afm_trainset(*sk, grid);
    });
}

void afm_trainset_destroy(afm_trainset_t *set) { delete set; }

int afm_trainset_add(afm_trainset_t *set, const afm_scene_t *scene, const afm_labels_t *labels, const char *name) {
    return afm::guard([&] {
        if (!set || !scene || !labels)
            fail(AFM_EINVAL, "afm_trainset_add: NULL argument");
        set->data.add(scene, labels, name ? name : format("room %zu", set->data.size() + 1));
    });
}

size_t afm_trainset_rooms(const afm_trainset_t *set) { return set ? set->data.size() : 0; }
uint64_t afm_trainset_poses(const afm_trainset_t *set) { return set ? set->data.poses() : 0; }
uint64_t afm_trainset_positives(const afm_trainset_t *set) { return set ? set->data.positives() : 0; }

void afm_train_params_default(afm_train_params_t *p) {
    if (!p)
        return;
    std::memset(p, 0, sizeof *p);
    p->learner = "ssvm";
    p->iterations = 40;
    p->ssvm_epsilon = 0.01;
    p->ssvm_offset = 0.1;
}

int afm_train(const afm_trainset_t *train_set, const afm_trainset_t *valid_set, const afm_train_params_t *params,
              afm_model_t *model, afm_eval_t *on_valid) {
    return afm::guard([&] {
        if (!train_set || !model)
            fail(AFM_EINVAL, "afm_train: NULL argument");
        afm_train_params_t p;
        afm_train_params_default(&p);
        if (params)
            p = *params;
        check_params(p);
        const Dataset &train = train_set->data;
        const Dataset empty(train.skeleton(), &train_set->grid, nullptr);
        const Dataset &valid = valid_set ? valid_set->data : empty;
        const char *name = train.skeleton().name;
        if (valid_set && (std::strcmp(valid.skeleton().name, name) != 0 ||
                          valid_set->grid.theta_steps != train_set->grid.theta_steps ||
                          valid_set->grid.z_levels != train_set->grid.z_levels))
            fail(AFM_EINVAL, "afm_train: the training set is of %s on %d headings, the validation set of %s on %d",
                 name, train_set->grid.theta_steps, valid.skeleton().name, valid_set->grid.theta_steps);
        if (train.positives() == 0)
            fail(AFM_EINVAL, "afm_train: %s: the training rooms hold no positive pose", name);
        // Each feature map asked for, trained on the same rooms; the one
        // with the better validation F1 is kept (the first on a tie).
        std::vector<int> maps = p.squares < 0 ? std::vector<int>{0, 1} : std::vector<int>{p.squares};
        Fit fit;
        for (int sq : maps) {
            afm_feature_layout_t l = train.layout();
            afm_feature_layout_set_squares(&l, sq);
            if (maps.size() > 1)
                say(p, format("features: %s", sq ? "with squares" : "raw"));
            Fit f = fit_layout(train.with_layout(l), valid.with_layout(l), p);
            if (maps.size() > 1)
                say(p, format("features %s: validation F1 %.3f", sq ? "with squares" : "raw", f.counts.f1()));
            if (!fit.classifier || f.counts.f1() > fit.counts.f1())
                fit = std::move(f);
        }
        const std::string learner = p.learner;
        afm_model_affordance_t a;
        std::memset(&a, 0, sizeof a);
        a.skeleton = train.skeleton();
        a.layout = fit.layout;
        a.theta_steps = train_set->grid.theta_steps;
        a.z_levels = train_set->grid.z_levels;
        a.weights = fit.lm.w.data();
        a.bias = fit.lm.b;
        a.threshold = fit.classifier->threshold;
        a.platt_a = fit.platt.a;
        a.platt_b = fit.platt.b;
        std::snprintf(a.learner, sizeof a.learner, "%s", learner.c_str());
        a.c = fit.c;
        a.valid_f1 = valid.size() ? fit.counts.f1() : NAN;
        if (p.trained_on)
            std::snprintf(a.trained_on, sizeof a.trained_on, "%s", p.trained_on);
        else
            std::snprintf(a.trained_on, sizeof a.trained_on, "%zu training and %zu validation rooms from %s",
                          train.size(), valid.size(), train.size() ? train.scene(0).name.c_str() : "nothing");
        std::snprintf(a.trained_at, sizeof a.trained_at, "%s", now_utc().c_str());
        if (afm_model_add(model, &a) != AFM_OK)
            fail(AFM_EINVAL, "afm_train: %s", afm_error_detail());
        fill_eval(fit.counts, on_valid);
    });
}

int afm_evaluate(const afm_model_t *model, const afm_trainset_t *set, int nthreads, afm_eval_t *out) {
    return afm::guard([&] {
        if (!model || !set || !out)
            fail(AFM_EINVAL, "afm_evaluate: NULL argument");
        const Dataset &d = set->data;
        const int i = afm_model_find(model, d.skeleton().name);
        if (i < 0)
            fail(AFM_ENOTFOUND, "afm_evaluate: the model has no affordance %s", d.skeleton().name);
        afm_model_affordance_t a;
        afm_model_get(model, static_cast<size_t>(i), &a);
        const afm_pose_grid_t &g = set->grid;
        if (a.theta_steps != g.theta_steps || a.z_levels != g.z_levels)
            fail(AFM_EMISMATCH, "afm_evaluate: %s: the model's pose grid (%d headings, %d levels) is not the set's "
                                "(%d, %d)",
                 d.skeleton().name, a.theta_steps, a.z_levels, g.theta_steps, g.z_levels);
        LinearModel lm;
        lm.w.assign(a.weights, a.weights + a.layout.n_features);
        lm.b = a.bias;
        fill_eval(evaluate_linear(d.with_layout(a.layout), lm, a.threshold, kTolerance, nthreads), out);
    });
}

} // extern "C"
