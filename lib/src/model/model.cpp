// Models: a set of per-affordance linear classifiers (afm/model.h).
#include "model/model_impl.h"

#include "common/internal.h"

#include <cmath>
#include <cstring>

using afm::fail;

namespace afm {
namespace model {

void check_affordance(const afm_model_affordance_t &a) {
    if (std::memchr(a.skeleton.name, '\0', sizeof a.skeleton.name) == nullptr || a.skeleton.name[0] == '\0')
        fail(AFM_EINVAL, "model: affordance name is empty or not terminated");
    const char *name = a.skeleton.name;
    if (afm_feature_layout_check(&a.layout) != AFM_OK)
        fail(AFM_EMISMATCH, "model: %s: %s", name, afm_error_detail());
    if (a.theta_steps < 1 || a.theta_steps > 3600 || a.z_levels < 0 || a.z_levels > 50)
        fail(AFM_EINVAL, "model: %s: pose grid (%d headings, %d z levels) out of range", name, a.theta_steps,
             a.z_levels);
    if (!a.weights)
        fail(AFM_EINVAL, "model: %s: no weights", name);
    for (int i = 0; i < a.layout.n_features; ++i)
        if (!std::isfinite(a.weights[i]))
            fail(AFM_EINVAL, "model: %s: weight %d is not finite", name, i);
    if (!std::isfinite(a.bias) || !std::isfinite(a.threshold) || !std::isfinite(a.platt_a) ||
        !std::isfinite(a.platt_b) || !std::isfinite(a.c) || !std::isfinite(a.skeleton.torso_height))
        fail(AFM_EINVAL, "model: %s: bias, threshold, calibration, C and torso height must be finite", name);
    for (int j = 0; j < AFM_JOINT_COUNT; ++j)
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(a.skeleton.joints[j][k]))
                fail(AFM_EINVAL, "model: %s: joint %d is not finite", name, j);
    const char *texts[] = {a.learner, a.trained_on, a.trained_at};
    const size_t caps[] = {sizeof a.learner, sizeof a.trained_on, sizeof a.trained_at};
    for (int t = 0; t < 3; ++t)
        if (std::memchr(texts[t], '\0', caps[t]) == nullptr)
            fail(AFM_EINVAL, "model: %s: a text field is not terminated", name);
}

} // namespace model
} // namespace afm

extern "C" {

afm_model_t *afm_model_create(void) {
    return afm::guard_ptr<afm_model_t>([] { return new afm_model(); });
}

void afm_model_destroy(afm_model_t *model) { delete model; }

int afm_model_add(afm_model_t *model, const afm_model_affordance_t *a) {
    return afm::guard([&] {
        if (!model || !a)
            fail(AFM_EINVAL, "afm_model_add: NULL argument");
        afm::model::check_affordance(*a);
        afm_model::Entry e;
        e.a = *a;
        e.w.assign(a->weights, a->weights + a->layout.n_features);
        e.a.weights = nullptr;
        bool replaced = false;
        for (afm_model::Entry &old : model->entries)
            if (std::strcmp(old.a.skeleton.name, a->skeleton.name) == 0) {
                old = std::move(e);
                replaced = true;
                break;
            }
        if (!replaced)
            model->entries.push_back(std::move(e));
        for (afm_model::Entry &x : model->entries)
            x.a.weights = x.w.data();
    });
}

size_t afm_model_count(const afm_model_t *model) { return model ? model->entries.size() : 0; }

int afm_model_get(const afm_model_t *model, size_t i, afm_model_affordance_t *out) {
    if (!model || !out || i >= model->entries.size())
        return AFM_EINVAL;
    *out = model->entries[i].a;
    return AFM_OK;
}

int afm_model_find(const afm_model_t *model, const char *name) {
    if (!model || !name)
        return AFM_EINVAL;
    for (size_t i = 0; i < model->entries.size(); ++i)
        if (std::strcmp(model->entries[i].a.skeleton.name, name) == 0)
            return static_cast<int>(i);
    return AFM_ENOTFOUND;
}

double afm_model_probability(const afm_model_affordance_t *a, double score) {
    if (!a)
        return NAN;
    // Written so that neither branch overflows exp().
    const double t = a->platt_a * score + a->platt_b;
    return t >= 0 ? std::exp(-t) / (1.0 + std::exp(-t)) : 1.0 / (1.0 + std::exp(t));
}

} // extern "C"
