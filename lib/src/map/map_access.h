// What the modules above map/ (render/'s pictures of a map) may read of a
// map beyond the public afm_map_* functions, without its representation
// (map/map_impl.h stays map/'s own): the grid it was inferred on and each
// affordance's decision threshold.
#ifndef AFM_SRC_MAP_MAP_ACCESS_H
#define AFM_SRC_MAP_MAP_ACCESS_H

#include "afm/map.h"
#include "afm/scene.h"

#include <cstddef>

namespace afm {
namespace map {

// The geometry of the scene the map was built on.
const afm_scene_info_t &scene_info(const afm_map_t &m);

// The threshold of affordance a's model (a < afm_map_count(&m)).
double threshold(const afm_map_t &m, size_t a);

} // namespace map
} // namespace afm

#endif
