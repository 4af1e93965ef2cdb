// afm-dds-writer: publishes known affordance grids through afmd's
// DdsPublisher (daemon/dds.h) and stays in the domain until SIGTERM, so
// that afm-dds-reader, started afterwards, can prove that a late subscriber
// gets the last grid of each topic (tests/cli/test_afmd_dds.sh).
//
// What it publishes, in this order:
//   sitting-working   a 2 x 2 grid (utime 1700000000000000), then a 5 x 3
//                     grid that replaces it (KEEP_LAST(1)): every rounding
//                     and clamping case of the cells
//   standing-working  1 x 1, frame "odom", a negative utime
//   sitting-relaxing  500 x 400 cells: a map-sized sample that DDSI must
//                     fragment
// For each topic it prints "expect TOPIC fnv1a 0x...", the FNV-1a of the
// cells computed here with std::lround (an oracle independent of dds.cpp),
// and then "published".
#include "dds.h"

#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;

void on_signal(int) { g_stop = 1; }

void usage(FILE *f) {
    std::fprintf(f,
                 "usage: afm-dds-writer [options]\n"
                 "\n"
                 "Publishes test grids with afmd's DdsPublisher, prints \"published\", and stays\n"
                 "until SIGINT/SIGTERM or --hold-ms. Cyclone's configuration comes from\n"
                 "CYCLONEDDS_URI.\n"
                 "\n"
                 "options:\n"
                 "  --domain N     DDS domain, 0-232 (default 0)\n"
                 "  --hold-ms N    leave after N ms at the latest (default 60000)\n"
                 "  -h, --help     this text\n"
                 "\n"
                 "Exit status: 0 published and left cleanly; 1 a check failed; 2 bad options;\n"
                 "77 DDS cannot start here.\n");
}

bool parse_long(const char *s, long min, long max, long *out) {
    char *end = nullptr;
    errno = 0;
    const long v = std::strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < min || v > max)
        return false;
    *out = v;
    return true;
}

afm::affordance_grid_t grid(const char *affordance, const char *frame, int64_t utime, double resolution, double ox,
                            double oy, const std::vector<std::vector<int16_t>> &l) {
    afm::affordance_grid_t g;
    g.utime = utime;
    g.frame = frame;
    g.affordance = affordance;
    g.resolution = resolution;
    g.origin_x = ox;
    g.origin_y = oy;
    g.ny = static_cast<int32_t>(l.size());
    g.nx = l.empty() ? 0 : static_cast<int32_t>(l[0].size());
    g.likelihood = l;
    const int16_t none = afm::affordance_grid_t::THETA_NONE; // by value: the LCM constant has no definition
    g.theta.assign(l.size(), std::vector<int16_t>(static_cast<size_t>(g.nx), none));
    return g;
}

// The OccupancyGrid cells that g must become, by the rule of dds.h worked
// out in floating point: round(100 · l / 10000), clamped, -1 for l < 0.
uint32_t expected_fnv1a(const afm::affordance_grid_t &g) {
    uint32_t h = 2166136261u;
    for (const auto &row : g.likelihood)
        for (int16_t l : row) {
            long c = l < 0 ? -1 : std::lround(100.0 * l / afm::affordance_grid_t::LIKELIHOOD_SCALE);
            if (c > 100)
                c = 100;
            h ^= static_cast<uint8_t>(static_cast<int8_t>(c));
            h *= 16777619u;
        }
    return h;
}

} // namespace

int main(int argc, char **argv) {
    long domain = 0, hold_ms = 60000;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-h" || a == "--help") {
            usage(stdout);
            return 0;
        }
        const bool has = i + 1 < argc;
        if (a == "--domain" && has && parse_long(argv[i + 1], 0, 232, &domain)) ++i;
        else if (a == "--hold-ms" && has && parse_long(argv[i + 1], 0, 3600000, &hold_ms)) ++i;
        else {
            std::fprintf(stderr, "afm-dds-writer: bad option or value: %s\n", a.c_str());
            usage(stderr);
            return 2;
        }
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    std::unique_ptr<afmd::DdsPublisher> dds;
    try {
        dds = std::make_unique<afmd::DdsPublisher>(static_cast<int>(domain));
    } catch (const std::exception &e) {
        std::printf("afm-dds-writer: DDS unavailable: %s\n", e.what());
        return 77;
    }

    std::vector<std::vector<int16_t>> big(400, std::vector<int16_t>(500));
    for (size_t y = 0; y < big.size(); ++y)
        for (size_t x = 0; x < big[y].size(); ++x)
            big[y][x] = (x + y) % 17 == 0 ? int16_t(-1) : static_cast<int16_t>((x * 7 + y * 13) % 10001);
    const std::vector<afm::affordance_grid_t> grids = {
        grid("sitting-working", "map", 1700000000000000, 0.2, 0, 0, {{0, 0}, {0, 0}}),
        grid("sitting-working", "map", 1700000000123456, 0.1, 1.5, -2.25,
             {{-1, 0, 49, 50, 149}, {150, 5000, 9949, 9950, 10000}, {-1, 12345, -7, 1, 51}}),
        grid("standing-working", "odom", -1500000, 0.05, -3, 4, {{7777}}),
        grid("sitting-relaxing", "map", 1700000001000000, 0.1, -25, -20, big),
    };
    int rc = 0;
    try {
        for (const auto &g : grids)
            dds->publish(g);
        for (size_t i = 1; i < grids.size(); ++i)
            std::printf("expect %s fnv1a 0x%08" PRIx32 "\n", afmd::DdsPublisher::topic_name(grids[i].affordance).c_str(),
                        expected_fnv1a(grids[i]));
        // A grid whose rows are not nx long is refused before anything is sent.
        afm::affordance_grid_t bad = grids[1];
        bad.likelihood[2].pop_back();
        try {
            dds->publish(bad);
            std::printf("afm-dds-writer: a malformed grid was published\n");
            rc = 1;
        } catch (const std::invalid_argument &) {
            std::printf("refused a malformed grid\n");
        }
    } catch (const std::exception &e) {
        std::printf("afm-dds-writer: %s\n", e.what());
        return 1;
    }
    std::printf("published\n");
    std::fflush(stdout);

    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(hold_ms);
    while (!g_stop && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    dds.reset();
    std::printf("left the domain\n");
    return rc;
}
