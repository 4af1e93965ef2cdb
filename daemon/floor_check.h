// Each scan's own floor against the map's (issue #23): a robot's scans come
// in the map frame through its TF, so a scan whose floor is tilted, or level
// at another height, says the sensor's pose is wrong — the map would stand
// skeletons on a floor that is not there. afmd counts such scans and logs
// why; it integrates them all the same (the pose may be right and the
// floor a ramp).
#ifndef AFMD_FLOOR_CHECK_H
#define AFMD_FLOOR_CHECK_H

#include "world.h"

#include <string>

namespace afmd {

struct FloorCheckParams {
    double max_tilt = 5;      // degrees off level a scan's floor may be; <= 0: no check
    double max_offset = 0.10; // metres between a level scan floor and the map's
    int iterations = 200;     // RANSAC candidates (afm_level_params_t): a few ms for 50 000 points
};

// What a scan's floor says. `disagrees` with `why` set when the scan sees a
// floor (afm_level_estimate finds one under its sensor) that is tilted more
// than max_tilt, or level but more than max_offset from map_floor (NaN: no
// map yet, not compared). A scan that sees no floor (a wall) agrees.
struct FloorVerdict {
    bool seen = false, disagrees = false;
    double tilt = 0, floor_z = 0; // degrees; the floor's height under the sensor, metres
    std::string why;
};

FloorVerdict check_floor(const Scan &scan, double map_floor, const FloorCheckParams &p);

} // namespace afmd

#endif
