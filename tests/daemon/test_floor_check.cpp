// afmd's per-scan floor check (floor_check.h): a scan seeing a level floor
// where the map has it agrees; tilted, or level at another height, it
// disagrees and says why; a scan seeing no floor (a wall) agrees.
#include "floor_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

// A 3 x 3 m floor patch at height h, tilted `deg` about x, seen from 1.4 m
// above the origin of the patch, and a wall 2.5 m ahead.
afmd::Scan scan_of(double h, double deg, bool floor = true) {
    afmd::Scan s;
    s.utime = 1;
    s.origin[0] = 0, s.origin[1] = 0, s.origin[2] = h + 1.4;
    const double a = deg * kPi / 180;
    if (floor)
        for (double x = -1.5; x <= 1.5; x += 0.03)
            for (double y = 0.3; y <= 3.0; y += 0.03) {
                s.xyz.push_back(static_cast<float>(x));
                s.xyz.push_back(static_cast<float>(y * std::cos(a)));
                s.xyz.push_back(static_cast<float>(h + y * std::sin(a)));
            }
    for (double x = -1.5; x <= 1.5; x += 0.03)
        for (double z = 0.2; z <= 2.0; z += 0.03) {
            s.xyz.push_back(static_cast<float>(x));
            s.xyz.push_back(3.2f);
            s.xyz.push_back(static_cast<float>(h + z));
        }
    return s;
}

} // namespace

TEST(FloorCheck, ALevelFloorWhereTheMapHasItAgrees) {
    const afmd::FloorCheckParams p;
    const afmd::FloorVerdict v = afmd::check_floor(scan_of(0.0, 0), 0.0, p);
    EXPECT_TRUE(v.seen);
    EXPECT_FALSE(v.disagrees) << v.why;
    EXPECT_LT(v.tilt, 0.5);
    EXPECT_NEAR(v.floor_z, 0.0, 0.02);
    // No map yet: nothing to compare the height with.
    EXPECT_FALSE(afmd::check_floor(scan_of(0.3, 0), NAN, p).disagrees);
}

TEST(FloorCheck, ATiltedOrShiftedFloorDisagreesAndSaysWhy) {
    const afmd::FloorCheckParams p;
    afmd::FloorVerdict v = afmd::check_floor(scan_of(0.0, 10), 0.0, p);
    EXPECT_TRUE(v.disagrees);
    EXPECT_NEAR(v.tilt, 10, 0.5);
    EXPECT_NE(v.why.find("10.0 degrees off level"), std::string::npos) << v.why;
    v = afmd::check_floor(scan_of(0.3, 0), 0.0, p);
    EXPECT_TRUE(v.disagrees);
    EXPECT_NE(v.why.find("the map's at 0.000 m"), std::string::npos) << v.why;
    // Within the tolerances: agrees.
    EXPECT_FALSE(afmd::check_floor(scan_of(0.05, 3), 0.0, p).disagrees);
}

TEST(FloorCheck, NoFloorInViewOrTheCheckOffAgrees) {
    afmd::FloorCheckParams p;
    const afmd::FloorVerdict v = afmd::check_floor(scan_of(0.0, 0, false), 0.0, p);
    EXPECT_FALSE(v.seen);
    EXPECT_FALSE(v.disagrees);
    p.max_tilt = 0;
    EXPECT_FALSE(afmd::check_floor(scan_of(0.0, 10), 0.0, p).disagrees);
    EXPECT_FALSE(afmd::check_floor(afmd::Scan{}, 0.0, afmd::FloorCheckParams{}).disagrees);
}
