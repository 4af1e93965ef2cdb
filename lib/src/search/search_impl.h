// Internal helpers shared by the object-search evaluation files. Never
// installed.
#ifndef AFM_SRC_SEARCH_SEARCH_IMPL_H
#define AFM_SRC_SEARCH_SEARCH_IMPL_H

#include "afm/search_eval.h"

namespace afm {
namespace search {

// Throws Error(AFM_EINVAL) naming the first camera parameter out of range.
void check_camera(const afm_camera_params_t &c);

} // namespace search
} // namespace afm

#endif
