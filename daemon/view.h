// What afmd's request thread reads: an immutable picture of the map taken
// by the worker after each change (likelihood grids, skeleton maps, the
// inflated obstacle grid), shared by pointer, so requests never wait for a
// scan and never see a map half updated.
#ifndef AFMD_VIEW_H
#define AFMD_VIEW_H

#include "afm/grid.h"
#include "afm/map.h"
#include "afm/scene.h"

#include <memory>
#include <string>
#include <vector>

namespace afmd {

// A grid that owns its cells.
struct OwnedGrid {
    afm_grid_t g{};
    OwnedGrid() = default;
    OwnedGrid(const OwnedGrid &) = delete;
    OwnedGrid &operator=(const OwnedGrid &) = delete;
    ~OwnedGrid() { afm_grid_free(&g); }
};

struct View {
    int64_t utime = 0;                  // of the scan that made it
    std::vector<std::string> names;     // affordances, in the model's order
    std::vector<std::unique_ptr<OwnedGrid>> likelihood; // per affordance, the map's geometry
    std::vector<std::vector<afm_map_skeleton_t>> skeletons;
    OwnedGrid raw_obstacles;            // afm_plan_occupancy of the scene, defaults: 1 blocked, 0 free
    OwnedGrid obstacles;                // raw_obstacles inflated by the robot's radius
    double robot_radius = 0;
    double band_min = 0, band_max = 0;  // the robot's height band of raw_obstacles, metres above the floor

    // Index of an affordance, or -1.
    int find(const std::string &name) const {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == name)
                return static_cast<int>(i);
        return -1;
    }
};

// Takes the picture. Throws std::runtime_error.
std::shared_ptr<const View> make_view(const afm_map_t *map, const afm_scene_t *scene, double robot_radius,
                                      int64_t utime);

} // namespace afmd

#endif
