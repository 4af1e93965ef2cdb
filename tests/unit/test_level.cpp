// Levelling (afm/level.h): the floor plane of tilted clouds whose true
// floor is known (a synthetic room and hand-made planes turned by a known
// rotation), determinism, rigid transforms, bad input, and the real scan
// that is 16 degrees off level.
#include "afm/level.h"
#include "afm/synth.h"

#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

using fixtures::Cloud;

constexpr double kPi = 3.14159265358979323846;

// Row-major rigid transform: rotation by `deg` about the unit axis (ax, ay,
// 0), then a translation.
void rotation(double deg, double ax, double ay, const double t[3], double T[16]) {
    const double a = deg * kPi / 180, c = std::cos(a), s = std::sin(a), n = std::hypot(ax, ay);
    const double x = ax / n, y = ay / n, z = 0;
    const double R[9] = {c + x * x * (1 - c),     x * y * (1 - c) - z * s, x * z * (1 - c) + y * s,
                         y * x * (1 - c) + z * s, c + y * y * (1 - c),     y * z * (1 - c) - x * s,
                         z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            T[4 * i + j] = R[3 * i + j];
        T[4 * i + 3] = t[i];
    }
    T[12] = T[13] = T[14] = 0;
    T[15] = 1;
}

Cloud copy_of(const afm_cloud_t *c) {
    const float *n = afm_cloud_normals(c);
    return Cloud(afm_cloud_create(afm_cloud_points(c), n, afm_cloud_size(c)));
}

// A copy of the synthetic office's cloud (level, floor at z = 0), made
// once: a room takes seconds to scan.
Cloud office() {
    static const Cloud room_cloud = [] {
        afm_synth_params_t p;
        afm_synth_params_default(&p);
        p.kind = AFM_ROOM_OFFICE;
        p.seed = 3;
        afm_synth_room_t *room = afm_synth_room_create(&p);
        EXPECT_NE(room, nullptr) << afm_error_detail();
        Cloud c = copy_of(afm_synth_room_cloud(room));
        afm_synth_room_destroy(room);
        return c;
    }();
    return copy_of(room_cloud.get());
}


// Points on the horizontal rectangle [x0, x1] × [y0, y1] at height z.
void add_rect(std::vector<float> &xyz, double x0, double x1, double y0, double y1, double z, double step) {
    const double lo[2] = {x0, y0}, hi[2] = {x1, y1};
    fixtures::add_plane(xyz, 2, z, lo, hi, step);
}

TEST(Level, RecoversAKnownTiltOfASyntheticRoom) {
    Cloud c = office();
    const double t[3] = {0.3, -0.2, 0.5};
    for (double deg : {2.0, 7.5, 16.0}) {
        Cloud tilted = copy_of(c.get());
        double T[16];
        rotation(deg, 1, 2, t, T);
        ASSERT_EQ(afm_cloud_transform(tilted.get(), T), AFM_OK) << afm_error_detail();
        afm_level_t l;
        ASSERT_EQ(afm_level_estimate(tilted.get(), nullptr, &l), AFM_OK) << afm_error_detail();
        EXPECT_NEAR(l.tilt, deg, 0.25) << deg;
        // The true floor normal is R·z: the estimate agrees with it.
        const double truth[3] = {T[2], T[6], T[10]};
        const double dot = truth[0] * l.normal[0] + truth[1] * l.normal[1] + truth[2] * l.normal[2];
        EXPECT_GT(dot, std::cos(0.25 * kPi / 180)) << deg;
        // Levelled, the floor is horizontal.
        ASSERT_EQ(afm_cloud_level(tilted.get(), nullptr, &l), AFM_OK);
        afm_level_t again;
        ASSERT_EQ(afm_level_estimate(tilted.get(), nullptr, &again), AFM_OK);
        EXPECT_LT(again.tilt, 0.25) << deg;
        // Nearly all the floor's inliers now share one height.
        const float *p = afm_cloud_points(tilted.get());
        size_t near_floor = 0;
        for (size_t i = 0; i < afm_cloud_size(tilted.get()); ++i)
            near_floor += std::fabs(p[3 * i + 2] - l.floor_z) < 0.03;
        EXPECT_GE(near_floor, l.inliers * 9 / 10) << deg;
    }
}

TEST(Level, ALevelRoomBarelyMoves) {
    Cloud c = office();
    afm_level_t l;
    ASSERT_EQ(afm_level_estimate(c.get(), nullptr, &l), AFM_OK) << afm_error_detail();
    EXPECT_LT(l.tilt, 0.1);
    EXPECT_NEAR(l.floor_z, 0.0, 0.02);
    Cloud moved = copy_of(c.get());
    ASSERT_EQ(afm_cloud_level(moved.get(), nullptr, nullptr), AFM_OK);
    const float *a = afm_cloud_points(c.get()), *b = afm_cloud_points(moved.get());
    double worst = 0;
    for (size_t i = 0; i < 3 * afm_cloud_size(c.get()); ++i)
        worst = std::fmax(worst, std::fabs(a[i] - b[i]));
    EXPECT_LT(worst, 0.02); // 0.1 degrees over a few metres
}

// A small floor under a large table top and a ceiling, tilted: the floor is
// the plane nothing is under, not the one with the most points.
TEST(Level, TheFloorIsThePlaneWithNothingUnderIt) {
    std::vector<float> xyz;
    add_rect(xyz, 0, 4, 0, 4, 0.0, 0.1);     // floor: 41² = 1 681 points
    add_rect(xyz, 0.5, 3.5, 0.5, 3.5, 0.75, 0.05); // table top: 61² = 3 721
    add_rect(xyz, 0, 4, 0, 4, 2.5, 0.06);    // ceiling: 67² = 4 489
    Cloud c(afm_cloud_create(xyz.data(), nullptr, xyz.size() / 3));
    ASSERT_NE(c, nullptr);
    double T[16];
    const double t[3] = {0, 0, 0};
    rotation(10, 0, 1, t, T);
    ASSERT_EQ(afm_cloud_transform(c.get(), T), AFM_OK);
    afm_level_t l;
    ASSERT_EQ(afm_level_estimate(c.get(), nullptr, &l), AFM_OK) << afm_error_detail();
    EXPECT_NEAR(l.tilt, 10, 0.05);
    EXPECT_EQ(l.inliers, 1681u); // every floor point, nothing else
    // The pivot is the floor's centroid, (2, 2, 0) turned by T.
    const double want[3] = {T[0] * 2 + T[1] * 2, T[4] * 2 + T[5] * 2, T[8] * 2 + T[9] * 2};
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(l.pivot[a], want[a], 1e-4) << a;
    EXPECT_NEAR(l.floor_z, want[2], 1e-4);
}

TEST(Level, TheSameCloudGivesTheSameTransformBitForBit) {
    Cloud c = office();
    double T[16];
    const double t[3] = {1, 2, 3};
    rotation(5, 3, -1, t, T);
    ASSERT_EQ(afm_cloud_transform(c.get(), T), AFM_OK);
    afm_level_t a, b;
    ASSERT_EQ(afm_level_estimate(c.get(), nullptr, &a), AFM_OK);
    ASSERT_EQ(afm_level_estimate(c.get(), nullptr, &b), AFM_OK);
    EXPECT_EQ(std::memcmp(a.transform, b.transform, sizeof a.transform), 0);
    EXPECT_EQ(a.inliers, b.inliers);
}

TEST(Level, RefusesBadInputWithAReason) {
    Cloud c = office();
    afm_level_t l;
    EXPECT_EQ(afm_level_estimate(nullptr, nullptr, &l), AFM_EINVAL);
    EXPECT_EQ(afm_level_estimate(c.get(), nullptr, nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_cloud_level(nullptr, nullptr, nullptr), AFM_EINVAL);
    afm_level_params_t p;
    const auto refused = [&](const char *what) {
        EXPECT_EQ(afm_level_estimate(c.get(), &p, &l), AFM_EINVAL) << what;
        EXPECT_NE(std::strstr(afm_error_detail(), what), nullptr) << afm_error_detail();
        afm_level_params_default(&p);
    };
    afm_level_params_default(&p);
    p.max_tilt = 0;
    refused("max_tilt");
    p.max_tilt = 60;
    refused("max_tilt");
    p.inlier = NAN;
    refused("inlier");
    p.below = -1;
    refused("below");
    p.iterations = 0;
    refused("iterations");
    p.min_share = 1.5;
    refused("min_share");

    // Too few points; only walls (nothing within 20 degrees of level).
    const float two[6] = {0, 0, 0, 1, 0, 0};
    Cloud tiny(afm_cloud_create(two, nullptr, 2));
    EXPECT_EQ(afm_level_estimate(tiny.get(), nullptr, &l), AFM_ENOTFOUND);
    std::vector<float> wall;
    const double lo[2] = {0, 0}, hi[2] = {3, 2.5};
    fixtures::add_plane(wall, 0, 0.0, lo, hi, 0.05);
    fixtures::add_plane(wall, 1, 0.0, lo, hi, 0.05);
    Cloud walls(afm_cloud_create(wall.data(), nullptr, wall.size() / 3));
    EXPECT_EQ(afm_level_estimate(walls.get(), nullptr, &l), AFM_ENOTFOUND);
    EXPECT_NE(std::strstr(afm_error_detail(), "no plane within 20 degrees"), nullptr) << afm_error_detail();
    EXPECT_EQ(afm_cloud_level(walls.get(), nullptr, &l), AFM_ENOTFOUND);
}

TEST(UpAxis, EachRotationTurnsItsAxisOntoZAndIsProper) {
    const double axes[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int up = AFM_UP_X; up <= AFM_UP_NEG_Z; ++up) {
        double T[16];
        ASSERT_EQ(afm_up_transform(up, T), AFM_OK);
        for (int i = 0; i < 3; ++i) {
            const double v = T[4 * i] * axes[up][0] + T[4 * i + 1] * axes[up][1] + T[4 * i + 2] * axes[up][2];
            EXPECT_EQ(v, i == 2 ? 1.0 : 0.0) << afm_up_name(up) << " row " << i;
            EXPECT_EQ(T[4 * i + 3], 0.0);
        }
        const double det = T[0] * (T[5] * T[10] - T[6] * T[9]) - T[1] * (T[4] * T[10] - T[6] * T[8]) +
                           T[2] * (T[4] * T[9] - T[5] * T[8]);
        EXPECT_EQ(det, 1.0) << afm_up_name(up); // turned, never mirrored
        afm_up_t back;
        ASSERT_EQ(afm_up_from_name(afm_up_name(up), &back), AFM_OK);
        EXPECT_EQ(back, up);
    }
    // A camera frame (y down, z forward): forward becomes +y.
    double T[16];
    ASSERT_EQ(afm_up_transform(AFM_UP_NEG_Y, T), AFM_OK);
    EXPECT_EQ(T[4 * 1 + 2], 1.0);
    afm_up_t u;
    EXPECT_EQ(afm_up_from_name("+y", &u), AFM_OK);
    EXPECT_EQ(u, AFM_UP_Y);
    EXPECT_EQ(afm_up_from_name("up", &u), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("'up'"), std::string::npos) << afm_error_detail();
    EXPECT_EQ(afm_up_transform(6, T), AFM_EINVAL);
    EXPECT_STREQ(afm_up_name(-1), "?");
}

// What a depth camera at (x, y, h), looking along yaw and pitched down by
// `pitch` degrees, sees of the cloud within a 58° × 45° field of view and
// 5 m (occlusion ignored), in the camera's frame: x right, y down, z forward.
Cloud camera_view(const afm_cloud_t *room, double x, double y, double h, double yaw_deg, double pitch_deg) {
    const double yaw = yaw_deg * kPi / 180, pitch = pitch_deg * kPi / 180;
    const double f[3] = {std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch), -std::sin(pitch)};
    const double r[3] = {std::sin(yaw), -std::cos(yaw), 0};
    const double d[3] = {f[1] * r[2] - f[2] * r[1], f[2] * r[0] - f[0] * r[2], f[0] * r[1] - f[1] * r[0]};
    const float *p = afm_cloud_points(room);
    std::vector<float> out;
    for (size_t i = 0; i < afm_cloud_size(room); ++i) {
        const double q[3] = {p[3 * i] - x, p[3 * i + 1] - y, p[3 * i + 2] - h};
        const double cx = q[0] * r[0] + q[1] * r[1] + q[2] * r[2], cy = q[0] * d[0] + q[1] * d[1] + q[2] * d[2],
                     cz = q[0] * f[0] + q[1] * f[1] + q[2] * f[2];
        if (cz < 0.4 || std::hypot(cx, cy, cz) > 5 || std::fabs(std::atan2(cx, cz)) > 29 * kPi / 180 ||
            std::fabs(std::atan2(cy, cz)) > 22.5 * kPi / 180)
            continue;
        out.insert(out.end(), {static_cast<float>(cx), static_cast<float>(cy), static_cast<float>(cz)});
    }
    return Cloud(afm_cloud_create(out.data(), nullptr, out.size() / 3));
}

TEST(UpAxis, FindsTheFloorOfACameraFrame) {
    // The office as it is: +z.
    Cloud c = office();
    afm_up_t up;
    afm_level_t l;
    ASSERT_EQ(afm_level_find_up(c.get(), nullptr, &up, &l), AFM_OK) << afm_error_detail();
    EXPECT_EQ(up, AFM_UP_Z);
    // One frame of a camera 1.4 m up, pitched down 25°, in its own frame:
    // along its z (forward) the best "floor" is the far wall, with the room
    // in front of (under) it, which is no floor; -y is.
    Cloud view = camera_view(c.get(), 1.0, 1.0, 1.4, 45, 25);
    ASSERT_GT(afm_cloud_size(view.get()), 5000u);
    afm_level_params_t lp;
    afm_level_params_default(&lp);
    EXPECT_EQ(afm_level_estimate(view.get(), &lp, &l), AFM_ENOTFOUND);
    lp.max_tilt = 45; // the camera's pitch
    EXPECT_EQ(afm_level_estimate(view.get(), &lp, &l), AFM_ENOTFOUND);
    EXPECT_NE(std::string(afm_error_detail()).find("degrees of horizontal"), std::string::npos) << afm_error_detail();
    ASSERT_EQ(afm_level_find_up(view.get(), &lp, &up, &l), AFM_OK) << afm_error_detail();
    EXPECT_EQ(up, AFM_UP_NEG_Y);
    EXPECT_NEAR(l.tilt, 25, 0.5);
    // Turned up and levelled, its floor is 1.4 m under the camera (the
    // frame's origin, which levelling moves to the transform's translation).
    double T[16];
    ASSERT_EQ(afm_up_transform(up, T), AFM_OK);
    ASSERT_EQ(afm_cloud_transform(view.get(), T), AFM_OK);
    ASSERT_EQ(afm_cloud_level(view.get(), &lp, &l), AFM_OK) << afm_error_detail();
    EXPECT_NEAR(l.transform[11] - l.floor_z, 1.4, 0.05);
    EXPECT_LT(l.tilt, 25.5);
    // A cloud with no floor at all.
    std::vector<float> ball;
    for (int k = 0; k < 2000; ++k) {
        const double a = 0.7 * k, b = std::acos(1 - 2 * (k + 0.5) / 2000);
        ball.push_back(static_cast<float>(std::sin(b) * std::cos(a)));
        ball.push_back(static_cast<float>(std::sin(b) * std::sin(a)));
        ball.push_back(static_cast<float>(std::cos(b)));
    }
    Cloud sphere(afm_cloud_create(ball.data(), nullptr, ball.size() / 3));
    EXPECT_EQ(afm_level_find_up(sphere.get(), nullptr, &up, &l), AFM_ENOTFOUND);
    EXPECT_EQ(afm_level_find_up(nullptr, nullptr, &up, &l), AFM_EINVAL);
}

TEST(CloudTransform, MovesPointsNormalsAndSensorOrigin) {
    const float xyz[6] = {1, 0, 0, 0, 2, 0}, nrm[6] = {1, 0, 0, 0, 0, 1};
    Cloud c(afm_cloud_create(xyz, nrm, 2));
    const double o[3] = {0, 0, 1};
    ASSERT_EQ(afm_cloud_set_sensor_origin(c.get(), o), AFM_OK);
    // 90 degrees about z, then (10, 20, 30).
    const double T[16] = {0, -1, 0, 10, 1, 0, 0, 20, 0, 0, 1, 30, 0, 0, 0, 1};
    ASSERT_EQ(afm_cloud_transform(c.get(), T), AFM_OK);
    const float *p = afm_cloud_points(c.get()), *n = afm_cloud_normals(c.get());
    const float want_p[6] = {10, 21, 30, 8, 20, 30}, want_n[6] = {0, 1, 0, 0, 0, 1};
    for (int i = 0; i < 6; ++i) {
        EXPECT_FLOAT_EQ(p[i], want_p[i]) << i;
        EXPECT_NEAR(n[i], want_n[i], 1e-7) << i;
    }
    double got[3];
    ASSERT_EQ(afm_cloud_sensor_origin(c.get(), got), AFM_OK);
    EXPECT_DOUBLE_EQ(got[0], 10);
    EXPECT_DOUBLE_EQ(got[1], 20);
    EXPECT_DOUBLE_EQ(got[2], 31);
}

TEST(CloudTransform, RefusesWhatIsNotRigidAndLeavesTheCloud) {
    const float xyz[3] = {1, 2, 3};
    Cloud c(afm_cloud_create(xyz, nullptr, 1));
    const auto refused = [&](const double *T, const char *what) {
        EXPECT_EQ(afm_cloud_transform(c.get(), T), AFM_EINVAL) << what;
        if (what) {
            EXPECT_NE(std::strstr(afm_error_detail(), what), nullptr) << afm_error_detail();
        }
        EXPECT_EQ(afm_cloud_points(c.get())[0], 1.0f);
    };
    const double scale[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
    refused(scale, "not a rotation");
    const double mirror[16] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    refused(mirror, "not a rotation");
    const double row[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1};
    refused(row, "last row");
    const double nan[16] = {1, 0, 0, NAN, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    refused(nan, "not finite");
    refused(nullptr, "NULL");
    // A rotation by 45 degrees takes (3e38, 3e38, 0) beyond float's range.
    const float big[3] = {3e38f, 3e38f, 0};
    Cloud huge(afm_cloud_create(big, nullptr, 1));
    const double s = std::sqrt(0.5);
    const double turn[16] = {s, -s, 0, 0, s, s, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    EXPECT_EQ(afm_cloud_transform(huge.get(), turn), AFM_EINVAL);
    EXPECT_NE(std::strstr(afm_error_detail(), "leaves the range of float"), nullptr) << afm_error_detail();
    EXPECT_EQ(afm_cloud_points(huge.get())[0], 3e38f);
    const double id[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    EXPECT_EQ(afm_cloud_transform(nullptr, id), AFM_EINVAL);
}

// scene0004_00 of ../shared/data/scannet-rooms/ is 16 degrees off level
// (and its floor is slightly bent, as reconstructions drift). Levelled, most
// of its floor-labelled points (NYU40 class 2) lie within 3 cm of one
// height; before, few do at any height.
double share_at_one_height(const afm_cloud_t *c, double z) {
    const uint32_t *cls = afm_cloud_labels(c);
    const float *p = afm_cloud_points(c);
    size_t floor = 0, near = 0;
    for (size_t i = 0; i < afm_cloud_size(c); ++i)
        if (cls[i] == 2) {
            ++floor;
            near += std::fabs(p[3 * i + 2] - z) < 0.03;
        }
    return floor ? static_cast<double>(near) / floor : 0;
}

TEST(LevelScanNet, TheTiltedScanIsLevelled) {
    const char *env = std::getenv("AFM_SHARED_DATA");
    const std::string path = std::string(env ? env : "../shared/data") + "/scannet-rooms/scene0004_00.ply";
    if (!std::ifstream(path).good())
        GTEST_SKIP() << "ScanNet rooms not found at " << path << " (set AFM_SHARED_DATA)";
    afm_cloud_t *raw = nullptr;
    ASSERT_EQ(afm_cloud_load(path.c_str(), AFM_FORMAT_AUTO, nullptr, &raw), AFM_OK) << afm_error_detail();
    Cloud c(raw);
    ASSERT_NE(afm_cloud_labels(c.get()), nullptr);
    double before = 0; // the best share over every height
    for (double z = -0.5; z <= 0.8; z += 0.01)
        before = std::fmax(before, share_at_one_height(c.get(), z));
    afm_level_t l;
    ASSERT_EQ(afm_cloud_level(c.get(), nullptr, &l), AFM_OK) << afm_error_detail();
    EXPECT_GT(l.tilt, 14);
    EXPECT_LT(l.tilt, 18);
    const double after = share_at_one_height(c.get(), l.floor_z);
    EXPECT_LT(before, 0.2);
    EXPECT_GT(after, 0.45);
}

} // namespace
