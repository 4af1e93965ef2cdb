// Grid helpers shared by the planning code: validation, geometry
// comparison, allocation on another grid's geometry.
#include "plan/planner_impl.h"

#include "common/internal.h"

#include <cstring>

namespace afm {
namespace plan {

void check_grid(const afm_grid_t *g, const char *what) {
    if (!g)
        fail(AFM_EINVAL, "%s grid is NULL", what);
    if (afm_grid_check(g) != AFM_OK)
        fail(AFM_EINVAL, "%s grid: %s", what, afm_error_detail());
}

bool same_geometry(const afm_grid_t &a, const afm_grid_t &b) {
    return a.nx == b.nx && a.ny == b.ny && a.resolution == b.resolution && a.origin_x == b.origin_x &&
           a.origin_y == b.origin_y;
}

void create_like(const afm_grid_t &g, float value, afm_grid_t *out) {
    int rc = afm_grid_create(out, g.nx, g.ny, g.resolution, g.origin_x, g.origin_y, value);
    if (rc == AFM_ENOMEM)
        throw std::bad_alloc();
    if (rc != AFM_OK)
        fail(rc, "%s", afm_error_detail());
}

} // namespace plan
} // namespace afm
