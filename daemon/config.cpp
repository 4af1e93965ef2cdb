// afmd's flags and configuration file (config.h).
#include "config.h"

#include <getopt.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace afmd {

const char kUsage[] =
    "usage: afmd --model MODEL [options]\n"
    "\n"
    "The afm daemon: integrates scans that arrive on LCM into an OctoMap,\n"
    "keeps the affordance map of the scene up to date where it changed,\n"
    "publishes affordance grids and the skeleton map, answers path-planning\n"
    "and object-search requests, takes human detections into account\n"
    "(thesis Alg. 3), and publishes its status once a second. Channels and\n"
    "messages: lcmtypes/README.md. Stops cleanly on SIGINT or SIGTERM.\n"
    "\n"
    "options (each also a setting of the --config file, without the dashes):\n"
    "  -m, --model FILE           the affordance model (required)\n"
    "  -c, --config FILE          read settings from FILE first: one\n"
    "                             'name = value' per line, '#' starts a comment\n"
    "      --lcm-url URL          LCM provider (default: LCM's, udpm://239.255.76.67:7667?ttl=0)\n"
    "      --recv-buf-size BYTES  socket receive buffer added to udpm URLs\n"
    "                             (default 8388608: the kernel's loses scans near 1 MB)\n"
    "      --lcm-queue N          scans LCM holds before it drops (default 64); request\n"
    "                             channels hold max(N, 32 x --request-queue, 1024)\n"
    "      --channel-prefix P     prefix of every channel (default AFM_)\n"
    "      --frame NAME           the map frame scans and requests must use (default map)\n"
    "      --state-dir DIR        keep snapshots of the map here and restore the\n"
    "                             last one on start (default: no persistence)\n"
    "      --snapshot-period S    seconds between snapshots of a changed map (default 30)\n"
    "      --publish-period S     republish grids at least this often (default 5)\n"
    "      --scan-queue N         scans waiting for the worker; the oldest is dropped\n"
    "                             beyond (default 4)\n"
    "      --request-queue N      requests waiting; beyond, STATUS_BUSY (default 32)\n"
    "      --max-scan-points N    reject larger scans (default 2000000)\n"
    "      --max-range M          points farther from the sensor are dropped (counted);\n"
    "                             a scan's own max_range may only lower it (default 8)\n"
    "      --max-extent M         refuse scans whose sensor is farther than M metres\n"
    "                             from the map's origin (default 50)\n"
    "      --octree-resolution M  OctoMap voxel edge (default 0.05)\n"
    "      --occupancy-hysteresis L  log-odds a voxel is pushed past the occupancy\n"
    "                             threshold when a scan takes it across, so that voxels\n"
    "                             at the edge of what the views see stop flickering\n"
    "                             (default 2; 0: OctoMap's own rule)\n"
    "      --surface-margin N     a ray crossing a voxel within N voxels of one of its\n"
    "                             scan's hits gives it only --margin-miss-scale of a\n"
    "                             miss, so rays grazing a surface do not erase it\n"
    "                             (default 1; 0: OctoMap's own sensor model)\n"
    "      --margin-miss-scale S  the share of a miss such a voxel gets, in [0, 1]\n"
    "                             (default 0: what an object taken off a surface\n"
    "                             leaves within N voxels of it stays; 0.25 erases it\n"
    "                             in a few visits, but a robot that stands still\n"
    "                             then erodes what it sees at a grazing angle, as\n"
    "                             OctoMap's model does at 1; docs/benchmarks.md)\n"
    "      --robot-radius M       obstacle inflation for planning (default 0.3)\n"
    "      --social-cost KIND     planning's social cost: proxemic (an oriented Gaussian\n"
    "                             round each predicted person; default, it keeps\n"
    "                             robots farther from people, docs/planning.md) or\n"
    "                             affordance (eq. 7.1 on the likelihood grids)\n"
    "      --bounds-quantum M     grow the map's box in blocks of M metres, so that a\n"
    "                             growing map is updated in place (default 1)\n"
    "      --floor Z              the floor's height, metres (default: estimated)\n"
    "      --floor-check DEG      count and log scans whose floor is more than DEG off\n"
    "                             level, or level 0.1 m from the map's: a wrong sensor\n"
    "                             pose (default 5; 0: no check)\n"
    "      --write-map DIR        write the map as afm-map does (skeletons.json,\n"
    "                             <affordance>.grid, ...) after each change and at exit\n"
    "  -j, --threads N            inference threads (default 0: every core)\n"
    "      --dds                  also publish the grids as nav_msgs/OccupancyGrid on\n"
    "                             rt/afm/<affordance> over Cyclone DDS (ROS 2)\n"
    "      --dds-domain N         DDS domain (default 0)\n"
    "  -q, --quiet                log only warnings and errors\n"
    "\n"
    "A file:// LCM URL replays a log deterministically: scans wait for the\n"
    "worker instead of being dropped, and afmd stops (after a snapshot) when\n"
    "the log ends. Give speed=0 in the URL to read it as fast as possible.\n"
    "  -h, --help                 show this help\n"
    "\n"
    "exit status: 0 after a clean stop, 1 when start-up fails, 2 on bad usage.\n";

namespace {

struct Option {
    const char *name;
    bool takes_value;
};

const Option kOptions[] = {
    {"model", true}, {"config", true}, {"lcm-url", true}, {"recv-buf-size", true}, {"lcm-queue", true},
    {"channel-prefix", true}, {"frame", true}, {"state-dir", true}, {"snapshot-period", true},
    {"publish-period", true}, {"scan-queue", true}, {"request-queue", true}, {"max-scan-points", true},
    {"max-range", true}, {"max-extent", true}, {"octree-resolution", true},
    {"occupancy-hysteresis", true}, {"surface-margin", true}, {"margin-miss-scale", true},
    {"robot-radius", true}, {"bounds-quantum", true}, {"social-cost", true}, {"floor", true}, {"floor-check", true},
    {"threads", true}, {"write-map", true}, {"dds", false}, {"dds-domain", true}, {"quiet", false},
    {"help", false}};

bool number(const std::string &s, double lo, double hi, double &out) {
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end || errno || !std::isfinite(v) || v < lo || v > hi)
        return false;
    out = v;
    return true;
}

// Applies one setting; false with err set when the value is bad.
bool apply(Config &c, const std::string &name, const std::string &value, std::string &err) {
    double v = 0;
    const auto range = [](double lo, double hi) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "[%g, %g]", lo, hi);
        return std::string(buf);
    };
    auto num = [&](double lo, double hi) {
        if (number(value, lo, hi, v))
            return true;
        err = name + " needs a number in " + range(lo, hi) + ", got '" + value + "'";
        return false;
    };
    // Counts, sizes and ids: 2.5 is refused, not cut to 2.
    auto whole = [&](double lo, double hi) {
        if (number(value, lo, hi, v) && v == std::floor(v))
            return true;
        err = name + " needs a whole number in " + range(lo, hi) + ", got '" + value + "'";
        return false;
    };
    auto flag = [&](bool &b) {
        if (value == "" || value == "1" || value == "true" || value == "yes")
            b = true;
        else if (value == "0" || value == "false" || value == "no")
            b = false;
        else {
            err = name + " is on or off (true/false), got '" + value + "'";
            return false;
        }
        return true;
    };
    if (name == "model") c.model = value;
    else if (name == "lcm-url") c.lcm_url = value;
    else if (name == "channel-prefix") c.channel_prefix = value;
    else if (name == "frame") c.frame = value;
    else if (name == "state-dir") c.state_dir = value;
    else if (name == "write-map") c.write_map = value;
    else if (name == "recv-buf-size") { if (!whole(0, 1 << 30)) return false; c.recv_buf_size = static_cast<int>(v); }
    else if (name == "lcm-queue") { if (!whole(1, 100000)) return false; c.lcm_queue = static_cast<int>(v); }
    else if (name == "snapshot-period") { if (!num(0.1, 1e6)) return false; c.snapshot_period = v; }
    else if (name == "publish-period") { if (!num(0.1, 1e6)) return false; c.publish_period = v; }
    else if (name == "scan-queue") { if (!whole(1, 10000)) return false; c.scan_queue = static_cast<int>(v); }
    else if (name == "request-queue") { if (!whole(1, 100000)) return false; c.request_queue = static_cast<int>(v); }
    else if (name == "max-scan-points") { if (!whole(1, 1e9)) return false; c.max_scan_points = static_cast<int64_t>(v); }
    else if (name == "max-range") { if (!num(0.1, 1000)) return false; c.max_range = v; }
    else if (name == "max-extent") { if (!num(1, 1500)) return false; c.max_extent = v; }
    else if (name == "octree-resolution") { if (!num(0.01, 0.5)) return false; c.octree_resolution = v; }
    else if (name == "occupancy-hysteresis") { if (!num(0, 10)) return false; c.occupancy_hysteresis = v; }
    else if (name == "surface-margin") { if (!whole(0, 8)) return false; c.surface_margin = static_cast<int>(v); }
    else if (name == "margin-miss-scale") { if (!num(0, 1)) return false; c.margin_miss_scale = v; }
    else if (name == "robot-radius") { if (!num(0, 5)) return false; c.robot_radius = v; }
    else if (name == "social-cost") {
        if (value != "proxemic" && value != "affordance") {
            err = "social-cost is proxemic or affordance, got '" + value + "'";
            return false;
        }
        c.social_cost = value;
    }
    else if (name == "bounds-quantum") { if (!num(0, 100)) return false; c.bounds_quantum = v; }
    else if (name == "floor") { if (!num(-1e4, 1e4)) return false; c.floor_z = v; }
    else if (name == "floor-check") { if (!num(0, 45)) return false; c.floor_check = v; }
    else if (name == "threads") { if (!whole(0, 256)) return false; c.threads = static_cast<int>(v); }
    else if (name == "dds-domain") { if (!whole(0, 232)) return false; c.dds_domain = static_cast<int>(v); }
    else if (name == "dds") return flag(c.dds);
    else if (name == "quiet") return flag(c.quiet);
    else {
        err = "unknown setting '" + name + "'";
        return false;
    }
    if (c.model.empty() && name == "model") {
        err = "model needs a file name";
        return false;
    }
    return true;
}

std::string trim(const std::string &s) {
    const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

bool read_file(Config &c, const std::string &path, std::string &err) {
    std::ifstream in(path);
    if (!in) {
        err = path + ": cannot open the configuration file";
        return false;
    }
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        const size_t hash = line.find('#');
        if (hash != std::string::npos)
            line.resize(hash);
        line = trim(line);
        if (line.empty())
            continue;
        const size_t eq = line.find('=');
        const std::string name = trim(line.substr(0, eq)), value = eq == std::string::npos ? "" : trim(line.substr(eq + 1));
        if (name == "config" || name == "help") {
            err = path + ":" + std::to_string(n) + ": '" + name + "' is a command-line option only";
            return false;
        }
        if (!apply(c, name, value, err)) {
            err = path + ":" + std::to_string(n) + ": " + err;
            return false;
        }
    }
    return true;
}

} // namespace

int parse_config(int argc, char **argv, Config &c, std::string &err) {
    std::vector<option> opts;
    for (const Option &o : kOptions)
        opts.push_back({o.name, o.takes_value ? required_argument : no_argument, nullptr, 0});
    opts.push_back({nullptr, 0, nullptr, 0});
    // First pass: --config and --help; the file's settings come first so
    // that flags override them.
    std::vector<std::pair<std::string, std::string>> flags;
    optind = 1;
    opterr = 0;
    int ch, index = 0;
    while ((ch = getopt_long(argc, argv, ":m:c:j:qh", opts.data(), &index)) != -1) {
        std::string name;
        switch (ch) {
        case 0: name = opts[static_cast<size_t>(index)].name; break;
        case 'm': name = "model"; break;
        case 'c': name = "config"; break;
        case 'j': name = "threads"; break;
        case 'q': name = "quiet"; break;
        case 'h': name = "help"; break;
        case ':': err = std::string("option ") + argv[optind - 1] + " needs a value"; return 2;
        default: err = std::string("unknown option ") + argv[optind - 1]; return 2;
        }
        flags.emplace_back(name, optarg ? optarg : "");
    }
    if (optind < argc) {
        err = std::string("unexpected argument '") + argv[optind] + "'";
        return 2;
    }
    for (const auto &[name, value] : flags)
        if (name == "help")
            return 1;
    for (const auto &[name, value] : flags)
        if (name == "config" && !read_file(c, value, err))
            return 2;
    for (const auto &[name, value] : flags)
        if (name != "config" && !apply(c, name, value, err))
            return 2;
    if (c.model.empty()) {
        err = "--model is required";
        return 2;
    }
    return 0;
}

} // namespace afmd
