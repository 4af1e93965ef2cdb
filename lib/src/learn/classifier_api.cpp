// Any learner as a classifier, for experiments (afm/learn.h): what fit.h
// trained, kept with the features it was trained on.
#include "afm/learn.h"

#include "common/internal.h"
#include "learn/fit.h"
#include "learn/trainset_impl.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

using afm::fail;
using namespace afm::learn;

struct afm_classifier {
    std::unique_ptr<Classifier> c;
    std::string learner;
    afm_feature_layout_t layout{};
    std::string affordance; // and the pose grid it was trained on
    afm_pose_grid_t grid{};
};

namespace {

// The set's rooms with the classifier's features; the set's own data when
// those are its features already (no new iterators).
const Dataset &with_features(const afm_classifier &c, const afm_trainset &set, std::unique_ptr<Dataset> &keep,
                             const char *fn) {
    if (c.affordance != set.data.skeleton().name || set.grid.theta_steps != c.grid.theta_steps ||
        set.grid.z_levels != c.grid.z_levels)
        fail(AFM_EMISMATCH, "%s: the classifier is of %s on %d headings and %d levels, the set of %s on %d and %d", fn,
             c.affordance.c_str(), c.grid.theta_steps, c.grid.z_levels, set.data.skeleton().name, set.grid.theta_steps,
             set.grid.z_levels);
    if (std::memcmp(&set.data.layout(), &c.layout, sizeof c.layout) == 0)
        return set.data;
    keep = std::make_unique<Dataset>(set.data.with_layout(c.layout));
    return *keep;
}

} // namespace

extern "C" {

int afm_classifier_train(const afm_trainset_t *train, const afm_trainset_t *valid, const afm_train_params_t *params,
                         afm_classifier_t **out, afm_train_report_t *report) {
    return afm::guard([&] {
        if (!train || !out)
            fail(AFM_EINVAL, "afm_classifier_train: NULL argument");
        afm_train_params_t p;
        afm_train_params_default(&p);
        if (params)
            p = *params;
        Fit f = fit(*train, valid, p, false);
        auto c = std::make_unique<afm_classifier>();
        c->c = std::move(f.classifier);
        c->learner = p.learner;
        c->layout = f.layout;
        c->affordance = train->data.skeleton().name;
        c->grid = train->grid;
        if (report)
            *report = f.report;
        *out = c.release();
    });
}

void afm_classifier_destroy(afm_classifier_t *c) { delete c; }

const char *afm_classifier_learner(const afm_classifier_t *c) { return c ? c->learner.c_str() : nullptr; }

float afm_classifier_threshold(const afm_classifier_t *c) { return c ? c->c->threshold : NAN; }

int afm_classifier_evaluate(const afm_classifier_t *c, const afm_trainset_t *set, int nthreads, afm_eval_t *out) {
    return afm::guard([&] {
        if (!c || !set || !out)
            fail(AFM_EINVAL, "afm_classifier_evaluate: NULL argument");
        std::unique_ptr<Dataset> keep;
        const Dataset &d = with_features(*c, *set, keep, "afm_classifier_evaluate");
        *out = to_eval(test(*c->c, d, nthreads));
    });
}

int afm_classifier_set_threshold(afm_classifier_t *c, float threshold) {
    return afm::guard([&] {
        if (!c || !std::isfinite(threshold))
            fail(AFM_EINVAL, "afm_classifier_set_threshold: NULL classifier or a threshold not finite");
        c->c->threshold = threshold;
    });
}

} // extern "C"
