// Unseen space of a single view (afm_scene_unseen) against a brute-force
// oracle, and what it does: no pose with a joint in it, and labels there
// are don't-care.
#include "afm/afm.h"

#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>
#include <vector>

namespace {

using fixtures::Cloud;

// A floor, a wall at x = 3 and a box on the floor, seen from (0.5, 1.5,
// 1.2): what one camera frame holds, so nothing behind the box, wall or
// floor (no floor under the box). Coordinates sit off the voxel faces
// (0.013 m): a point exactly on a face is in either voxel, by rounding.
Cloud one_view(std::vector<float> &xyz, double origin[3]) {
    const double e = 0.013;
    std::vector<float> floor;
    const double flo[2] = {e, e}, fhi[2] = {3 - e, 3 - e};
    fixtures::add_plane(floor, 2, e, flo, fhi, 0.05);
    for (size_t i = 0; i < floor.size(); i += 3)
        if (!(floor[i] > 1.2 && floor[i] < 1.8 && floor[i + 1] > 1.2 && floor[i + 1] < 1.8))
            xyz.insert(xyz.end(), floor.begin() + static_cast<long>(i), floor.begin() + static_cast<long>(i + 3));
    const double wlo[2] = {e, e}, whi[2] = {3 - e, 2 - e};
    fixtures::add_plane(xyz, 0, 3 - e, wlo, whi, 0.05);
    const double blo[2] = {1.2 + e, 1.2 + e}, bhi[2] = {1.8 - e, 1.8 - e};
    fixtures::add_plane(xyz, 2, 0.6 + e, blo, bhi, 0.05); // the box's top, and its side facing the camera
    const double slo[2] = {1.2 + e, e}, shi[2] = {1.8 - e, 0.6};
    fixtures::add_plane(xyz, 0, 1.2 + e, slo, shi, 0.05);
    Cloud c = fixtures::make_cloud(xyz);
    origin[0] = 0.5, origin[1] = 1.5, origin[2] = 1.2;
    EXPECT_EQ(afm_cloud_set_sensor_origin(c.get(), origin), AFM_OK);
    return c;
}

} // namespace

TEST(Unseen, TheRayWalkMarksWhatDenseSamplingOfTheRaysDoes) {
    std::vector<float> xyz;
    double o[3];
    Cloud c = one_view(xyz, o);
    auto s = fixtures::make_scene(c.get());
    afm_scene_info_t in;
    ASSERT_EQ(afm_scene_info(s.get(), &in), AFM_OK);
    const uint8_t *unseen = afm_scene_unseen(s.get());
    ASSERT_NE(unseen, nullptr);
    const uint8_t *occ = afm_scene_occupancy(s.get());
    // The oracle: every voxel holding a point, and every voxel a point of
    // the segment origin -> point falls in, sampled every res / 64, short
    // of the point's own voxel.
    const auto cell = [&](const double p[3], int a) {
        return static_cast<int>(std::floor((p[a] - in.origin[a]) / in.resolution));
    };
    std::set<std::tuple<int, int, int>> seen;
    for (size_t i = 0; i < xyz.size(); i += 3) {
        const double p[3] = {xyz[i], xyz[i + 1], xyz[i + 2]};
        const int end[3] = {cell(p, 0), cell(p, 1), cell(p, 2)};
        seen.insert({end[0], end[1], end[2]});
        const double len = std::hypot(p[0] - o[0], p[1] - o[1], p[2] - o[2]);
        const int steps = static_cast<int>(len / (in.resolution / 64)) + 1;
        for (int k = 0; k < steps; ++k) {
            const double t = static_cast<double>(k) / steps, q[3] = {o[0] + t * (p[0] - o[0]), o[1] + t * (p[1] - o[1]),
                                                                     o[2] + t * (p[2] - o[2])};
            const int v[3] = {cell(q, 0), cell(q, 1), cell(q, 2)};
            if (v[0] == end[0] && v[1] == end[1] && v[2] == end[2])
                break;
            if (v[0] >= 0 && v[1] >= 0 && v[2] >= 0 && v[0] < in.nx && v[1] < in.ny && v[2] < in.nz)
                seen.insert({v[0], v[1], v[2]});
        }
    }
    size_t differ = 0, n_unseen = 0, only_oracle = 0;
    for (int z = 0; z < in.nz; ++z)
        for (int y = 0; y < in.ny; ++y)
            for (int x = 0; x < in.nx; ++x) {
                const size_t v = static_cast<size_t>(x) + in.nx * (y + static_cast<size_t>(in.ny) * z);
                const bool oracle_seen = occ[v] || seen.count({x, y, z});
                differ += oracle_seen == static_cast<bool>(unseen[v]);
                only_oracle += oracle_seen && unseen[v];
                n_unseen += unseen[v];
            }
    // Sampling can step over a corner a ray only grazes; the walk cannot.
    EXPECT_LE(differ, static_cast<size_t>(in.nx) * in.ny * in.nz / 2000) << differ << " seen by the oracle only: " << only_oracle;
    EXPECT_EQ(in.n_unseen, n_unseen);
    // Behind the wall, under the floor and inside the box at its foot (the
    // rays to the floor beyond it pass 0.3 m up or more), nothing was seen.
    const auto at = [&](double x, double y, double z) {
        int ijk[3];
        const double p[3] = {x, y, z};
        EXPECT_EQ(afm_scene_voxel_of(s.get(), p, ijk), AFM_OK);
        return unseen[static_cast<size_t>(ijk[0]) + in.nx * (ijk[1] + static_cast<size_t>(in.ny) * ijk[2])];
    };
    EXPECT_EQ(at(3.5, 1.0, 1.0), 1);
    EXPECT_EQ(at(1.5, 1.5, 0.05), 1);
    EXPECT_EQ(at(1.5, 1.5, -0.3), 1);
    EXPECT_EQ(at(1.0, 1.5, 0.8), 0); // between the camera and the box
    EXPECT_EQ(at(2.5, 1.0, 1.0), 0); // in front of the wall
}

TEST(Unseen, OnlyACloudWithASensorOriginHasUnseenSpaceAndItCanBeSwitchedOff) {
    std::vector<float> xyz;
    double o[3];
    Cloud c = one_view(xyz, o);
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    EXPECT_EQ(p.unseen_unknown, 1);
    p.unseen_unknown = 0;
    afm_scene_t *off = afm_scene_create(c.get(), &p);
    ASSERT_NE(off, nullptr);
    EXPECT_EQ(afm_scene_unseen(off), nullptr);
    afm_scene_destroy(off);
    Cloud fused = fixtures::make_cloud(xyz); // no origin: a room fused from many views
    auto s = fixtures::make_scene(fused.get());
    EXPECT_EQ(afm_scene_unseen(s.get()), nullptr);
    afm_scene_info_t in;
    afm_scene_info(s.get(), &in);
    EXPECT_EQ(in.n_unseen, 0u);
    p.unseen_unknown = 2;
    EXPECT_EQ(afm_scene_create(c.get(), &p), nullptr);
}

TEST(Unseen, TheMapPlacesNoSkeletonAgainstUnseenSpace) {
    // One synthetic view: every pose the map scores above the unseen score
    // has all its joints in seen voxels; with unseen space free, some that
    // reach into it score normally.
    afm_synth_params_t sp;
    afm_synth_params_default(&sp);
    sp.seed = 101;
    sp.single_view = 4;
    afm_synth_room_t *room = afm_synth_room_create(&sp);
    ASSERT_NE(room, nullptr) << afm_error_detail();
    afm_model_t *model = nullptr;
    ASSERT_EQ(afm_model_load("data/models/default.afm", &model), AFM_OK) << afm_error_detail();
    const afm_cloud_t *cloud = afm_synth_room_cloud(room);
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    size_t dropped[2] = {0, 0};
    for (int free_ = 0; free_ < 2; ++free_) {
        p.unseen_unknown = free_ ? 0 : 1;
        afm_scene_t *s = afm_scene_create(cloud, &p);
        ASSERT_NE(s, nullptr);
        afm_map_t *map = nullptr;
        ASSERT_EQ(afm_map_infer(model, s, nullptr, nullptr, nullptr, &map), AFM_OK) << afm_error_detail();
        for (size_t a = 0; a < afm_map_count(map); ++a) {
            int dims[3];
            const float *vol = afm_map_volume(map, a, dims);
            for (size_t i = 0; i < static_cast<size_t>(dims[0]) * dims[1] * dims[2]; ++i)
                dropped[free_] += vol[i] == AFM_POSE_UNSEEN_SCORE;
        }
        afm_map_destroy(map);
        afm_scene_destroy(s);
    }
    EXPECT_GT(dropped[0], 0u);  // the view leaves much unseen
    EXPECT_EQ(dropped[1], 0u);  // all of it free: nothing dropped
    afm_model_destroy(model);
    afm_synth_room_destroy(room);
}
