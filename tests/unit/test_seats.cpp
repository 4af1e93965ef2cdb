// Raised seats (afm_scene_seats) and the torso levels the pose grid adds for
// them (afm_pose_grid_t.seat_levels), against rooms whose surfaces are known.
#include "afm/body.h"
#include "afm/features.h"
#include "afm/scene.h"

#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace fixtures;

namespace {

struct IterDeleter {
    void operator()(afm_pose_iter_t *it) const { afm_pose_iter_destroy(it); }
};
using Iter = std::unique_ptr<afm_pose_iter_t, IterDeleter>;

Iter iter_of(const afm_scene_t *scene, const char *skeleton, int seat_levels) {
    afm_skeleton_t sk;
    EXPECT_EQ(afm_skeleton_builtin_by_name(skeleton, &sk), AFM_OK);
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    g.theta_steps = 4;
    g.seat_levels = seat_levels;
    Iter it(afm_pose_iter_create(scene, &sk, nullptr, &g));
    EXPECT_NE(it, nullptr) << afm_error_detail();
    return it;
}

double mean_hips(const char *skeleton) {
    afm_skeleton_t sk;
    EXPECT_EQ(afm_skeleton_builtin_by_name(skeleton, &sk), AFM_OK);
    return (sk.joints[AFM_JOINT_LEFT_HIP][2] + sk.joints[AFM_JOINT_RIGHT_HIP][2]) / 2.0;
}

std::vector<int> z_cells(const afm_pose_iter_t *it) {
    int dims[4];
    afm_pose_iter_dims(it, dims, nullptr);
    const int *z = afm_pose_iter_z_cells(it);
    return std::vector<int>(z, z + dims[2]);
}

} // namespace

// A chair seat at 0.45 m, a stool at 0.75 m and the top of a shelf are seats;
// the floor, a 1.2 m x 0.62 m desk at the stool's height (0.74 m²), the
// shelf's lower board (0.2 m under the top: no room for a body) and a ledge
// 0.1 m wide are not.
TEST(Seats, FindsRaisedSeatsNotTablesShelvesLedgesOrTheFloor) {
    std::vector<float> xyz;
    const double f_lo[2] = {0.02, 0.02}, f_hi[2] = {4.98, 3.98};
    add_plane(xyz, 2, 0.02, f_lo, f_hi, 0.02);
    add_box(xyz, 0.52, 0.52, 0.02, 0.98, 0.98, 0.47, 0.02); // chair seat
    add_box(xyz, 2.12, 0.52, 0.02, 2.48, 0.88, 0.77, 0.02); // stool
    add_box(xyz, 3.02, 1.52, 0.02, 4.22, 2.14, 0.77, 0.02); // desk, 1.2 x 0.62 m
    const double s_lo[2] = {0.52, 2.82}, s_hi[2] = {1.38, 3.18};
    add_plane(xyz, 2, 0.52, s_lo, s_hi, 0.02); // shelf board
    add_plane(xyz, 2, 0.72, s_lo, s_hi, 0.02); // shelf top
    const double l_lo[2] = {2.52, 3.82}, l_hi[2] = {3.98, 3.88};
    add_plane(xyz, 2, 0.62, l_lo, l_hi, 0.02); // ledge
    Cloud cloud = make_cloud(xyz);
    Scene scene = make_scene(cloud.get());
    afm_scene_info_t info;
    ASSERT_EQ(afm_scene_info(scene.get(), &info), AFM_OK);
    const afm_seat_t *seats = nullptr;
    const size_t n = afm_scene_seats(scene.get(), &seats);
    ASSERT_EQ(n, 3u);
    ASSERT_NE(seats, nullptr);
    struct Want {
        double height, cx, cy;
    } want[3] = {{0.45, 0.75, 0.75}, {0.70, 0.95, 3.0}, {0.75, 2.3, 0.7}};
    for (size_t i = 0; i < n; ++i) {
        const afm_seat_t &s = seats[i];
        EXPECT_NEAR(s.height, want[i].height, 0.03) << "seat " << i;
        EXPECT_NEAR((s.min[0] + s.max[0]) / 2, want[i].cx, 0.1) << "seat " << i;
        EXPECT_NEAR((s.min[1] + s.max[1]) / 2, want[i].cy, 0.1) << "seat " << i;
        EXPECT_GE(s.area, 0.05);
        EXPECT_LE(s.area, 1.0);
        if (i > 0) {
            EXPECT_LE(seats[i - 1].height, s.height);
        }
    }
    EXPECT_EQ(afm_scene_seats(nullptr, &seats), 0u);
    EXPECT_EQ(seats, nullptr);
}

// An upright seated template gets the torso level that puts its hips on the
// stool, above its band; a reclined one (sitting-relaxing) does not, nor a
// standing one, nor a grid without seat levels.
// Every pose of that level is where the iterator says, and index_of finds it.
TEST(Seats, PoseGridAddsTheLevelThatPutsTheHipsOnTheStool) {
    Cloud cloud = make_cloud(stool_room());
    Scene scene = make_scene(cloud.get());
    afm_scene_info_t info;
    ASSERT_EQ(afm_scene_info(scene.get(), &info), AFM_OK);
    const afm_seat_t *seats = nullptr;
    ASSERT_EQ(afm_scene_seats(scene.get(), &seats), 1u);
    const double seat_z = info.floor_z + seats[0].height;
    EXPECT_NEAR(seat_z, 0.82, 0.03);

    for (const char *name : {"sitting-working"}) {
        const Iter band = iter_of(scene.get(), name, 0), with = iter_of(scene.get(), name, 1);
        const std::vector<int> zb = z_cells(band.get()), zs = z_cells(with.get());
        ASSERT_EQ(zb.size(), 3u);
        ASSERT_EQ(zs.size(), 4u) << name;
        EXPECT_TRUE(std::equal(zb.begin(), zb.end(), zs.begin()));
        const int want =
            static_cast<int>(std::floor((seat_z + 0.05 - mean_hips(name) - info.origin[2]) / info.resolution));
        EXPECT_EQ(zs.back(), want) << name;
        EXPECT_GT(zs.back(), zb.back() + 1) << name << ": the stool is above the band";
        EXPECT_EQ(afm_pose_iter_count(with.get()), afm_pose_iter_count(band.get()) / 3 * 4);

        int dims[4], first[3];
        afm_pose_iter_dims(with.get(), dims, first);
        EXPECT_EQ(first[2], zs.front());
        for (uint64_t i = 0; i < afm_pose_iter_count(with.get()); i += 7) {
            afm_pose_t p;
            ASSERT_EQ(afm_pose_iter_get(with.get(), i, &p, nullptr), AFM_OK);
            const int iz = static_cast<int>(i / dims[3] % dims[2]);
            EXPECT_DOUBLE_EQ(p.z, info.origin[2] + (zs[iz] + 0.5) * info.resolution);
            uint64_t back = 0;
            ASSERT_EQ(afm_pose_iter_index_of(with.get(), &p, &back), AFM_OK);
            EXPECT_EQ(back, i);
        }
        // A height between the band and the seat level is not a pose.
        afm_pose_t gap;
        ASSERT_EQ(afm_pose_iter_get(with.get(), 0, &gap, nullptr), AFM_OK);
        gap.z = info.origin[2] + (zb.back() + 1.5) * info.resolution;
        uint64_t ignored;
        EXPECT_EQ(afm_pose_iter_index_of(with.get(), &gap, &ignored), AFM_ENOTFOUND);
    }
    for (const char *name : {"standing-working", "sitting-relaxing"}) {
        const Iter other = iter_of(scene.get(), name, 1);
        EXPECT_EQ(z_cells(other.get()).size(), 3u) << name;
    }

    afm_skeleton_t sk;
    ASSERT_EQ(afm_skeleton_builtin(0, &sk), AFM_OK);
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    EXPECT_EQ(g.seat_levels, 1);
    g.seat_levels = 2;
    EXPECT_EQ(afm_pose_iter_create(scene.get(), &sk, nullptr, &g), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("seat_levels"), std::string::npos) << afm_error_detail();
}
