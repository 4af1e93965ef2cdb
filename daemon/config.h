// afmd's configuration: command-line flags, and an optional file of the
// same settings (`name = value` per line, # comments), flags winning.
#ifndef AFMD_CONFIG_H
#define AFMD_CONFIG_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace afmd {

struct Config {
    std::string model;                  // model file (required)
    std::string lcm_url;                // "" = LCM's default, udpm://239.255.76.67:7667?ttl=0
    int recv_buf_size = 8 << 20;        // bytes; the kernel's default loses scans near 1 MB
    int lcm_queue = 64;                 // scans LCM holds before it drops (requests: request_lcm_queue_capacity)
    std::string channel_prefix = "AFM_";
    std::string frame = "map";          // the one frame scans and requests must be in
    std::string state_dir;              // where snapshots live ("" = no persistence)
    double snapshot_period = 30;        // seconds between snapshots of a changed map
    double publish_period = 5;          // seconds: grids are republished at least this often
    int scan_queue = 4;                 // scans waiting for the worker (oldest dropped)
    int request_queue = 32;             // requests waiting (beyond: STATUS_BUSY)
    int64_t max_scan_points = 2000000;  // a scan with more is rejected
    double max_range = 8.0;             // metres from the sensor; farther points are dropped
    double max_extent = 50.0;           // metres: sensors farther from the origin are refused
    double octree_resolution = 0.05;    // metres
    double occupancy_hysteresis = 2.0;  // log-odds (world.h)
    int surface_margin = 1;             // voxels (world.h)
    double margin_miss_scale = 0.0;     // share of a miss in the margin (world.h)
    double robot_radius = 0.3;          // metres, obstacle inflation for planning
    std::string social_cost = "proxemic"; // or "affordance" (eq. 7.1 on the likelihood grids)
    double bounds_quantum = 1.0;        // metres: the map's box grows in blocks this big
    double floor_z = NAN;               // metres; NaN: estimated from the scans
    double floor_check = 5;             // degrees: scans whose floor is more off level are counted, logged (0: off)
    int threads = 0;                    // inference threads (0: every core)
    bool dds = false;                   // publish grids to ROS 2 over Cyclone DDS
    int dds_domain = 0;
    std::string write_map;              // write the map here (afm-map's files) on every change and at exit
    bool quiet = false;
};

// Usage text for --help.
extern const char kUsage[];

// Fills c from argv (and the file named by --config, read first). Returns
// 0 to run, 1 when --help was asked (usage printed), 2 on a bad option or
// file (message in err).
int parse_config(int argc, char **argv, Config &c, std::string &err);

// Messages LCM holds per request channel (plans, searches, detections):
// max(lcm_queue, 32 × request_queue, 1024). Requests are ~100 bytes, so a
// burst of tens of times the request queue waits to be answered (most
// STATUS_BUSY) instead of vanishing in LCM.
inline int request_lcm_queue_capacity(const Config &c) {
    return std::max({c.lcm_queue, 32 * c.request_queue, 1024});
}

} // namespace afmd

#endif
