// The C API for learning (afm/learn.h): training sets over the Dataset of
// learn/dataset.h (trainset_impl.h), and afm_train / afm_evaluate over the
// learners of fit.h. afm-train is a command line over this.
#include "afm/learn.h"

#include "common/internal.h"
#include "learn/fit.h"
#include "learn/ssvm.h"
#include "learn/trainset_impl.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>

using afm::fail;
using afm::format;
using namespace afm::learn;

namespace {

std::string now_utc() {
    char buf[32];
    std::time_t t = std::time(nullptr);
    std::tm tm;
    gmtime_r(&t, &tm);
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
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

const char *afm_trainset_room_name(const afm_trainset_t *set, size_t i) {
    return set && i < set->data.size() ? set->data.scene(i).name.c_str() : nullptr;
}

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
        const Fit fit = afm::learn::fit(*train_set, valid_set, p, true);
        const Dataset &train = train_set->data;
        const size_t n_valid = valid_set ? valid_set->data.size() : 0;
        LinearModel lm;
        fit.classifier->linear(&lm);
        afm_model_affordance_t a;
        std::memset(&a, 0, sizeof a);
        a.skeleton = train.skeleton();
        a.layout = fit.layout;
        a.theta_steps = train_set->grid.theta_steps;
        a.z_levels = train_set->grid.z_levels;
        a.weights = lm.w.data();
        a.bias = lm.b;
        a.threshold = fit.classifier->threshold;
        a.platt_a = fit.platt.a;
        a.platt_b = fit.platt.b;
        std::snprintf(a.learner, sizeof a.learner, "%s", p.learner);
        a.c = fit.report.c;
        a.valid_f1 = n_valid ? fit.counts.f1() : NAN;
        if (p.trained_on)
            std::snprintf(a.trained_on, sizeof a.trained_on, "%s", p.trained_on);
        else
            std::snprintf(a.trained_on, sizeof a.trained_on, "%zu training and %zu validation rooms from %s",
                          train.size(), n_valid, train.size() ? train.scene(0).name.c_str() : "nothing");
        std::snprintf(a.trained_at, sizeof a.trained_at, "%s", now_utc().c_str());
        if (afm_model_add(model, &a) != AFM_OK)
            fail(AFM_EINVAL, "afm_train: %s", afm_error_detail());
        if (on_valid)
            *on_valid = to_eval(fit.counts);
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
        *out = to_eval(evaluate_linear(d.with_layout(a.layout), lm, a.threshold, kTolerance, nthreads));
    });
}

} // extern "C"
