// The tools' --level option (afm/level.h): one behaviour for every tool
// that reads a scan. With --level the scan is rotated so that its floor is
// horizontal and the tool says by how much, with the transform (the
// outputs are in the levelled frame). Without it the scan is left as it is,
// and the tool warns when its floor is off level by more than kWarnTilt,
// since the poses stand on a floor that is not there then.
#ifndef AFM_TOOLS_COMMON_LEVEL_OPTION_H
#define AFM_TOOLS_COMMON_LEVEL_OPTION_H

#include "afm/level.h"

#include <cstdio>

namespace afm_tools {

constexpr double kWarnTilt = 1.5; // degrees

// Prints the transform as the tools write it: four rows of four numbers.
inline void print_transform(std::FILE *f, const char *tool, const afm_level_t &l) {
    std::fprintf(f, "%s: levelling transform (levelled = T · scan):\n", tool);
    for (int i = 0; i < 4; ++i)
        std::fprintf(f, "  %10.7f %10.7f %10.7f %10.5f\n", l.transform[4 * i], l.transform[4 * i + 1],
                     l.transform[4 * i + 2], l.transform[4 * i + 3]);
}

// Levels the cloud when `level`, else only checks it. Messages go to
// stderr (stdout may be a tool's data); `quiet` keeps all but errors and
// warnings. Returns false (after printing afm_error_detail()) when levelling
// was asked for and failed; a failed check is not an error.
inline bool level_or_check(afm_cloud_t *cloud, bool level, const char *tool, const char *scan, bool quiet) {
    afm_level_t l;
    if (level) {
        if (afm_cloud_level(cloud, nullptr, &l) != AFM_OK) {
            std::fprintf(stderr, "%s: %s: cannot level: %s\n", tool, scan, afm_error_detail());
            return false;
        }
        if (!quiet) {
            std::fprintf(stderr, "%s: levelled %s: its floor was %.2f degrees off level (%zu floor points)\n", tool,
                         scan, l.tilt, l.inliers);
            print_transform(stderr, tool, l);
        }
        return true;
    }
    if (afm_level_estimate(cloud, nullptr, &l) == AFM_OK && l.tilt > kWarnTilt)
        std::fprintf(stderr,
                     "%s: warning: the floor of %s is %.1f degrees off level; poses stand on a level floor, so "
                     "run with --level\n",
                     tool, scan, l.tilt);
    return true;
}

} // namespace afm_tools

#endif
