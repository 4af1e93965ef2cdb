#include "floor_check.h"

#include "afm/afm.h"

#include <cmath>
#include <cstdio>
#include <memory>

namespace afmd {

FloorVerdict check_floor(const Scan &scan, double map_floor, const FloorCheckParams &p) {
    FloorVerdict v;
    if (p.max_tilt <= 0 || scan.xyz.size() < 9)
        return v;
    std::unique_ptr<afm_cloud_t, void (*)(afm_cloud_t *)> c(
        afm_cloud_create(scan.xyz.data(), nullptr, scan.xyz.size() / 3), afm_cloud_destroy);
    if (!c || afm_cloud_set_sensor_origin(c.get(), scan.origin) != AFM_OK)
        return v;
    afm_level_params_t lp;
    afm_level_params_default(&lp);
    lp.iterations = p.iterations;
    afm_level_t l;
    if (afm_level_estimate(c.get(), &lp, &l) != AFM_OK)
        return v; // no floor in view: nothing to compare
    v.seen = true;
    v.tilt = l.tilt;
    // The floor's height under the sensor, where the robot stands.
    v.floor_z = l.pivot[2] - (l.normal[0] * (scan.origin[0] - l.pivot[0]) + l.normal[1] * (scan.origin[1] - l.pivot[1])) /
                                 l.normal[2];
    char why[200];
    if (l.tilt > p.max_tilt) {
        std::snprintf(why, sizeof why,
                      "its floor is %.1f degrees off level (at most %.1f): is the sensor's pose in the map frame "
                      "right?",
                      l.tilt, p.max_tilt);
        v.disagrees = true;
        v.why = why;
    } else if (std::isfinite(map_floor) && std::fabs(v.floor_z - map_floor) > p.max_offset) {
        std::snprintf(why, sizeof why,
                      "its floor is at z = %.3f m, the map's at %.3f m (at most %.2f m apart): is the sensor's "
                      "height in the map frame right?",
                      v.floor_z, map_floor, p.max_offset);
        v.disagrees = true;
        v.why = why;
    }
    return v;
}

} // namespace afmd
