// Levelling's internals shared by level.cpp and up_axis.cpp.
#ifndef AFM_SCENE_LEVEL_IMPL_H
#define AFM_SCENE_LEVEL_IMPL_H

#include "afm/level.h"
#include "io/cloud_impl.h"

namespace afm {
namespace level {

// The parameters given, or the defaults for NULL; throws AFM_EINVAL naming
// one out of range.
afm_level_params_t checked(const afm_level_params_t *params);

// afm_level_estimate's work: throws AFM_ENOTFOUND when no floor is found.
void estimate(const afm_cloud &c, const afm_level_params_t &p, afm_level_t &out);

} // namespace level
} // namespace afm

#endif
