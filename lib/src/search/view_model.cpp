// The view model of object search (thesis eq. 6.1): defaults for computer
// monitors seen from a sitting-working skeleton, and lookup by object name.
// afm/search.h says where the numbers come from.
#include "afm/search.h"

#include "common/internal.h"

#include <cstring>

extern "C" void afm_search_params_default(afm_search_params_t *p) {
    if (!p)
        return;
    p->mu[0] = -0.9; // behind the seated worker's torso ...
    p->mu[1] = 0.0;
    p->mu[2] = 0.0;  // ... facing the desk as they do
    const double sx = 0.25, sy = 0.30, st = 0.30;
    for (double &c : p->cov)
        c = 0.0;
    p->cov[0] = sx * sx;
    p->cov[4] = sy * sy;
    p->cov[8] = st * st;
    p->n_theta = 72;
    p->cutoff = 4.0;
    p->min_probability = 0.0;
}

extern "C" int afm_search_params_for_object(const char *object, afm_search_params_t *p) {
    return afm::guard([&] {
        if (!object || !p)
            afm::fail(AFM_EINVAL, "afm_search_params_for_object: NULL argument");
        if (std::strcmp(object, "monitor") != 0)
            afm::fail(AFM_ENOTFOUND, "object search: no view model for '%s' (known: monitor)", object);
        afm_search_params_default(p);
    });
}
