// afmctl's commands and their options.
#ifndef AFMCTL_COMMANDS_H
#define AFMCTL_COMMANDS_H

#include <cstdint>
#include <string>
#include <vector>

namespace afmctl {

struct Options {
    std::string url;              // LCM provider ("" = default)
    std::string prefix = "AFM_";
    std::string frame = "map";
    double timeout = 10;          // seconds
    bool quiet = false;
    // synth-log
    std::string kind = "office";
    uint64_t seed = 7;
    int max_stops = 0;            // 0: every stop
    double period = 0.5;          // seconds between scans
    double size = 0;              // room side, metres (0: afm-synth's range)
    double voxel = 0.05;          // metres: each scan thinned to a point per voxel
    std::string out;
    // wait
    int64_t scans = 1;
    // plan, search
    double start[2] = {0, 0}, goal[2] = {0, 0};
    bool have_start = false, have_goal = false;
    std::string strategy = "auto";
    std::vector<std::string> affordances;
    double w = -1;
    std::string png;              // picture of the answer over the map
    int max_viewpoints = -1;
    // burst
    int count = 320;
    // load
    double seconds = 60;
    double rate = 20;              // requests per second
};

int synth_log(const Options &o);
int status(const Options &o);
int wait(const Options &o);
int plan(const Options &o);
int search(const Options &o);
int burst(const Options &o);
int load(const Options &o);

} // namespace afmctl

#endif
