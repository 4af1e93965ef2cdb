// The tools' --level and --up options (afm/level.h): one behaviour for
// every tool that reads a scan.
//
// --up AXIS first turns the cloud so that AXIS is up (a depth camera's
// frame: --up -y). --level then rotates it so that its floor is horizontal
// and the tool says by how much, with the transform (the outputs are in the
// levelled frame). Without --level the scan is left as it is, and the tool
// warns when its floor is off level by more than kWarnTilt, or when no
// floor faces +z at all — naming the axis the floor does face when one
// does — since the poses stand on a floor that is not there then.
#ifndef AFM_TOOLS_COMMON_LEVEL_OPTION_H
#define AFM_TOOLS_COMMON_LEVEL_OPTION_H

#include "afm/level.h"

#include <cstdio>
#include <cstring>
#include <string>

namespace afm_tools {

constexpr double kWarnTilt = 1.5;        // degrees
constexpr double kCameraMaxTilt = 45;    // degrees: a camera pitched down that far still finds its floor

// What the options asked for.
struct LevelOptions {
    bool level = false;
    bool up_given = false;
    afm_up_t up = AFM_UP_Z;
    // Parses --up's argument; false (with afm_error_detail()) when bad.
    bool parse_up(const char *name) {
        up_given = afm_up_from_name(name, &up) == AFM_OK;
        return up_given;
    }
};

// What was done to the cloud, for the tools' outputs (afm-map's level.json).
struct Levelled {
    bool turned = false, levelled = false;
    afm_up_t up = AFM_UP_Z;
    double tilt = -1;                   // the floor's tilt as loaded (after --up), degrees; < 0: no floor found
    double transform[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; // output = T · scan
};

// Prints a transform as the tools write it: four rows of four numbers.
inline void print_transform(std::FILE *f, const char *tool, const char *what, const double *T) {
    std::fprintf(f, "%s: %s (output = T · scan):\n", tool, what);
    for (int i = 0; i < 4; ++i)
        std::fprintf(f, "  %10.7f %10.7f %10.7f %10.5f\n", T[4 * i], T[4 * i + 1], T[4 * i + 2], T[4 * i + 3]);
}

inline void compose(const double *A, double *T) { // T = A · T
    double out[16];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            out[4 * i + j] = 0;
            for (int k = 0; k < 4; ++k)
                out[4 * i + j] += A[4 * i + k] * T[4 * k + j];
        }
    std::memcpy(T, out, sizeof out);
}

// The floor of the cloud as it is: afm_level_estimate, and when that finds
// none, again allowing a camera's pitch (kCameraMaxTilt). A cloud turned
// from a camera's frame (`camera`) is searched with the pitch allowed
// from the start: its floor is as far off level as the camera looked down,
// and a plane within the default tilt would be something else.
inline int estimate_floor_plane(const afm_cloud_t *cloud, bool camera, afm_level_t &l) {
    if (!camera && afm_level_estimate(cloud, nullptr, &l) == AFM_OK)
        return AFM_OK;
    afm_level_params_t p;
    afm_level_params_default(&p);
    p.max_tilt = kCameraMaxTilt;
    return afm_level_estimate(cloud, &p, &l);
}

// Applies the options to the cloud. Messages go to stderr (stdout may be a
// tool's data); `quiet` keeps all but errors and warnings. Returns false
// (after printing why) when levelling was asked for and failed; a failed
// check is a warning, not an error.
inline bool level_or_check(afm_cloud_t *cloud, const LevelOptions &o, const char *tool, const char *scan, bool quiet,
                           Levelled *done = nullptr) {
    Levelled d;
    if (o.up_given && o.up != AFM_UP_Z) {
        double T[16];
        if (afm_up_transform(o.up, T) != AFM_OK || afm_cloud_transform(cloud, T) != AFM_OK) {
            std::fprintf(stderr, "%s: %s: cannot turn %s up: %s\n", tool, scan, afm_up_name(o.up), afm_error_detail());
            return false;
        }
        d.turned = true;
        d.up = o.up;
        compose(T, d.transform);
        if (!quiet)
            std::fprintf(stderr, "%s: turned %s so that its %s axis is up\n", tool, scan, afm_up_name(o.up));
    }
    afm_level_t l;
    const bool found = estimate_floor_plane(cloud, d.turned, l) == AFM_OK;
    if (found)
        d.tilt = l.tilt;
    if (o.level) {
        if (!found) {
            std::fprintf(stderr, "%s: %s: cannot level: %s\n", tool, scan, afm_error_detail());
            return false;
        }
        if (afm_cloud_transform(cloud, l.transform) != AFM_OK) {
            std::fprintf(stderr, "%s: %s: cannot level: %s\n", tool, scan, afm_error_detail());
            return false;
        }
        d.levelled = true;
        compose(l.transform, d.transform);
        if (!quiet) {
            std::fprintf(stderr, "%s: levelled %s: its floor was %.2f degrees off level (%zu floor points)\n", tool,
                         scan, l.tilt, l.inliers);
            print_transform(stderr, tool, d.turned ? "turning and levelling transform" : "levelling transform",
                            d.transform);
        }
    } else if (found && l.tilt > kWarnTilt) {
        std::fprintf(stderr,
                     "%s: warning: the floor of %s is %.1f degrees off level; poses stand on a level floor, so "
                     "run with --level\n",
                     tool, scan, l.tilt);
    } else if (!found) {
        afm_level_params_t p;
        afm_level_params_default(&p);
        p.max_tilt = kCameraMaxTilt;
        afm_up_t up;
        if (!o.up_given && afm_level_find_up(cloud, &p, &up, &l) == AFM_OK && up != AFM_UP_Z)
            std::fprintf(stderr,
                         "%s: warning: no floor of %s faces +z, but one faces %s: if the cloud is in a camera's "
                         "frame (x right, y down, z forward: -y is up), run with --up %s --level; if +z is up, the "
                         "scan sees too little floor to stand skeletons on\n",
                         tool, scan, afm_up_name(up), afm_up_name(up));
        else
            std::fprintf(stderr,
                         "%s: warning: no floor found in %s (no large horizontal surface with the points above "
                         "it); poses stand on a floor that is not there, so the map means little%s\n",
                         tool, scan, o.up_given ? "" : " (if +z is not up, say which axis is: --up AXIS)");
    }
    if (done)
        *done = d;
    return true;
}

// The --up option's help line, for the tools' usage texts.
#define AFM_TOOLS_UP_HELP                                                                                           \
    "      --up AXIS          the cloud's up axis, turned onto +z first: x, y, z, -x,\n"                            \
    "                         -y or -z (a depth camera's frame, x right, y down, z\n"                               \
    "                         forward: -y); with --level, floors pitched up to 45 degrees\n"

} // namespace afm_tools

#endif
