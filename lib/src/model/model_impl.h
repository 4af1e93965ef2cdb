// The model's internal representation.
#ifndef AFM_SRC_MODEL_MODEL_IMPL_H
#define AFM_SRC_MODEL_MODEL_IMPL_H

#include "afm/model.h"

#include <vector>

struct afm_model {
    struct Entry {
        afm_model_affordance_t a; // a.weights points into w
        std::vector<float> w;
    };
    std::vector<Entry> entries;
};

namespace afm {
namespace model {

// Throws Error(AFM_EINVAL or AFM_EMISMATCH) naming the first bad field.
void check_affordance(const afm_model_affordance_t &a);

} // namespace model
} // namespace afm

#endif
