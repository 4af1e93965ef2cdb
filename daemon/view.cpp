// make_view (view.h).
#include "view.h"

#include "afm/plan.h"

#include <cstring>
#include <stdexcept>

namespace afmd {

namespace {

void copy_grid(const afm_grid_t &src, afm_grid_t &dst) {
    if (afm_grid_create(&dst, src.nx, src.ny, src.resolution, src.origin_x, src.origin_y, 0.0f) != AFM_OK)
        throw std::runtime_error(std::string("view: ") + afm_error_detail());
    std::memcpy(dst.cells, src.cells, static_cast<size_t>(src.nx) * src.ny * sizeof(float));
}

} // namespace

std::shared_ptr<const View> make_view(const afm_map_t *map, const afm_scene_t *scene, double robot_radius,
                                      int64_t utime) {
    auto v = std::make_shared<View>();
    v->utime = utime;
    v->robot_radius = robot_radius;
    for (size_t a = 0; a < afm_map_count(map); ++a) {
        v->names.push_back(afm_map_name(map, a));
        afm_grid_t g;
        afm_map_layer(map, a, AFM_MAP_LIKELIHOOD, &g);
        v->likelihood.push_back(std::make_unique<OwnedGrid>());
        copy_grid(g, v->likelihood.back()->g);
        const afm_map_skeleton_t *s;
        size_t n;
        afm_map_skeletons(map, a, &s, &n);
        v->skeletons.emplace_back(s, s + n);
    }
    afm_plan_occupancy_params_t op;
    afm_plan_occupancy_params_default(&op);
    v->band_min = op.z_min;
    v->band_max = op.z_max;
    if (afm_plan_occupancy(scene, &op, &v->raw_obstacles.g) != AFM_OK ||
        afm_plan_inflate(&v->raw_obstacles.g, robot_radius, &v->obstacles.g) != AFM_OK)
        throw std::runtime_error(std::string("view: obstacles: ") + afm_error_detail());
    return v;
}

} // namespace afmd
