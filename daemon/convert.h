// Between afm's library types and afm's LCM messages: the daemon is the
// adapter (STYLE.md: the core library knows nothing of LCM). Every function
// here is pure, so the handlers can be tested and fuzzed without a bus.
#ifndef AFMD_CONVERT_H
#define AFMD_CONVERT_H

#include "world.h"

#include "afm/map.h"

#include <lcmtypes/afm/affordance_grid_t.hpp>
#include <lcmtypes/afm/obstacle_grid_t.hpp>
#include <lcmtypes/afm/scan_t.hpp>
#include <lcmtypes/afm/skeleton_map_t.hpp>

#include <string>

namespace afmd {

struct ScanLimits {
    std::string frame = "map";
    int64_t max_points = 2000000;
    double max_range = 8.0;    // metres from the sensor; a scan's own max_range may only lower it
    double max_extent = 50.0;  // metres: the sensor must be within this of the map frame's origin
};

// A decoded scan_t checked for use: the frame is the map's, at least one
// point, no more than max_points, x/y/z of equal length, every coordinate
// and the sensor's position finite, the orientation finite (the points are
// already in the map frame; the orientation is informative), the sensor
// within max_extent of the origin. Points that are not finite, or farther
// from the sensor than the range (the scan's max_range when it is > 0 and
// smaller, else lim.max_range), are counted in *bad_points and skipped —
// a far point would otherwise grow the map without bound, and OctoMap's keys
// wrap beyond ±1638 m at 5 cm; a scan whose every point is bad is refused.
// out.max_range is the range used. Returns "" and fills out, or the reason.
std::string scan_from_message(const afm::scan_t &m, const ScanLimits &lim, Scan &out, int64_t *bad_points);

// The affordance grid message of affordance a of map (likelihood scaled by
// LIKELIHOOD_SCALE and rounded; best heading in mrad).
afm::affordance_grid_t grid_message(const afm_map_t *map, size_t a, int64_t utime, const std::string &frame);

// The obstacle grid message of an obstacle grid (cells >= 0.5 blocked) made
// with the height band [band_min, band_max] above the floor.
afm::obstacle_grid_t obstacle_message(const afm_grid_t &obstacles, double band_min, double band_max, int64_t utime,
                                      const std::string &frame);

// Every affordance's skeleton map in one message.
afm::skeleton_map_t skeleton_message(const afm_map_t *map, int64_t utime, const std::string &frame);

// The channel of affordance name's grid: prefix + "GRID_" + the name in
// capitals with '-' as '_' ("sitting-working" → AFM_GRID_SITTING_WORKING).
std::string grid_channel(const std::string &prefix, const std::string &name);

} // namespace afmd

#endif
