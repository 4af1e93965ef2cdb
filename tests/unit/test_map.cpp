// The affordance map against its definitions: every cell of the volume is the
// max over z of the per-pose scores through the feature iterator, bit for
// bit, for any thread count; a region update equals a full recompute; the
// positives and the skeleton map follow their rules; and every file reads
// back.
#include "afm/map.h"
#include "afm/render.h"
#include "afm/score.h"

#include "map/map_impl.h"
#include "map_fixtures.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace map_fixtures;

namespace {

std::string temp_dir(const char *name) {
    std::string d = ::testing::TempDir() + "afm-map-" + name + "-" + std::to_string(::getpid());
    return d;
}

std::string slurp(const std::string &path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

} // namespace

// Thesis §3.4.2: the map holds, per (x, y, θ), the best score over z. The
// oracle scores each pose through its feature vector. With squares, the
// second affordance's layout holds squared features.
static void expect_volume_is_max_over_z(bool squares, const std::vector<float> &room = fixtures::small_room(),
                                        std::vector<int> levels = {3, 3}) {
    fixtures::Cloud cloud = fixtures::make_cloud(room);
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = model_with_positives(scene.get(), squares);
    Map map = infer(model.get(), scene.get());
    for (size_t a = 0; a < 2; ++a) {
        afm_model_affordance_t e;
        ASSERT_EQ(afm_model_get(model.get(), a, &e), AFM_OK);
        afm_pose_grid_t g;
        afm_pose_grid_default(&g);
        g.theta_steps = e.theta_steps;
        g.z_levels = e.z_levels;
        afm_pose_iter_t *it = afm_pose_iter_create(scene.get(), &e.skeleton, &e.layout, &g);
        ASSERT_NE(it, nullptr);
        int dims[4];
        afm_pose_iter_dims(it, dims, nullptr);
        EXPECT_EQ(dims[2], levels[a]) << "affordance " << a;
        int vd[3];
        const float *vol = afm_map_volume(map.get(), a, vd);
        ASSERT_EQ(vd[0], dims[0]);
        ASSERT_EQ(vd[1], dims[1]);
        ASSERT_EQ(vd[2], dims[3]);
        std::vector<float> x(static_cast<size_t>(e.layout.n_features));
        afm_grid_t score, theta, z, like;
        afm_map_layer(map.get(), a, AFM_MAP_SCORE, &score);
        afm_map_layer(map.get(), a, AFM_MAP_THETA, &theta);
        afm_map_layer(map.get(), a, AFM_MAP_Z, &z);
        afm_map_layer(map.get(), a, AFM_MAP_LIKELIHOOD, &like);
        size_t mismatches = 0, positives = 0;
        for (int iy = 0; iy < dims[1]; ++iy)
            for (int ix = 0; ix < dims[0]; ++ix) {
                float best = -INFINITY, best_theta = 0, best_z = 0;
                for (int t = 0; t < dims[3]; ++t) {
                    float m = -INFINITY, mz = 0;
                    afm_pose_t pose;
                    for (int iz = 0; iz < dims[2]; ++iz) {
                        const uint64_t i = ((static_cast<uint64_t>(iy) * dims[0] + ix) * dims[2] + iz) * dims[3] + t;
                        ASSERT_EQ(afm_pose_iter_get(it, i, &pose, x.data()), AFM_OK);
                        const float s = afm_score_features(e.weights, e.bias, x.data(), e.layout.n_features);
                        if (s > m) {
                            m = s;
                            mz = static_cast<float>(pose.z);
                        }
                    }
                    const float got = vol[(static_cast<size_t>(iy) * dims[0] + ix) * dims[3] + t];
                    mismatches += std::memcmp(&got, &m, sizeof m) != 0;
                    positives += m > e.threshold;
                    if (m > best) {
                        best = m;
                        best_theta = static_cast<float>(pose.theta);
                        best_z = mz;
                    }
                }
                const size_t c = static_cast<size_t>(iy) * dims[0] + ix;
                EXPECT_EQ(score.cells[c], best);
                EXPECT_EQ(theta.cells[c], best_theta);
                EXPECT_FLOAT_EQ(z.cells[c], best_z);
                EXPECT_FLOAT_EQ(like.cells[c], static_cast<float>(afm_model_probability(&e, best)));
            }
        EXPECT_EQ(mismatches, 0u) << "affordance " << a;
        const afm_map_skeleton_t *p;
        size_t n;
        ASSERT_EQ(afm_map_positives(map.get(), a, &p, &n), AFM_OK);
        EXPECT_EQ(n, positives);
        EXPECT_GT(n, 0u);
        for (size_t i = 0; i < n; ++i)
            EXPECT_GT(p[i].score, e.threshold);
        afm_pose_iter_destroy(it);
    }
}

TEST(Map, VolumeIsTheMaxOverZOfEveryPoseScoredOneByOne) { expect_volume_is_max_over_z(false); }

TEST(Map, VolumeWithSquaredFeaturesIsTheMaxOverZOfEveryPose) { expect_volume_is_max_over_z(true); }

// With a bar stool, the upright seated affordance (the fixture's second,
// sitting-working) gets a fourth torso level, above a gap; the reclined one
// does not: the map is still the max over every level of each.
TEST(Map, VolumeIsTheMaxOverEveryLevelWithARaisedSeat) {
    expect_volume_is_max_over_z(false, fixtures::stool_room(), {3, 4});
}

TEST(Map, ThreadCountDoesNotChangeAnyBit) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = model_with_positives(scene.get());
    Map one = infer(model.get(), scene.get(), 1);
    for (int n : {2, 3, 7}) {
        Map other = infer(model.get(), scene.get(), n);
        expect_same_map(one.get(), other.get());
    }
}

// Greedy suppression, checked against its definition: kept skeletons are
// more than the radius apart, and every positive is within the radius of a
// kept one that scores at least as high.
TEST(Map, SkeletonMapIsGreedySuppressionOfThePositives) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = model_with_positives(scene.get());
    for (double r : {0.0, 0.3, 0.5, 1.2}) {
        Map map = infer(model.get(), scene.get(), 0, nullptr, nullptr, r);
        for (size_t a = 0; a < 2; ++a) {
            const afm_map_skeleton_t *p, *k;
            size_t np, nk;
            afm_map_positives(map.get(), a, &p, &np);
            afm_map_skeletons(map.get(), a, &k, &nk);
            ASSERT_GT(nk, 0u);
            for (size_t i = 0; i < nk; ++i)
                for (size_t j = i + 1; j < nk; ++j) {
                    EXPECT_GT(std::hypot(k[i].x - k[j].x, k[i].y - k[j].y), r);
                    EXPECT_GE(k[i].score, k[j].score);
                }
            for (size_t i = 0; i < np; ++i) {
                bool covered = false;
                for (size_t j = 0; j < nk && !covered; ++j)
                    covered = std::hypot(p[i].x - k[j].x, p[i].y - k[j].y) <= r && k[j].score >= p[i].score;
                EXPECT_TRUE(covered) << "positive " << i << " at r = " << r;
            }
        }
    }
}

TEST(Map, RegionIsABlockOfTheWholeMap) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = random_model({0.5f, 0.5f});
    Map whole = infer(model.get(), scene.get());
    const double lo[2] = {1.0, 0.8}, hi[2] = {2.0, 1.8};
    Map part = infer(model.get(), scene.get(), 0, lo, hi);
    afm_grid_t gw, gp;
    afm_map_layer(whole.get(), 0, AFM_MAP_SCORE, &gw);
    afm_map_layer(part.get(), 0, AFM_MAP_SCORE, &gp);
    EXPECT_EQ(gp.nx, 10); // voxel centres 1.05 … 1.95
    EXPECT_EQ(gp.ny, 10);
    const int ox = static_cast<int>(std::lround((gp.origin_x - gw.origin_x) / gw.resolution));
    const int oy = static_cast<int>(std::lround((gp.origin_y - gw.origin_y) / gw.resolution));
    for (int iy = 0; iy < gp.ny; ++iy)
        for (int ix = 0; ix < gp.nx; ++ix)
            EXPECT_EQ(gp.cells[iy * gp.nx + ix], gw.cells[(iy + oy) * gw.nx + ix + ox]);
    const double far_lo[2] = {50, 50}, far_hi[2] = {51, 51};
    afm_map_t *m = nullptr;
    EXPECT_EQ(afm_map_infer(model.get(), scene.get(), far_lo, far_hi, nullptr, &m), AFM_EEMPTY);
    EXPECT_EQ(m, nullptr);
}

// A chair-sized box appears inside a 1 m x 1 m square. Updating the map over
// the dirty region of every voxel whose distance changed gives the map a
// full recompute on the new scene gives, bit for bit.
TEST(Map, RegionUpdateEqualsFullRecompute) {
    std::vector<float> before = fixtures::small_room(), after = before;
    fixtures::add_box(after, 0.52, 0.42, 0.02, 1.08, 0.98, 0.46, 0.02);
    fixtures::Cloud c0 = fixtures::make_cloud(before), c1 = fixtures::make_cloud(after);
    fixtures::Scene s0 = fixtures::make_scene(c0.get()), s1 = fixtures::make_scene(c1.get());
    Model model = model_with_positives(s0.get());
    Map map = infer(model.get(), s0.get());
    // The bounding box of every voxel whose distance changed.
    afm_scene_info_t g;
    afm_scene_info(s0.get(), &g);
    const float *d0 = afm_scene_distance(s0.get()), *d1 = afm_scene_distance(s1.get());
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int z = 0; z < g.nz; ++z)
        for (int y = 0; y < g.ny; ++y)
            for (int x = 0; x < g.nx; ++x) {
                const size_t v = x + static_cast<size_t>(g.nx) * (y + static_cast<size_t>(g.ny) * z);
                if (d0[v] == d1[v] && afm_scene_occupancy(s0.get())[v] == afm_scene_occupancy(s1.get())[v])
                    continue;
                const double c[2] = {g.origin[0] + (x + 0.5) * g.resolution, g.origin[1] + (y + 0.5) * g.resolution};
                for (int a = 0; a < 2; ++a) {
                    lo[a] = std::min(lo[a], c[a]);
                    hi[a] = std::max(hi[a], c[a]);
                }
            }
    ASSERT_LT(lo[0], hi[0]);
    double rlo[2], rhi[2];
    ASSERT_EQ(afm_map_dirty_region(map.get(), lo, hi, rlo, rhi), AFM_OK);
    ASSERT_EQ(afm_map_update(map.get(), s1.get(), rlo, rhi), AFM_OK) << afm_error_detail();
    Map full = infer(model.get(), s1.get());
    expect_same_map(map.get(), full.get());
    // And the update did change something: the old map differs.
    Map old = infer(model.get(), s0.get());
    int d[3];
    const float *v_old = afm_map_volume(old.get(), 0, d), *v_new = afm_map_volume(full.get(), 0, d);
    EXPECT_FALSE(same_bits(v_old, v_new, static_cast<size_t>(d[0]) * d[1] * d[2]));
}

// The changed columns against a voxel-by-voxel comparison of the arrays.
TEST(Map, ChangedColumnsAreTheColumnsWhereAnyVoxelDiffers) {
    std::vector<float> before = fixtures::small_room(), after = before;
    fixtures::add_box(after, 0.52, 0.42, 0.02, 1.08, 0.98, 0.46, 0.02);
    fixtures::Cloud c0 = fixtures::make_cloud(before), c1 = fixtures::make_cloud(after);
    fixtures::Scene s0 = fixtures::make_scene(c0.get()), s1 = fixtures::make_scene(c1.get());
    afm_scene_info_t g;
    afm_scene_info(s0.get(), &g);
    std::vector<uint8_t> mask(size_t(g.nx) * g.ny, 7);
    size_t n = 0;
    ASSERT_EQ(afm_scene_changed_columns(s0.get(), s1.get(), mask.data(), &n), AFM_OK) << afm_error_detail();
    size_t want_n = 0;
    for (int y = 0; y < g.ny; ++y)
        for (int x = 0; x < g.nx; ++x) {
            bool differs = false;
            for (int z = 0; z < g.nz; ++z) {
                const size_t v = x + size_t(g.nx) * (y + size_t(g.ny) * z);
                differs = differs || afm_scene_occupancy(s0.get())[v] != afm_scene_occupancy(s1.get())[v] ||
                          afm_scene_distance(s0.get())[v] != afm_scene_distance(s1.get())[v] ||
                          std::memcmp(afm_scene_normals(s0.get()) + 3 * v, afm_scene_normals(s1.get()) + 3 * v,
                                      3 * sizeof(float)) != 0;
            }
            EXPECT_EQ(mask[size_t(y) * g.nx + x], differs ? 1 : 0) << x << ", " << y;
            want_n += differs;
        }
    EXPECT_EQ(n, want_n);
    EXPECT_GT(n, 0u);
    EXPECT_LT(n, mask.size());
    ASSERT_EQ(afm_scene_changed_columns(s0.get(), s0.get(), mask.data(), &n), AFM_OK);
    EXPECT_EQ(n, 0u);
    // Another grid, and NULLs, are refused with a detail.
    std::vector<float> bigger = before;
    fixtures::add_box(bigger, 4.5, 0.5, 0.02, 5.0, 1.0, 0.5, 0.02);
    fixtures::Cloud c2 = fixtures::make_cloud(bigger);
    fixtures::Scene s2 = fixtures::make_scene(c2.get());
    EXPECT_EQ(afm_scene_changed_columns(s0.get(), s2.get(), mask.data(), &n), AFM_EMISMATCH);
    EXPECT_NE(std::string(afm_error_detail()).find("grids differ"), std::string::npos);
    EXPECT_EQ(afm_scene_changed_columns(s0.get(), nullptr, mask.data(), &n), AFM_EINVAL);
    EXPECT_EQ(afm_scene_changed_columns(s0.get(), s1.get(), nullptr, &n), AFM_EINVAL);
}

// dirty_rects against brute force on random masks: the rectangles are
// disjoint, made of whole tiles, cover every column within reach of a
// change, and hold no tile without a change within reach.
TEST(Map, DirtyRectanglesCoverTheReachOfEveryChangeAndNoMore) {
    std::mt19937 rng(5);
    for (int trial = 0; trial < 300; ++trial) {
        const int nx = 1 + int(rng() % 40), ny = 1 + int(rng() % 40), reach = int(rng() % 7), tile = 1 + int(rng() % 9);
        const double density = (rng() % 4 == 0) ? 0.2 : 0.01;
        std::vector<uint8_t> mask(size_t(nx) * ny, 0);
        for (uint8_t &m : mask)
            m = std::uniform_real_distribution<double>(0, 1)(rng) < density;
        const auto rects = afm::map::dirty_rects(mask.data(), nx, ny, reach, tile);
        std::vector<int> cover(mask.size(), 0);
        for (const auto &r : rects) {
            ASSERT_LE(0, r.x0);
            ASSERT_LE(r.x0, r.x1);
            ASSERT_LT(r.x1, nx);
            ASSERT_LE(0, r.y0);
            ASSERT_LE(r.y0, r.y1);
            ASSERT_LT(r.y1, ny);
            EXPECT_EQ(r.x0 % tile, 0);
            EXPECT_EQ(r.y0 % tile, 0);
            EXPECT_TRUE((r.x1 + 1) % tile == 0 || r.x1 == nx - 1);
            EXPECT_TRUE((r.y1 + 1) % tile == 0 || r.y1 == ny - 1);
            for (int y = r.y0; y <= r.y1; ++y)
                for (int x = r.x0; x <= r.x1; ++x)
                    ++cover[size_t(y) * nx + x];
        }
        auto near_change = [&](int x0, int y0, int x1, int y1) { // any change within reach of the box
            for (int y = std::max(0, y0 - reach); y <= std::min(ny - 1, y1 + reach); ++y)
                for (int x = std::max(0, x0 - reach); x <= std::min(nx - 1, x1 + reach); ++x)
                    if (mask[size_t(y) * nx + x])
                        return true;
            return false;
        };
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x) {
                const int c = cover[size_t(y) * nx + x];
                ASSERT_LE(c, 1) << "trial " << trial << ": rectangles overlap at " << x << ", " << y;
                if (near_change(x, y, x, y)) {
                    ASSERT_EQ(c, 1) << "trial " << trial << ": " << x << ", " << y << " is within reach of a change";
                }
            }
        for (int ty = 0; ty * tile < ny; ++ty)
            for (int tx = 0; tx * tile < nx; ++tx) {
                const int x0 = tx * tile, y0 = ty * tile;
                const int x1 = std::min(nx, x0 + tile) - 1, y1 = std::min(ny, y0 + tile) - 1;
                if (cover[size_t(y0) * nx + x0]) {
                    EXPECT_TRUE(near_change(x0, y0, x1, y1)) << "trial " << trial << ": tile " << tx << ", " << ty;
                }
            }
    }
}

// Changes in two far corners: the update by columns rescores two patches,
// not the box around both, and still equals a full recompute bit for bit.
TEST(Map, ColumnUpdateOfScatteredChangesEqualsFullRecompute) {
    std::vector<float> before = fixtures::small_room(), after = before;
    fixtures::add_box(after, 0.32, 0.32, 0.02, 0.58, 0.58, 0.46, 0.02);
    fixtures::add_box(after, 3.02, 2.42, 0.02, 3.28, 2.68, 0.46, 0.02);
    fixtures::Cloud c0 = fixtures::make_cloud(before), c1 = fixtures::make_cloud(after);
    fixtures::Scene s0 = fixtures::make_scene(c0.get()), s1 = fixtures::make_scene(c1.get());
    Model model = model_with_positives(s0.get());
    Map map = infer(model.get(), s0.get());
    afm_scene_info_t g;
    afm_scene_info(s0.get(), &g);
    std::vector<uint8_t> mask(size_t(g.nx) * g.ny);
    ASSERT_EQ(afm_scene_changed_columns(s0.get(), s1.get(), mask.data(), nullptr), AFM_OK);
    size_t rescored = 0;
    ASSERT_EQ(afm_map_update_columns(map.get(), s1.get(), mask.data(), &rescored), AFM_OK) << afm_error_detail();
    Map full = infer(model.get(), s1.get());
    expect_same_map(map.get(), full.get());
    afm_grid_t l;
    afm_map_layer(map.get(), 0, AFM_MAP_LIKELIHOOD, &l);
    EXPECT_GT(rescored, 0u);
    EXPECT_LT(rescored, size_t(l.nx) * l.ny) << "two corners should not rescore the whole room";
    // Nothing changed: nothing rescored, the map stands.
    std::fill(mask.begin(), mask.end(), uint8_t(0));
    ASSERT_EQ(afm_map_update_columns(map.get(), s1.get(), mask.data(), &rescored), AFM_OK);
    EXPECT_EQ(rescored, 0u);
    expect_same_map(map.get(), full.get());
    // Every column marked: the whole map, as afm_map_update over everything.
    std::fill(mask.begin(), mask.end(), uint8_t(1));
    Map again = infer(model.get(), s0.get());
    ASSERT_EQ(afm_map_update_columns(again.get(), s1.get(), mask.data(), &rescored), AFM_OK);
    EXPECT_EQ(rescored, size_t(l.nx) * l.ny);
    expect_same_map(again.get(), full.get());
    EXPECT_EQ(afm_map_update_columns(map.get(), s1.get(), nullptr, &rescored), AFM_EINVAL);
}

// The scene's extent (its points' bounding box, which a map of the whole
// scene covers) can move by less than a voxel on the same grid: then an
// update in place would keep the old extent where a fresh inference takes
// the new one, so it is refused and the caller infers anew.
TEST(Map, UpdateRefusesAMovedExtentOnTheSameGrid) {
    // A floor to x = 3.92 and a table; then a box to x = 3.97, past the
    // column centre at 3.95 but not past the grid's last voxel.
    std::vector<float> before;
    const double f_lo[2] = {0.02, 0.02}, f_hi[2] = {3.92, 2.98};
    fixtures::add_plane(before, 2, 0.02, f_lo, f_hi, 0.02);
    fixtures::add_box(before, 1.02, 1.02, 0.02, 2.58, 1.78, 0.76, 0.02);
    std::vector<float> after = before;
    fixtures::add_box(after, 3.93, 1.42, 0.02, 3.97, 1.58, 0.46, 0.01);
    fixtures::Cloud c0 = fixtures::make_cloud(before), c1 = fixtures::make_cloud(after);
    fixtures::Scene s0 = fixtures::make_scene(c0.get()), s1 = fixtures::make_scene(c1.get());
    afm_scene_info_t g0, g1;
    afm_scene_info(s0.get(), &g0);
    afm_scene_info(s1.get(), &g1);
    ASSERT_EQ(g0.nx, g1.nx);
    ASSERT_EQ(g0.ny, g1.ny);
    ASSERT_EQ(g0.origin[0], g1.origin[0]);
    ASSERT_LT(g0.bounds_max[0], 3.95);
    ASSERT_GT(g1.bounds_max[0], 3.95);
    Model model = random_model({0.5f, 0.5f});
    Map map = infer(model.get(), s0.get()), copy = infer(model.get(), s0.get());
    std::vector<uint8_t> mask(size_t(g0.nx) * g0.ny, 1);
    EXPECT_EQ(afm_map_update_columns(map.get(), s1.get(), mask.data(), nullptr), AFM_EMISMATCH);
    EXPECT_NE(std::string(afm_error_detail()).find("extent"), std::string::npos) << afm_error_detail();
    const double lo[2] = {-100, -100}, hi[2] = {100, 100};
    EXPECT_EQ(afm_map_update(map.get(), s1.get(), lo, hi), AFM_EMISMATCH);
    expect_same_map(map.get(), copy.get());
    // A map of a region keeps its region: the update is fine there.
    const double rlo[2] = {0.5, 0.5}, rhi[2] = {2.5, 2.5};
    afm_map_t *m = nullptr;
    ASSERT_EQ(afm_map_infer(model.get(), s0.get(), rlo, rhi, nullptr, &m), AFM_OK) << afm_error_detail();
    Map region(m);
    EXPECT_EQ(afm_map_update(region.get(), s1.get(), lo, hi), AFM_OK) << afm_error_detail();
}

// A rectangle reaching past the map on every side rescores every pose,
// the border rows and columns included.
TEST(Map, UpdateBeyondTheEdgesEqualsFullRecompute) {
    std::vector<float> before = fixtures::small_room(), after = before;
    fixtures::add_box(after, 2.92, 2.22, 0.02, 3.48, 2.78, 0.46, 0.02); // near the +x, +y corner
    fixtures::Cloud c0 = fixtures::make_cloud(before), c1 = fixtures::make_cloud(after);
    fixtures::Scene s0 = fixtures::make_scene(c0.get()), s1 = fixtures::make_scene(c1.get());
    Model model = random_model({0.5f, 0.5f});
    Map map = infer(model.get(), s0.get());
    const double lo[2] = {-100, -100}, hi[2] = {100, 100};
    ASSERT_EQ(afm_map_update(map.get(), s1.get(), lo, hi), AFM_OK) << afm_error_detail();
    Map full = infer(model.get(), s1.get());
    expect_same_map(map.get(), full.get());
}

TEST(Map, UpdateRefusesAnotherGridAndLeavesTheMap) {
    std::vector<float> room = fixtures::small_room(), bigger = room;
    fixtures::add_box(bigger, 4.5, 0.5, 0.02, 5.0, 1.0, 0.5, 0.02); // outside: the grid grows
    fixtures::Cloud c0 = fixtures::make_cloud(room), c1 = fixtures::make_cloud(bigger);
    fixtures::Scene s0 = fixtures::make_scene(c0.get()), s1 = fixtures::make_scene(c1.get());
    Model model = random_model({0.5f, 0.5f});
    Map map = infer(model.get(), s0.get()), copy = infer(model.get(), s0.get());
    const double lo[2] = {0, 0}, hi[2] = {1, 1};
    EXPECT_EQ(afm_map_update(map.get(), s1.get(), lo, hi), AFM_EMISMATCH);
    EXPECT_NE(std::string(afm_error_detail()).find("grid"), std::string::npos);
    expect_same_map(map.get(), copy.get());
    const double bad_lo[2] = {1, 0}, bad_hi[2] = {0, 1};
    EXPECT_EQ(afm_map_update(map.get(), s0.get(), bad_lo, bad_hi), AFM_EINVAL);
    const double nan_lo[2] = {NAN, 0};
    EXPECT_EQ(afm_map_update(map.get(), s0.get(), nan_lo, hi), AFM_EINVAL);
}

TEST(Map, BadArgumentsAreRefusedWithADetail) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = random_model({0.5f});
    afm_map_t *m = nullptr;
    EXPECT_EQ(afm_map_infer(nullptr, scene.get(), nullptr, nullptr, nullptr, &m), AFM_EINVAL);
    EXPECT_EQ(afm_map_infer(model.get(), nullptr, nullptr, nullptr, nullptr, &m), AFM_EINVAL);
    afm_map_params_t p;
    afm_map_params_default(&p);
    p.nms_radius = -1;
    EXPECT_EQ(afm_map_infer(model.get(), scene.get(), nullptr, nullptr, &p, &m), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("nms_radius"), std::string::npos);
    const double lo[2] = {0, 0};
    EXPECT_EQ(afm_map_infer(model.get(), scene.get(), lo, nullptr, nullptr, &m), AFM_EINVAL);
    Model empty(afm_model_create());
    EXPECT_EQ(afm_map_infer(empty.get(), scene.get(), nullptr, nullptr, nullptr, &m), AFM_EINVAL);
    EXPECT_EQ(m, nullptr);
    Map map = infer(model.get(), scene.get());
    afm_grid_t g;
    EXPECT_EQ(afm_map_layer(map.get(), 1, AFM_MAP_SCORE, &g), AFM_EINVAL);
    EXPECT_EQ(afm_map_layer(map.get(), 0, AFM_MAP_LAYER_COUNT, &g), AFM_EINVAL);
    EXPECT_EQ(afm_map_volume(map.get(), 5, nullptr), nullptr);
    EXPECT_EQ(afm_map_name(map.get(), 1), nullptr);
}

TEST(Map, FilesReadBackExactly) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = model_with_positives(scene.get());
    Map map = infer(model.get(), scene.get());
    const std::string dir = temp_dir("files");
    ASSERT_EQ(afm_map_save(map.get(), dir.c_str()), AFM_OK) << afm_error_detail();
    for (size_t a = 0; a < afm_map_count(map.get()); ++a) {
        const std::string name = afm_map_name(map.get(), a);
        char got_name[64];
        afm_grid_t g[AFM_MAP_LAYER_COUNT];
        ASSERT_EQ(afm_map_grid_load((dir + "/" + name + ".grid").c_str(), got_name, g), AFM_OK) << afm_error_detail();
        EXPECT_EQ(name, got_name);
        for (int k = 0; k < AFM_MAP_LAYER_COUNT; ++k) {
            afm_grid_t want;
            afm_map_layer(map.get(), a, k, &want);
            EXPECT_EQ(g[k].nx, want.nx);
            EXPECT_EQ(g[k].ny, want.ny);
            EXPECT_EQ(g[k].origin_x, want.origin_x);
            EXPECT_EQ(g[k].origin_y, want.origin_y);
            EXPECT_EQ(g[k].resolution, want.resolution);
            EXPECT_TRUE(same_bits(g[k].cells, want.cells, static_cast<size_t>(want.nx) * want.ny));
        }
        // The 16-bit PNG: +y up, P scaled to 0..65535.
        cv::Mat png = cv::imread(dir + "/" + name + "-likelihood.png", cv::IMREAD_UNCHANGED);
        ASSERT_FALSE(png.empty());
        EXPECT_EQ(png.type(), CV_16UC1);
        ASSERT_EQ(png.cols, g[0].nx);
        ASSERT_EQ(png.rows, g[0].ny);
        for (int iy = 0; iy < g[0].ny; ++iy)
            for (int ix = 0; ix < g[0].nx; ++ix)
                ASSERT_EQ(png.at<uint16_t>(g[0].ny - 1 - iy, ix),
                          std::lround(g[0].cells[iy * g[0].nx + ix] * 65535.0));
        for (auto &k : g)
            afm_grid_free(&k);
        // skeletons.json
        const afm_map_skeleton_t *want;
        size_t nwant, ngot;
        afm_map_skeletons(map.get(), a, &want, &nwant);
        afm_map_skeleton_t *got = nullptr;
        ASSERT_EQ(afm_map_skeletons_load((dir + "/skeletons.json").c_str(), name.c_str(), &got, &ngot), AFM_OK)
            << afm_error_detail();
        ASSERT_EQ(ngot, nwant);
        EXPECT_EQ(std::memcmp(got, want, nwant * sizeof *got), 0);
        std::free(got);
    }
    afm_map_skeleton_t *none = nullptr;
    size_t n;
    EXPECT_EQ(afm_map_skeletons_load((dir + "/skeletons.json").c_str(), "flying", &none, &n), AFM_ENOTFOUND);
}

TEST(Map, CorruptOrTruncatedGridsAreRefused) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = random_model({0.5f});
    Map map = infer(model.get(), scene.get());
    const std::string dir = temp_dir("corrupt");
    ASSERT_EQ(afm_map_save(map.get(), dir.c_str()), AFM_OK);
    const std::string bytes = slurp(dir + "/" + afm_map_name(map.get(), 0) + ".grid");
    char name[64];
    afm_grid_t g[AFM_MAP_LAYER_COUNT];
    ASSERT_EQ(afm_map_grid_parse(bytes.data(), bytes.size(), "ok", name, g), AFM_OK);
    for (auto &k : g)
        afm_grid_free(&k);
    std::string flipped = bytes;
    flipped[flipped.size() / 2] ^= 0x10;
    EXPECT_EQ(afm_map_grid_parse(flipped.data(), flipped.size(), "flipped", name, g), AFM_EFORMAT);
    EXPECT_NE(std::string(afm_error_detail()).find("checksum"), std::string::npos);
    for (size_t cut : {size_t{0}, size_t{5}, size_t{30}, bytes.size() - 1})
        EXPECT_EQ(afm_map_grid_parse(bytes.data(), cut, "cut", name, g), AFM_EFORMAT) << cut;
    EXPECT_EQ(afm_map_grid_load((dir + "/missing.grid").c_str(), name, g), AFM_EIO);
}

TEST(Map, PlyHoldsEveryJointAndLimbWithTheScan) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = model_with_positives(scene.get());
    Map map = infer(model.get(), scene.get());
    size_t skeletons = 0;
    for (size_t a = 0; a < afm_map_count(map.get()); ++a) {
        const afm_map_skeleton_t *s;
        size_t n;
        afm_map_skeletons(map.get(), a, &s, &n);
        skeletons += n;
    }
    ASSERT_GT(skeletons, 0u);
    const std::string path = temp_dir("ply") + ".ply";
    ASSERT_EQ(afm_map_save_ply(map.get(), cloud.get(), path.c_str()), AFM_OK);
    const std::string bytes = slurp(path);
    const size_t verts = afm_cloud_size(cloud.get()) + skeletons * AFM_JOINT_COUNT, edges = skeletons * AFM_BONE_COUNT;
    EXPECT_NE(bytes.find("element vertex " + std::to_string(verts) + "\n"), std::string::npos);
    EXPECT_NE(bytes.find("element edge " + std::to_string(edges) + "\n"), std::string::npos);
    const size_t body = bytes.find("end_header\n") + 11;
    EXPECT_EQ(bytes.size() - body, verts * 15 + edges * 11);
    // afm's own reader takes it back as a cloud (edges skipped).
    afm_cloud_t *back = nullptr;
    ASSERT_EQ(afm_cloud_load(path.c_str(), AFM_FORMAT_AUTO, nullptr, &back), AFM_OK) << afm_error_detail();
    EXPECT_EQ(afm_cloud_size(back), verts);
    afm_cloud_destroy(back);
    std::remove(path.c_str());
}

TEST(Map, PicturesAreDrawnForEveryView) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = model_with_positives(scene.get());
    Map map = infer(model.get(), scene.get());
    const std::string base = temp_dir("pictures");
    for (int view : {AFM_MAP_VIEW_SKELETONS, AFM_MAP_VIEW_SCORE, AFM_MAP_VIEW_LIKELIHOOD}) {
        const std::string path = base + std::to_string(view) + ".png";
        ASSERT_EQ(afm_render_map_png(scene.get(), map.get(), 1, view, nullptr, path.c_str()), AFM_OK)
            << afm_error_detail();
        cv::Mat img = cv::imread(path);
        EXPECT_GT(img.cols, 240);
        EXPECT_GT(img.rows, 180);
        std::remove(path.c_str());
    }
    EXPECT_EQ(afm_render_map_png(scene.get(), map.get(), -1, AFM_MAP_VIEW_SCORE, nullptr, "x.png"), AFM_EINVAL);
    EXPECT_EQ(afm_render_map_png(scene.get(), map.get(), 2, AFM_MAP_VIEW_SKELETONS, nullptr, "x.png"), AFM_EINVAL);
    EXPECT_EQ(afm_render_map_png(scene.get(), map.get(), 0, 7, nullptr, "x.png"), AFM_EINVAL);
}

// The 3D check: a standing skeleton whose head and chest are inside a wall
// collides; the same skeleton in the middle of the room does not.
TEST(Map, CollisionCheckFlagsABodyThroughAWall) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    afm::map::Layer L;
    ASSERT_EQ(afm_skeleton_builtin_by_name("standing-working", &L.model.skeleton), AFM_OK);
    const float z = static_cast<float>(0.02 + L.model.skeleton.torso_height);
    L.skeletons.push_back({0.02f, 1.5f, z, 0.0f, 1, 0.9f, 0}); // torso on the wall x = 0.02
    L.skeletons.push_back({2.0f, 0.6f, z, 0.0f, 1, 0.9f, 0});  // free floor
    afm_map_params_t p;
    afm_map_params_default(&p);
    p.check_collisions = 1;
    afm::map::check_collisions(L, p, scene.get());
    ASSERT_EQ(L.skeletons.size(), 2u);
    EXPECT_EQ(L.skeletons[0].collides, 1);
    EXPECT_EQ(L.skeletons[1].collides, 0);
    p.drop_collisions = 1;
    afm::map::check_collisions(L, p, scene.get());
    ASSERT_EQ(L.skeletons.size(), 1u);
    EXPECT_FLOAT_EQ(L.skeletons[0].x, 2.0f);
}
