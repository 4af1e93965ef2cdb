// Deterministic synthetic rooms for benchmarks: sampled planes and boxes, so
// that a benchmark measures afm, not a generator.
#ifndef AFM_BENCH_ROOMS_H
#define AFM_BENCH_ROOMS_H

#include "afm/cloud.h"
#include "afm/scene.h"

#include <vector>

namespace afm_bench {

// An office of w × d metres (w, d >= 4): floor, four walls 2.6 m high, rows
// of desks with chair seats in front, cabinets along the far wall. Points
// every 2 cm.
std::vector<float> office_points(double w, double d);

// Appends the points of a box's top and four sides, every 2 cm.
void box_points(std::vector<float> &xyz, double x0, double y0, double z0, double x1, double y1, double z1);

// The cloud and scene of office_points(w, d) and the extra points, built
// once and kept.
struct Room {
    afm_cloud_t *cloud = nullptr;
    afm_scene_t *scene = nullptr;
    Room(double w, double d, const std::vector<float> &extra = {});
    ~Room();
    Room(const Room &) = delete;
    Room &operator=(const Room &) = delete;
};

} // namespace afm_bench

#endif
