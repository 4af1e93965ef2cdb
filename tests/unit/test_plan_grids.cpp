// The grids path planning runs on (afm/plan.h): obstacles from a scene,
// inflation against a brute-force oracle, the social cost of eq. 7.1 and the
// proxemic cost.
#include "afm/plan.h"

#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace {

struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed) {}
    uint64_t next() {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    int uniform(int lo, int hi) { return lo + int(next() % uint64_t(hi - lo + 1)); }
    double unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
};

// A grid the library allocated, freed on scope exit.
struct Owned {
    afm_grid_t g{};
    ~Owned() { afm_grid_free(&g); }
    float at(int ix, int iy) const { return g.cells[size_t(iy) * size_t(g.nx) + size_t(ix)]; }
    float at_point(double x, double y) const {
        int ix, iy;
        EXPECT_EQ(afm_grid_cell_of(&g, x, y, &ix, &iy), AFM_OK) << x << ", " << y;
        return at(ix, iy);
    }
};

// A grid whose cells the test owns.
struct Grid {
    afm_grid_t g{};
    std::vector<float> cells;
    Grid(int nx, int ny, double res, double ox, double oy, float v) : cells(size_t(nx) * size_t(ny), v) {
        g.nx = nx;
        g.ny = ny;
        g.resolution = res;
        g.origin_x = ox;
        g.origin_y = oy;
        g.cells = cells.data();
    }
    float &at(int ix, int iy) { return cells[size_t(iy) * size_t(g.nx) + size_t(ix)]; }
};

// ---- obstacles from a scene ----------------------------------------------

TEST(PlanGrids, OccupancyFromScene) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    afm_scene_info_t info;
    ASSERT_EQ(afm_scene_info(scene.get(), &info), AFM_OK);

    Owned occ;
    ASSERT_EQ(afm_plan_occupancy(scene.get(), nullptr, &occ.g), AFM_OK) << afm_error_detail();
    EXPECT_EQ(occ.g.nx, info.nx);
    EXPECT_EQ(occ.g.ny, info.ny);
    EXPECT_EQ(occ.g.resolution, info.resolution);
    EXPECT_EQ(occ.g.origin_x, info.origin[0]);
    EXPECT_EQ(occ.g.origin_y, info.origin[1]);
    EXPECT_EQ(occ.at_point(0.65, 0.65), 0.0f) << "open floor";
    EXPECT_EQ(occ.at_point(3.35, 2.45), 0.0f) << "open floor";
    EXPECT_EQ(occ.at_point(1.55, 1.45), 1.0f) << "under the table top (0.76 m, in the band)";
    EXPECT_EQ(occ.at_point(0.02, 1.45), 1.0f) << "a wall";
    EXPECT_EQ(occ.at_point(-0.45, 1.45), 1.0f) << "outside the walls: no floor seen";
    for (float v : std::vector<float>(occ.g.cells, occ.g.cells + size_t(occ.g.nx) * size_t(occ.g.ny)))
        EXPECT_TRUE(v == 0.0f || v == 1.0f);

    afm_plan_occupancy_params_t p;
    afm_plan_occupancy_params_default(&p);
    EXPECT_EQ(p.z_min, 0.05);
    EXPECT_EQ(p.z_max, 1.5);
    EXPECT_EQ(p.unknown_is_obstacle, 1);
    p.unknown_is_obstacle = 0;
    Owned open;
    ASSERT_EQ(afm_plan_occupancy(scene.get(), &p, &open.g), AFM_OK);
    EXPECT_EQ(open.at_point(-0.45, 1.45), 0.0f) << "unknown is free when asked";
    EXPECT_EQ(open.at_point(0.02, 1.45), 1.0f) << "the wall still blocks";

    p.unknown_is_obstacle = 1;
    p.z_max = 0.5; // a low robot passes under the table
    Owned low;
    ASSERT_EQ(afm_plan_occupancy(scene.get(), &p, &low.g), AFM_OK);
    EXPECT_EQ(low.at_point(1.55, 1.45), 0.0f);
    EXPECT_EQ(low.at_point(0.02, 1.45), 1.0f);

    p.z_min = 0.9; // a band above the table top: only walls
    p.z_max = 2.0;
    Owned high;
    ASSERT_EQ(afm_plan_occupancy(scene.get(), &p, &high.g), AFM_OK);
    EXPECT_EQ(high.at_point(1.55, 1.45), 0.0f);
    EXPECT_EQ(high.at_point(3.98, 1.45), 1.0f);

    afm_grid_t untouched{};
    p.z_min = 1.0;
    p.z_max = 0.5;
    EXPECT_EQ(afm_plan_occupancy(scene.get(), &p, &untouched), AFM_EINVAL);
    EXPECT_EQ(untouched.cells, nullptr);
    p.z_min = -0.1;
    EXPECT_EQ(afm_plan_occupancy(scene.get(), &p, &untouched), AFM_EINVAL);
    afm_plan_occupancy_params_default(&p);
    p.unknown_is_obstacle = 2;
    EXPECT_EQ(afm_plan_occupancy(scene.get(), &p, &untouched), AFM_EINVAL);
    EXPECT_EQ(afm_plan_occupancy(nullptr, nullptr, &untouched), AFM_EINVAL);
    EXPECT_EQ(afm_plan_occupancy(scene.get(), nullptr, nullptr), AFM_EINVAL);
}

// A floor on a voxel boundary (z = 0 with the grid snapped to 0.1 m) fills
// the voxels below and above it with points; the one above must still count
// as floor, not as an obstacle in the band (the synthetic rooms' floor).
TEST(PlanGrids, OccupancyWithTheFloorOnAVoxelBoundary) {
    std::vector<float> xyz;
    for (double x = 0.01; x < 4; x += 0.02)
        for (double y = 0.01; y < 3; y += 0.02) {
            const double z = ((int(x * 100) + int(y * 100)) % 2 ? 0.002 : -0.002);
            xyz.insert(xyz.end(), {float(x), float(y), float(z)});
        }
    const double lo[2] = {0.5, 0.0}, hi[2] = {2.5, 2.0};
    fixtures::add_plane(xyz, 0, 3.95, lo, hi, 0.02); // a wall piece x = 3.95, z 0..2
    fixtures::Cloud cloud = fixtures::make_cloud(xyz);
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    afm_scene_info_t info;
    ASSERT_EQ(afm_scene_info(scene.get(), &info), AFM_OK);
    ASSERT_NEAR(std::fmod(info.origin[2] + 100.0, 0.1), 0.0, 1e-9) << "the voxel boundaries lie on multiples of 0.1";
    Owned occ;
    ASSERT_EQ(afm_plan_occupancy(scene.get(), nullptr, &occ.g), AFM_OK);
    EXPECT_EQ(occ.at_point(1.05, 1.05), 0.0f) << "the floor, above and below z = 0, is free";
    EXPECT_EQ(occ.at_point(3.95, 1.05), 1.0f) << "the wall";
    afm_plan_occupancy_params_t p;
    afm_plan_occupancy_params_default(&p);
    EXPECT_EQ(p.floor_tolerance, 0.03);
    p.floor_tolerance = 0; // only the voxel holding floor_z is floor: the other half blocks
    Owned strict;
    ASSERT_EQ(afm_plan_occupancy(scene.get(), &p, &strict.g), AFM_OK);
    int blocked = 0;
    for (int iy = 0; iy < strict.g.ny; ++iy)
        for (int ix = 0; ix < strict.g.nx; ++ix)
            blocked += strict.at(ix, iy) == 1.0f && occ.at(ix, iy) == 0.0f;
    EXPECT_GT(blocked, 0) << "without the tolerance the floor's upper half would be an obstacle";
}

// ---- inflation -------------------------------------------------------------

TEST(PlanGrids, InflationMatchesBruteForce) {
    Rng rng(5);
    for (int trial = 0; trial < 120; ++trial) {
        const int nx = rng.uniform(1, 30), ny = rng.uniform(1, 30);
        const double res = 0.02 + rng.unit() * 0.2;
        Grid g(nx, ny, res, rng.unit() - 0.5, rng.unit() - 0.5, 0.0f);
        const double density = rng.unit() * 0.1;
        for (float &v : g.cells) {
            const double u = rng.unit();
            v = u < density ? 1.0f : (u < density * 1.2 ? NAN : 0.0f); // NaN counts as blocked
        }
        // Radii at exact multiples of the cell, between them, and zero.
        const int k = rng.uniform(0, 5);
        const double radius = trial % 3 == 0 ? k * res : (trial % 3 == 1 ? (k + rng.unit()) * res : 0.0);
        Owned out;
        ASSERT_EQ(afm_plan_inflate(&g.g, radius, &out.g), AFM_OK) << afm_error_detail();
        ASSERT_EQ(out.g.nx, nx);
        ASSERT_EQ(out.g.ny, ny);
        EXPECT_EQ(out.g.resolution, res);
        for (int iy = 0; iy < ny; ++iy)
            for (int ix = 0; ix < nx; ++ix) {
                // Brute force: the nearest blocked cell centre, in cells.
                double best = INFINITY;
                for (int jy = 0; jy < ny; ++jy)
                    for (int jx = 0; jx < nx; ++jx)
                        if (!(g.at(jx, jy) < 0.5f))
                            best = std::min(best, std::hypot(double(ix - jx), double(iy - jy)));
                const bool want = best * res <= radius * (1 + 1e-9);
                EXPECT_EQ(out.at(ix, iy), want ? 1.0f : 0.0f)
                    << "trial " << trial << " cell (" << ix << ", " << iy << ") nearest " << best * res
                    << " m, radius " << radius;
            }
    }
}

TEST(PlanGrids, InflationEdgeCasesAndErrors) {
    Grid empty(8, 5, 0.1, 0, 0, 0.0f);
    Owned out;
    ASSERT_EQ(afm_plan_inflate(&empty.g, 1.0, &out.g), AFM_OK);
    for (int i = 0; i < 40; ++i)
        EXPECT_EQ(out.g.cells[i], 0.0f) << "nothing to inflate";
    afm_grid_free(&out.g);

    Grid one(9, 9, 0.1, 0, 0, 0.0f);
    one.at(4, 4) = 1.0f;
    ASSERT_EQ(afm_plan_inflate(&one.g, 0.2, &out.g), AFM_OK);
    int blocked = 0;
    for (int i = 0; i < 81; ++i)
        blocked += out.g.cells[i] == 1.0f;
    EXPECT_EQ(blocked, 13) << "the cells within 2 cells of the centre: 1 + 4 + 4 + 4";
    EXPECT_EQ(out.at(4, 6), 1.0f);
    EXPECT_EQ(out.at(5, 6), 0.0f) << "√5 cells > 2";

    afm_grid_t untouched{};
    EXPECT_EQ(afm_plan_inflate(&one.g, -0.1, &untouched), AFM_EINVAL);
    EXPECT_EQ(afm_plan_inflate(&one.g, NAN, &untouched), AFM_EINVAL);
    EXPECT_EQ(afm_plan_inflate(nullptr, 0.1, &untouched), AFM_EINVAL);
    EXPECT_EQ(afm_plan_inflate(&one.g, 0.1, nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_plan_inflate(&one.g, 0.1, &one.g), AFM_EINVAL);
    EXPECT_EQ(untouched.cells, nullptr);
}

// ---- social cost (eq. 7.1) ------------------------------------------------

TEST(PlanGrids, SocialCostResamplesCombinesAndClamps) {
    Rng rng(9);
    Grid a(20, 15, 0.1, 0.03, -0.02, 0.0f), b(7, 9, 0.25, -0.4, 0.1, 0.0f);
    for (float &v : a.cells)
        v = float(rng.unit());
    for (float &v : b.cells)
        v = float(rng.unit());
    a.at(3, 4) = NAN;
    a.at(5, 5) = -0.5f;
    b.at(1, 1) = INFINITY;
    Grid geom(50, 40, 0.05, -0.5, -0.5, 0.0f);
    const afm_grid_t both[2] = {a.g, b.g};
    const double scales[] = {10.0, 25.0, 0.0};
    for (int combine : {AFM_PLAN_COMBINE_MAX, AFM_PLAN_COMBINE_SUM})
        for (double scale : scales) {
            Owned out;
            ASSERT_EQ(afm_plan_social_cost(both, 2, combine, scale, &geom.g, &out.g), AFM_OK) << afm_error_detail();
            ASSERT_EQ(out.g.nx, 50);
            ASSERT_EQ(out.g.origin_x, -0.5);
            for (int iy = 0; iy < 40; ++iy)
                for (int ix = 0; ix < 50; ++ix) {
                    const double x = -0.5 + (ix + 0.5) * 0.05, y = -0.5 + (iy + 0.5) * 0.05;
                    float acc = 0.0f;
                    for (const afm_grid_t &L : both) {
                        int lx, ly;
                        if (afm_grid_cell_of(&L, x, y, &lx, &ly) != AFM_OK)
                            continue;
                        float v = L.cells[size_t(ly) * size_t(L.nx) + size_t(lx)];
                        if (!std::isfinite(v) || v < 0)
                            v = 0;
                        acc = combine == AFM_PLAN_COMBINE_MAX ? std::max(acc, v) : acc + v;
                    }
                    const float want = float(std::min(10.0, scale * double(acc)));
                    EXPECT_EQ(out.at(ix, iy), want) << "cell (" << ix << ", " << iy << ") combine " << combine
                                                    << " scale " << scale;
                }
        }
    Owned zero;
    ASSERT_EQ(afm_plan_social_cost(nullptr, 0, AFM_PLAN_COMBINE_MAX, 10, &geom.g, &zero.g), AFM_OK);
    EXPECT_EQ(zero.at(10, 10), 0.0f);

    afm_grid_t untouched{};
    EXPECT_EQ(afm_plan_social_cost(both, 2, 7, 10, &geom.g, &untouched), AFM_EINVAL);
    EXPECT_EQ(afm_plan_social_cost(both, 2, AFM_PLAN_COMBINE_MAX, -1, &geom.g, &untouched), AFM_EINVAL);
    EXPECT_EQ(afm_plan_social_cost(both, 2, AFM_PLAN_COMBINE_MAX, 10, nullptr, &untouched), AFM_EINVAL);
    EXPECT_EQ(afm_plan_social_cost(nullptr, 2, AFM_PLAN_COMBINE_MAX, 10, &geom.g, &untouched), AFM_EINVAL);
    afm_grid_t bad[1] = {a.g};
    bad[0].cells = nullptr;
    EXPECT_EQ(afm_plan_social_cost(bad, 1, AFM_PLAN_COMBINE_MAX, 10, &geom.g, &untouched), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("likelihood 0"), std::string::npos) << afm_error_detail();
    EXPECT_EQ(untouched.cells, nullptr);
}

// ---- proxemic cost ----------------------------------------------------------

// The spread cost against its definition: every cell the max over the cells
// whose centres lie within the radius, brute force over the whole grid.
TEST(PlanGrids, SocialSpreadIsTheMaxWithinTheRadius) {
    Rng rng(41);
    for (int trial = 0; trial < 120; ++trial) {
        const int nx = rng.uniform(1, 30), ny = rng.uniform(1, 30);
        const double res = 0.05 + rng.unit() * 0.15;
        Grid soc(nx, ny, res, -1 + rng.unit(), rng.unit(), 0.0f);
        for (float &v : soc.cells) // sparse, as g_S: mostly 0
            v = rng.unit() < 0.1 ? float(rng.unit() * 10) : 0.0f;
        if (trial % 7 == 0)
            soc.at(0, 0) = NAN; // counts as 0
        if (trial % 11 == 0)
            soc.at(nx - 1, ny - 1) = -3.0f;
        const double radii[] = {0.0, res * 0.5, res, res * rng.uniform(1, 5) * (1 + 1e-12), rng.unit() * 2, 5.0};
        const double r = radii[trial % 6];
        Owned out;
        ASSERT_EQ(afm_plan_social_spread(&soc.g, r, &out.g), AFM_OK) << afm_error_detail();
        ASSERT_EQ(out.g.nx, nx);
        ASSERT_EQ(out.g.ny, ny);
        EXPECT_EQ(out.g.resolution, res);
        EXPECT_EQ(out.g.origin_x, soc.g.origin_x);
        for (int iy = 0; iy < ny; ++iy)
            for (int ix = 0; ix < nx; ++ix) {
                float want = 0;
                for (int y = 0; y < ny; ++y)
                    for (int x = 0; x < nx; ++x) {
                        const double d2 = (double(x - ix) * (x - ix) + double(y - iy) * (y - iy)) * res * res;
                        const float v = soc.at(x, y);
                        if (d2 <= r * r * (1 + 1e-9) && std::isfinite(v) && v > 0)
                            want = std::max(want, v);
                    }
                ASSERT_EQ(out.at(ix, iy), want) << "trial " << trial << " r " << r << " cell " << ix << "," << iy;
            }
    }
}

TEST(PlanGrids, SocialSpreadErrors) {
    Grid soc(4, 3, 0.1, 0, 0, 1.0f);
    Owned out;
    EXPECT_EQ(afm_plan_social_spread(nullptr, 1.0, &out.g), AFM_EINVAL);
    EXPECT_EQ(afm_plan_social_spread(&soc.g, 1.0, nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_plan_social_spread(&soc.g, -0.1, &out.g), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("radius -0.1"), std::string::npos) << afm_error_detail();
    EXPECT_EQ(afm_plan_social_spread(&soc.g, NAN, &out.g), AFM_EINVAL);
    EXPECT_EQ(afm_plan_social_spread(&soc.g, 1e4, &out.g), AFM_EINVAL);
    EXPECT_EQ(out.g.cells, nullptr) << "out untouched on failure";
    soc.g.resolution = 0;
    EXPECT_EQ(afm_plan_social_spread(&soc.g, 1.0, &out.g), AFM_EINVAL);
}

TEST(PlanGrids, ProxemicGaussianIsLongerInFront) {
    Grid geom(40, 40, 0.1, 0, 0, 0.0f);
    afm_map_skeleton_t sk{};
    sk.x = 2.05f;
    sk.y = 2.05f; // the centre of cell (20, 20)
    sk.theta = float(M_PI / 2); // facing +y
    sk.probability = 0.5f;
    Owned out;
    ASSERT_EQ(afm_plan_proxemic_cost(&sk, 1, nullptr, &geom.g, &out.g), AFM_OK) << afm_error_detail();
    const double A = 10 * 0.5;
    EXPECT_NEAR(out.at(20, 20), A, 1e-5);
    EXPECT_NEAR(out.at(20, 30), A * std::exp(-1.0 / (2 * 0.8 * 0.8)), 1e-4) << "1 m in front: σ_front";
    EXPECT_NEAR(out.at(20, 10), A * std::exp(-1.0 / (2 * 0.5 * 0.5)), 1e-4) << "1 m behind: σ_back";
    EXPECT_NEAR(out.at(30, 20), A * std::exp(-1.0 / (2 * 0.5 * 0.5)), 1e-4) << "1 m to the side: σ_side";
    EXPECT_GT(out.at(20, 30), out.at(20, 10));
    EXPECT_GT(out.at(20, 36), 0.0f) << "1.6 m in front is within 3σ_front = 2.4 m";
    EXPECT_EQ(out.at(20, 4), 0.0f) << "1.6 m behind is beyond 3σ_back = 1.5 m";
    EXPECT_EQ(out.at(36, 20), 0.0f) << "beyond 3σ_side";

    // Brute force over the whole grid, and the max of two people.
    afm_map_skeleton_t two[2] = {sk, sk};
    two[1].x = 2.6f;
    two[1].y = 1.7f;
    two[1].theta = 0.4f;
    two[1].probability = 1.0f;
    afm_plan_proxemic_params_t p;
    afm_plan_proxemic_params_default(&p);
    p.sigma_front = 1.0;
    p.sigma_back = 0.4;
    p.sigma_side = 0.6;
    p.cutoff = 2.5;
    p.amplitude = 8;
    Owned both;
    ASSERT_EQ(afm_plan_proxemic_cost(two, 2, &p, &geom.g, &both.g), AFM_OK);
    for (int iy = 0; iy < 40; ++iy)
        for (int ix = 0; ix < 40; ++ix) {
            double want = 0;
            for (const afm_map_skeleton_t &s : two) {
                const double dx = (ix + 0.5) * 0.1 - s.x, dy = (iy + 0.5) * 0.1 - s.y;
                const double f = std::cos(s.theta) * dx + std::sin(s.theta) * dy;
                const double side = -std::sin(s.theta) * dx + std::cos(s.theta) * dy;
                const double sf = f >= 0 ? p.sigma_front : p.sigma_back;
                const double m = f * f / (sf * sf) + side * side / (p.sigma_side * p.sigma_side);
                if (m <= p.cutoff * p.cutoff)
                    want = std::max(want, p.amplitude * s.probability * std::exp(-0.5 * m));
            }
            EXPECT_NEAR(both.at(ix, iy), want, 1e-5) << "cell (" << ix << ", " << iy << ")";
        }
    p.use_probability = 0;
    Owned flat;
    ASSERT_EQ(afm_plan_proxemic_cost(&sk, 1, &p, &geom.g, &flat.g), AFM_OK);
    EXPECT_NEAR(flat.at(20, 20), 8.0, 1e-5);
}

TEST(PlanGrids, ProxemicErrors) {
    Grid geom(10, 10, 0.1, 0, 0, 0.0f);
    afm_map_skeleton_t sk{};
    sk.x = 1e30f; // far away, finite: no cost, no overflow
    Owned out;
    ASSERT_EQ(afm_plan_proxemic_cost(&sk, 1, nullptr, &geom.g, &out.g), AFM_OK);
    EXPECT_EQ(out.at(5, 5), 0.0f);
    afm_grid_t untouched{};
    sk.x = NAN;
    EXPECT_EQ(afm_plan_proxemic_cost(&sk, 1, nullptr, &geom.g, &untouched), AFM_EINVAL);
    sk.x = 0.5f;
    afm_plan_proxemic_params_t p;
    afm_plan_proxemic_params_default(&p);
    p.sigma_front = 0;
    EXPECT_EQ(afm_plan_proxemic_cost(&sk, 1, &p, &geom.g, &untouched), AFM_EINVAL);
    afm_plan_proxemic_params_default(&p);
    p.amplitude = 11;
    EXPECT_EQ(afm_plan_proxemic_cost(&sk, 1, &p, &geom.g, &untouched), AFM_EINVAL);
    afm_plan_proxemic_params_default(&p);
    p.cutoff = 0;
    EXPECT_EQ(afm_plan_proxemic_cost(&sk, 1, &p, &geom.g, &untouched), AFM_EINVAL);
    EXPECT_EQ(afm_plan_proxemic_cost(nullptr, 1, nullptr, &geom.g, &untouched), AFM_EINVAL);
    EXPECT_EQ(untouched.cells, nullptr);
    Owned none;
    ASSERT_EQ(afm_plan_proxemic_cost(nullptr, 0, nullptr, &geom.g, &none.g), AFM_OK);
    EXPECT_EQ(none.at(5, 5), 0.0f) << "no people, no cost";
}

} // namespace
