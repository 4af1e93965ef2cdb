// Scenes: grid sizing, occupancy, normals, floor estimation, the distance
// transform inside a scene, argument errors, and a real ScanNet scan.
#include "afm/scene.h"

#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

using fixtures::make_cloud;
using fixtures::make_scene;

namespace {

size_t idx(const afm_scene_info_t &in, int i, int j, int k) {
    return static_cast<size_t>(i) + static_cast<size_t>(in.nx) * (j + static_cast<size_t>(in.ny) * k);
}

afm_scene_info_t info_of(const afm_scene_t *s) {
    afm_scene_info_t in;
    EXPECT_EQ(afm_scene_info(s, &in), AFM_OK);
    return in;
}

// Mean voxel normal over occupied voxels whose centre z is within tol of z.
void mean_normal_at_height(const afm_scene_t *s, double z, double tol, double out[3]) {
    afm_scene_info_t in = info_of(s);
    const uint8_t *occ = afm_scene_occupancy(s);
    const float *n = afm_scene_normals(s);
    double acc[3] = {0, 0, 0};
    int cnt = 0;
    for (int k = 0; k < in.nz; ++k) {
        double cz = in.origin[2] + (k + 0.5) * in.resolution;
        if (std::abs(cz - z) > tol)
            continue;
        for (int j = 0; j < in.ny; ++j)
            for (int i = 0; i < in.nx; ++i) {
                size_t v = idx(in, i, j, k);
                if (!occ[v])
                    continue;
                for (int a = 0; a < 3; ++a)
                    acc[a] += n[3 * v + a];
                ++cnt;
            }
    }
    for (int a = 0; a < 3; ++a)
        out[a] = cnt ? acc[a] / cnt : 0;
}

} // namespace

TEST(Scene, GridCoversPointsWithMarginOnSnappedOrigin) {
    std::vector<float> xyz = {0.13f, -0.42f, 0.05f, 2.91f, 1.07f, 1.66f};
    auto cloud = make_cloud(xyz);
    auto s = make_scene(cloud.get(), 0.1, 0.5);
    afm_scene_info_t in = info_of(s.get());
    EXPECT_DOUBLE_EQ(in.resolution, 0.1);
    for (int a = 0; a < 3; ++a) {
        // The origin is a multiple of the resolution, at least `margin` below
        // the lowest point; the grid reaches at least `margin` above the top.
        double q = in.origin[a] / 0.1;
        EXPECT_NEAR(q, std::round(q), 1e-9);
        EXPECT_LE(in.origin[a], in.bounds_min[a] - 0.5 + 1e-9);
        EXPECT_GT(in.origin[a], in.bounds_min[a] - 0.5 - 0.1);
        int n = a == 0 ? in.nx : a == 1 ? in.ny : in.nz;
        EXPECT_GE(in.origin[a] + n * 0.1, in.bounds_max[a] + 0.5 - 1e-9);
    }
    EXPECT_EQ(in.n_points, 2u);
    EXPECT_EQ(in.n_occupied, 2u);
    // Each point's voxel is occupied.
    const uint8_t *occ = afm_scene_occupancy(s.get());
    for (int p = 0; p < 2; ++p) {
        double q[3] = {xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]};
        int ijk[3];
        ASSERT_EQ(afm_scene_voxel_of(s.get(), q, ijk), AFM_OK);
        EXPECT_EQ(occ[idx(in, ijk[0], ijk[1], ijk[2])], 1);
    }
}

TEST(Scene, VoxelOfReportsOutsidePointsClamped) {
    std::vector<float> xyz = {0, 0, 0};
    auto cloud = make_cloud(xyz);
    auto s = make_scene(cloud.get(), 0.1, 0.2);
    afm_scene_info_t in = info_of(s.get());
    double far[3] = {100, -100, 0.01};
    int ijk[3];
    EXPECT_EQ(afm_scene_voxel_of(s.get(), far, ijk), AFM_ERANGE);
    EXPECT_EQ(ijk[0], in.nx - 1);
    EXPECT_EQ(ijk[1], 0);
    double nan[3] = {NAN, 0, 0};
    EXPECT_EQ(afm_scene_voxel_of(s.get(), nan, ijk), AFM_EINVAL);
}

TEST(Scene, MinPointsIgnoresSparseVoxels) {
    std::vector<float> xyz = {0.05f, 0.05f, 0.05f, 0.05f, 0.06f, 0.05f, 0.55f, 0.55f, 0.55f};
    auto cloud = make_cloud(xyz);
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    p.min_points = 2;
    p.floor_z = 0;
    fixtures::Scene s(afm_scene_create(cloud.get(), &p));
    ASSERT_NE(s, nullptr) << afm_error_detail();
    EXPECT_EQ(info_of(s.get()).n_occupied, 1u);
    EXPECT_EQ(info_of(s.get()).floor_estimated, 0);
    EXPECT_DOUBLE_EQ(info_of(s.get()).floor_z, 0.0);
}

TEST(Scene, PcaNormalsPointUpOnFloorAndIntoTheRoomOnWalls) {
    auto cloud = make_cloud(fixtures::small_room());
    auto s = make_scene(cloud.get());
    double n[3];
    mean_normal_at_height(s.get(), 0.05, 0.01, n); // the floor's voxel layer
    EXPECT_GT(n[2], 0.85) << n[0] << " " << n[1] << " " << n[2];
    afm_scene_info_t in = info_of(s.get());
    const float *nv = afm_scene_normals(s.get());
    double table[3] = {2.0, 1.5, 0.76};
    int t[3];
    ASSERT_EQ(afm_scene_voxel_of(s.get(), table, t), AFM_OK);
    EXPECT_GT(nv[3 * idx(in, t[0], t[1], t[2]) + 2], 0.9f);

    // Wall at x = 0 faces +x, wall at x = 4 faces −x (at mid height).
    double q0[3] = {0.01, 1.5, 1.25}, q1[3] = {3.99, 1.5, 1.25};
    int a[3], b[3];
    ASSERT_EQ(afm_scene_voxel_of(s.get(), q0, a), AFM_OK);
    ASSERT_EQ(afm_scene_voxel_of(s.get(), q1, b), AFM_OK);
    EXPECT_GT(nv[3 * idx(in, a[0], a[1], a[2])], 0.9f);
    EXPECT_LT(nv[3 * idx(in, b[0], b[1], b[2])], -0.9f);
    EXPECT_EQ(in.normals_from_cloud, 0);
}

TEST(Scene, ThreadCountChangesNoBitOfTheScene) {
    std::vector<float> xyz = fixtures::small_room();
    fixtures::add_box(xyz, 0.32, 0.32, 0.02, 0.58, 0.58, 0.46, 0.02);
    auto cloud = make_cloud(xyz);
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    p.nthreads = 1;
    afm_scene_t *one = afm_scene_create(cloud.get(), &p);
    ASSERT_NE(one, nullptr) << afm_error_detail();
    const afm_scene_info_t in = info_of(one);
    const size_t n = size_t(in.nx) * in.ny * in.nz;
    for (int threads : {2, 3, 7}) {
        p.nthreads = threads;
        afm_scene_t *other = afm_scene_create(cloud.get(), &p);
        ASSERT_NE(other, nullptr) << afm_error_detail();
        EXPECT_EQ(std::memcmp(afm_scene_normals(one), afm_scene_normals(other), 3 * n * sizeof(float)), 0) << threads;
        EXPECT_EQ(std::memcmp(afm_scene_distance(one), afm_scene_distance(other), n * sizeof(float)), 0) << threads;
        EXPECT_EQ(std::memcmp(afm_scene_occupancy(one), afm_scene_occupancy(other), n), 0) << threads;
        afm_scene_destroy(other);
    }
    afm_scene_destroy(one);
}

TEST(Scene, SensorOriginOrientsNormals) {
    // A horizontal plane seen from below: normals must point down.
    std::vector<float> xyz;
    const double lo[2] = {0, 0}, hi[2] = {1, 1};
    fixtures::add_plane(xyz, 2, 1.0, lo, hi, 0.02);
    auto cloud = make_cloud(xyz);
    const double below[3] = {0.5, 0.5, -1.0};
    ASSERT_EQ(afm_cloud_set_sensor_origin(cloud.get(), below), AFM_OK);
    auto s = make_scene(cloud.get());
    double n[3];
    mean_normal_at_height(s.get(), 1.05, 0.06, n);
    EXPECT_LT(n[2], -0.9);
}

TEST(Scene, GivenNormalsAreAveragedPerVoxel) {
    // Two points in one voxel with normals +z and +x: the voxel holds their mean.
    std::vector<float> xyz = {0.01f, 0.01f, 0.01f, 0.02f, 0.02f, 0.02f};
    std::vector<float> nrm = {0, 0, 1, 1, 0, 0};
    auto cloud = make_cloud(xyz, &nrm);
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    p.floor_z = 0;
    fixtures::Scene s(afm_scene_create(cloud.get(), &p));
    ASSERT_NE(s, nullptr) << afm_error_detail();
    afm_scene_info_t in = info_of(s.get());
    EXPECT_EQ(in.normals_from_cloud, 1);
    double q[3] = {0.015, 0.015, 0.015};
    int ijk[3];
    ASSERT_EQ(afm_scene_voxel_of(s.get(), q, ijk), AFM_OK);
    const float *n = afm_scene_normals(s.get()) + 3 * idx(in, ijk[0], ijk[1], ijk[2]);
    EXPECT_FLOAT_EQ(n[0], 0.5f);
    EXPECT_FLOAT_EQ(n[1], 0.0f);
    EXPECT_FLOAT_EQ(n[2], 0.5f);
}

TEST(Scene, FloorIsTheLowestLargeUpwardSurface) {
    // Floor at z = -0.37 partly covered, and a larger desk area above it.
    std::vector<float> xyz;
    const double f_lo[2] = {0, 0}, f_hi[2] = {3, 1};
    fixtures::add_plane(xyz, 2, -0.37, f_lo, f_hi, 0.02);
    const double d_lo[2] = {0, 1.2}, d_hi[2] = {3, 3.2};
    fixtures::add_plane(xyz, 2, 0.38, d_lo, d_hi, 0.02);
    // Noise below the floor: a few scattered points.
    for (int i = 0; i < 20; ++i)
        xyz.insert(xyz.end(), {0.1f * i, 0.5f, -0.9f});
    auto cloud = make_cloud(xyz);
    auto s = make_scene(cloud.get());
    afm_scene_info_t in = info_of(s.get());
    EXPECT_EQ(in.floor_estimated, 1);
    EXPECT_NEAR(in.floor_z, -0.37, 0.01);
}

TEST(Scene, DistanceIsEuclideanToNearestOccupiedVoxel) {
    // Three points; brute-force the DT over the whole grid.
    std::vector<float> xyz = {0.05f, 0.05f, 0.05f, 0.73f, 0.21f, 0.44f, 0.3f, 0.9f, 0.12f};
    auto cloud = make_cloud(xyz);
    auto s = make_scene(cloud.get(), 0.1, 0.3);
    afm_scene_info_t in = info_of(s.get());
    const uint8_t *occ = afm_scene_occupancy(s.get());
    const float *dt = afm_scene_distance(s.get());
    std::vector<std::array<int, 3>> occupied;
    for (int k = 0; k < in.nz; ++k)
        for (int j = 0; j < in.ny; ++j)
            for (int i = 0; i < in.nx; ++i)
                if (occ[idx(in, i, j, k)])
                    occupied.push_back({i, j, k});
    ASSERT_EQ(occupied.size(), 3u);
    for (int k = 0; k < in.nz; ++k)
        for (int j = 0; j < in.ny; ++j)
            for (int i = 0; i < in.nx; ++i) {
                double best = 1e30;
                for (auto &o : occupied)
                    best = std::min(best, std::sqrt(double((i - o[0]) * (i - o[0]) + (j - o[1]) * (j - o[1]) +
                                                           (k - o[2]) * (k - o[2]))));
                ASSERT_NEAR(dt[idx(in, i, j, k)], best * 0.1, 1e-5) << i << " " << j << " " << k;
            }
}

namespace {

// Every bit a scene exposes: its facts, occupancy, normals and distances.
void expect_same_scene(const afm_scene_t *a, const afm_scene_t *b, const std::string &what) {
    const afm_scene_info_t ia = info_of(a), ib = info_of(b);
    ASSERT_EQ(std::memcmp(&ia, &ib, sizeof ia), 0) << what;
    const size_t n = size_t(ia.nx) * ia.ny * ia.nz;
    EXPECT_EQ(std::memcmp(afm_scene_occupancy(a), afm_scene_occupancy(b), n), 0) << what;
    EXPECT_EQ(std::memcmp(afm_scene_normals(a), afm_scene_normals(b), 3 * n * sizeof(float)), 0) << what;
    EXPECT_EQ(std::memcmp(afm_scene_distance(a), afm_scene_distance(b), n * sizeof(float)), 0) << what;
}

} // namespace

// A builder's scenes are afm_scene_create's, bit for bit, while the cloud
// changes as a robot's map does: points appear (a box), go (a patch of
// wall), move by less than a fine cell, and come back; the box's own
// points make some fine cells denser. Only a few PCAs are computed again,
// and none for the same cloud twice.
TEST(SceneBuilder, EveryBuildIsTheSceneCreatedAfreshAndOnlyChangesAreComputedAgain) {
    const std::vector<float> room = fixtures::small_room();
    std::vector<float> with_box = room;
    fixtures::add_box(with_box, 1.32, 1.12, 0.02, 1.58, 1.38, 0.46, 0.02);
    std::vector<float> without_patch; // a 30 cm square of the x = 0.02 wall gone
    for (size_t i = 0; i < room.size(); i += 3)
        if (!(room[i] < 0.05f && room[i + 1] > 1.0f && room[i + 1] < 1.3f && room[i + 2] > 1.0f && room[i + 2] < 1.3f))
            without_patch.insert(without_patch.end(), &room[i], &room[i] + 3);
    std::vector<float> nudged = room; // a patch of floor moved 4 mm: other moments, mostly the same fine cells
    for (size_t i = 0; i < nudged.size(); i += 3)
        if (nudged[i] > 2.11f && nudged[i] < 2.39f && nudged[i + 1] > 1.11f && nudged[i + 1] < 1.39f &&
            nudged[i + 2] < 0.05f)
            nudged[i] += 0.004f;
    const std::vector<std::pair<const char *, const std::vector<float> *>> steps = {
        {"room", &room},       {"room again", &room}, {"box", &with_box}, {"patch gone", &without_patch},
        {"nudged", &nudged}, {"room back", &room},
    };
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    afm_scene_builder_t *b = afm_scene_builder_create(&p);
    ASSERT_NE(b, nullptr);
    size_t fine_cells = 0;
    for (const auto &step : steps) {
        auto cloud = make_cloud(*step.second);
        fixtures::Scene fresh(afm_scene_create(cloud.get(), &p));
        fixtures::Scene built(afm_scene_builder_build(b, cloud.get()));
        ASSERT_TRUE(fresh && built) << step.first << ": " << afm_error_detail();
        expect_same_scene(fresh.get(), built.get(), step.first);
        size_t computed = 0, reused = 0;
        afm_scene_builder_counts(b, &computed, &reused);
        const std::string name = step.first;
        if (name == "room") {
            EXPECT_EQ(reused, 0u);
            fine_cells = computed;
        } else if (name == "room again") {
            EXPECT_EQ(computed, 0u);
            EXPECT_EQ(reused, fine_cells);
        } else {
            EXPECT_GT(computed, 0u) << name;
            EXPECT_GT(reused, computed) << name; // a change here and there, most kept
        }
    }
    afm_scene_builder_destroy(b);
}

// A cloud with normals, one with a sensor origin, a grid that grows, a
// failed build and another resolution: still afm_scene_create's scenes.
TEST(SceneBuilder, OtherCloudsGridsAndFailuresStillGiveTheFreshScene) {
    std::vector<float> room = fixtures::small_room();
    std::vector<float> normals(room.size(), 0.0f);
    for (size_t i = 2; i < normals.size(); i += 3)
        normals[i] = 1.0f;
    std::vector<float> bigger = room;
    const double lo[2] = {0.02, 0.02}, hi[2] = {2.0, 2.0};
    fixtures::add_plane(bigger, 2, 0.02, lo, hi, 0.02);
    for (size_t i = 0; i < bigger.size(); i += 3)
        bigger[i] += 0.5f; // the whole room moved: another grid
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    afm_scene_builder_t *b = afm_scene_builder_create(&p);
    ASSERT_NE(b, nullptr);
    auto plain = make_cloud(room), with_normals = make_cloud(room, &normals), moved = make_cloud(bigger);
    auto seen = make_cloud(room);
    const double origin[3] = {2.0, 1.5, 1.2};
    ASSERT_EQ(afm_cloud_set_sensor_origin(seen.get(), origin), AFM_OK);
    const std::vector<float> one = {1, 1, 1};
    auto tiny = make_cloud(one);
    afm_scene_params_t strict = p;
    strict.min_points = 5; // the one point makes no voxel: the build fails
    afm_scene_builder_t *fails = afm_scene_builder_create(&strict);
    ASSERT_NE(fails, nullptr);
    EXPECT_EQ(afm_scene_builder_build(fails, tiny.get()), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("min_points"), std::string::npos);
    afm_scene_builder_destroy(fails);
    for (const auto &c : {&plain, &with_normals, &plain, &seen, &moved, &plain}) {
        fixtures::Scene fresh(afm_scene_create(c->get(), &p));
        fixtures::Scene built(afm_scene_builder_build(b, c->get()));
        ASSERT_TRUE(fresh && built) << afm_error_detail();
        expect_same_scene(fresh.get(), built.get(), "cloud of " + std::to_string(afm_cloud_size(c->get())));
        EXPECT_EQ(afm_scene_builder_build(b, nullptr), nullptr); // refused, and the builder goes on
    }
    afm_scene_builder_destroy(b);
    afm_scene_builder_destroy(nullptr);
    EXPECT_EQ(afm_scene_builder_build(nullptr, plain.get()), nullptr);
}

TEST(Scene, RefusesBadInput) {
    std::vector<float> xyz = {0, 0, 0, 1, 1, 1};
    auto cloud = make_cloud(xyz);
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    EXPECT_EQ(afm_scene_create(nullptr, &p), nullptr);
    p.resolution = 0;
    EXPECT_EQ(afm_scene_create(cloud.get(), &p), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("resolution"), std::string::npos);
    afm_scene_params_default(&p);
    p.max_voxels = 1000;
    EXPECT_EQ(afm_scene_create(cloud.get(), &p), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("max_voxels"), std::string::npos);
    afm_scene_params_default(&p);
    p.floor_z = INFINITY;
    EXPECT_EQ(afm_scene_create(cloud.get(), &p), nullptr);
    afm_scene_destroy(nullptr);
}

// The real ScanNet reconstruction (a room with a table and chairs, z up,
// metres): it must load, voxelise, and have its floor where the floor is.
TEST(SceneScanNet, LoadsVoxelisesAndFindsTheFloor) {
    const char *env = std::getenv("AFM_SHARED_DATA");
    std::string dir = env ? env : "../shared/data";
    std::string path = dir + "/scannet-scene0470_00/scene0470_00_vh_clean_2.ply";
    if (!std::ifstream(path).good())
        GTEST_SKIP() << "ScanNet scan not found at " << path << " (set AFM_SHARED_DATA)";
    afm_cloud_t *raw = nullptr;
    ASSERT_EQ(afm_cloud_load(path.c_str(), AFM_FORMAT_AUTO, nullptr, &raw), AFM_OK) << afm_error_detail();
    fixtures::Cloud cloud(raw);
    ASSERT_NE(afm_cloud_normals(cloud.get()), nullptr); // mesh samples keep face normals
    auto s = make_scene(cloud.get());
    afm_scene_info_t in = info_of(s.get());
    for (int a = 0; a < 2; ++a) {
        double extent = in.bounds_max[a] - in.bounds_min[a];
        EXPECT_GT(extent, 2.0);
        EXPECT_LT(extent, 12.0);
    }
    // The floor is the lowest large upward surface: near the bottom of the
    // scan, well below the table top.
    EXPECT_LT(in.floor_z - in.bounds_min[2], 0.25);
    EXPECT_GE(in.floor_z, in.bounds_min[2] - 1e-6);
    // About 10 m² of floor and 13 m of walls scanned up to 1.4 m, at 0.1 m.
    EXPECT_GT(in.n_occupied, 2000u);
    double n[3];
    mean_normal_at_height(s.get(), in.floor_z, in.resolution / 2, n); // the voxel layer holding the floor
    EXPECT_GT(n[2], 0.6) << "floor voxels should face up: " << n[0] << " " << n[1] << " " << n[2];
}
