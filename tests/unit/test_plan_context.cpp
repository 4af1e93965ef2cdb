// The context-aware strategy of Alg. 3 (afm/plan.h navigator): the choice
// between the GPMD and the shortest path by T_p, and replanning when a
// human is detected.
#include "afm/plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace {

struct Grid {
    afm_grid_t g{};
    std::vector<float> cells;
    Grid(int nx, int ny, double res, float v) : cells(size_t(nx) * size_t(ny), v) {
        g.nx = nx;
        g.ny = ny;
        g.resolution = res;
        g.cells = cells.data();
    }
    // Sets every cell whose centre lies in [x0, x1) × [y0, y1) (metres).
    void fill(double x0, double y0, double x1, double y1, float v) {
        for (int iy = 0; iy < g.ny; ++iy)
            for (int ix = 0; ix < g.nx; ++ix) {
                const double x = (ix + 0.5) * g.resolution, y = (iy + 0.5) * g.resolution;
                if (x >= x0 && x < x1 && y >= y0 && y < y1)
                    cells[size_t(iy) * size_t(g.nx) + size_t(ix)] = v;
            }
    }
};

struct NavDeleter {
    void operator()(afm_navigator_t *n) const { afm_navigator_destroy(n); }
};
using Nav = std::unique_ptr<afm_navigator_t, NavDeleter>;

struct Path {
    afm_path_t p{};
    ~Path() { afm_path_free(&p); }
    double max_y() const {
        double m = -INFINITY;
        for (size_t i = 0; i < p.n; ++i)
            m = std::max(m, p.xy[2 * i + 1]);
        return m;
    }
};

// Social cost met along a path on a given cost grid (trapezoid rule).
double social_on(const afm_path_t &p, const Grid &soc) {
    double s = 0;
    auto at = [&](size_t i) {
        const int ix = int(std::floor(p.xy[2 * i] / soc.g.resolution));
        const int iy = int(std::floor(p.xy[2 * i + 1] / soc.g.resolution));
        return double(soc.cells[size_t(iy) * size_t(soc.g.nx) + size_t(ix)]);
    };
    for (size_t i = 1; i < p.n; ++i)
        s += std::hypot(p.xy[2 * i] - p.xy[2 * i - 2], p.xy[2 * i + 1] - p.xy[2 * i - 1]) * 0.5 * (at(i - 1) + at(i));
    return s;
}

// Thesis experiments 1–2: a work space on the straight line, a slightly
// longer way round it. The GPMD is within T_p and is followed.
TEST(PlanContext, FollowsTheGpmdWhenItIsNotMuchLonger) {
    Grid obst(100, 40, 0.1, 0.0f), soc(100, 40, 0.1, 0.0f);
    soc.fill(4, 1, 6, 3, 10.0f);
    Nav nav(afm_navigator_create(&obst.g, &soc.g, nullptr));
    ASSERT_TRUE(nav) << afm_error_detail();
    const double s[2] = {0.55, 2.05}, t[2] = {9.55, 2.05};
    int mode = -1;
    Path path, ps, pa;
    ASSERT_EQ(afm_navigator_start(nav.get(), s, t, &mode, &path.p, &ps.p, &pa.p), AFM_OK) << afm_error_detail();
    EXPECT_EQ(mode, AFM_NAV_GPMD);
    EXPECT_NEAR(ps.p.length, 9.0, 1e-9);
    EXPECT_GT(ps.p.social, 0.0);
    EXPECT_EQ(pa.p.social, 0.0);
    EXPECT_LE(pa.p.length - ps.p.length, 0.25 * ps.p.length);
    ASSERT_EQ(path.p.n, pa.p.n);
    EXPECT_TRUE(std::equal(path.p.xy, path.p.xy + 2 * path.p.n, pa.p.xy)) << "the followed path is P_A";
    afm_grid_t cost{};
    ASSERT_EQ(afm_navigator_cost(nav.get(), &cost), AFM_OK);
    EXPECT_EQ(cost.cells[20 * 100 + 50], 10.0f) << "GPMD mode plans on the whole g_S";

    // A detection in GPMD mode: the GPMD from where the robot stands.
    const double robot[2] = {pa.p.xy[2 * 10], pa.p.xy[2 * 10 + 1]};
    Path re;
    ASSERT_EQ(afm_navigator_detect(nav.get(), robot, nullptr, &re.p), AFM_OK) << afm_error_detail();
    EXPECT_EQ(re.p.social, 0.0);
    EXPECT_NEAR(re.p.xy[2 * re.p.n - 2], 9.55, 1e-9);

    // With T_p = 0 the same task follows the shortest path.
    afm_navigator_params_t p;
    afm_navigator_params_default(&p);
    EXPECT_EQ(p.w, 1.0);
    EXPECT_EQ(p.path_threshold, 0.25);
    EXPECT_EQ(p.sensor_range, 3.0);
    p.path_threshold = 0;
    Nav strict(afm_navigator_create(&obst.g, &soc.g, &p));
    ASSERT_TRUE(strict);
    Path path2;
    ASSERT_EQ(afm_navigator_start(strict.get(), s, t, &mode, &path2.p, nullptr, nullptr), AFM_OK);
    EXPECT_EQ(mode, AFM_NAV_SHORTEST);
    EXPECT_NEAR(path2.p.length, 9.0, 1e-9);
}

// The navigator plans its GPMD in the reading of its parameters: the same
// path cost as a planner of that reading, and a cell-reading GPMD at a w
// 1/resolution times smaller bends round the work space as the line
// reading's w = 1 does.
TEST(PlanContext, GpmdInTheCellReading) {
    Grid obst(100, 40, 0.1, 0.0f), soc(100, 40, 0.1, 0.0f);
    soc.fill(4, 1, 6, 3, 10.0f);
    soc.fill(3, 3, 7, 3.5, 2.0f);
    afm_navigator_params_t p;
    afm_navigator_params_default(&p);
    p.reading = AFM_PLAN_COST_CELL;
    p.w = 0.1;
    Nav nav(afm_navigator_create(&obst.g, &soc.g, &p));
    ASSERT_TRUE(nav) << afm_error_detail();
    afm_navigator_params_t got;
    ASSERT_EQ(afm_navigator_get_params(nav.get(), &got), AFM_OK);
    EXPECT_EQ(got.reading, AFM_PLAN_COST_CELL);
    std::unique_ptr<afm_planner_t, void (*)(afm_planner_t *)> pl(afm_planner_create(&obst.g, &soc.g),
                                                               afm_planner_destroy);
    ASSERT_TRUE(pl);
    ASSERT_EQ(afm_planner_set_reading(pl.get(), AFM_PLAN_COST_CELL), AFM_OK);
    const double s[2] = {0.55, 2.05}, t[2] = {9.55, 2.05};
    int mode = -1;
    Path path, pa, want;
    ASSERT_EQ(afm_navigator_start(nav.get(), s, t, &mode, &path.p, nullptr, &pa.p), AFM_OK) << afm_error_detail();
    ASSERT_EQ(afm_planner_plan(pl.get(), s, t, 0.1, &want.p), AFM_OK);
    EXPECT_NEAR(pa.p.cost, want.p.cost, 1e-9);
    EXPECT_EQ(pa.p.social, 0.0) << "round the work space";
    EXPECT_EQ(mode, AFM_NAV_GPMD);
}

// Thesis experiment 3: the only way round is much longer, so the robot
// follows the shortest path through the work space and replans when it
// detects a person near it.
TEST(PlanContext, FollowsTheShortestPathAndReplansOnDetection) {
    Grid obst(100, 100, 0.1, 0.0f), soc(100, 100, 0.1, 0.0f);
    obst.fill(5.0, 0.0, 5.2, 1.5, 1.0f); // a wall with a gap at y 1.5–2.5 ...
    obst.fill(5.0, 2.5, 5.2, 9.0, 1.0f); // ... and the corridor at the top
    soc.fill(4.0, 1.0, 6.5, 3.0, 10.0f); // the work space around the gap
    Nav nav(afm_navigator_create(&obst.g, &soc.g, nullptr));
    ASSERT_TRUE(nav) << afm_error_detail();
    const double s[2] = {0.55, 2.05}, t[2] = {9.55, 2.05};
    int mode = -1;
    Path path, ps, pa;
    ASSERT_EQ(afm_navigator_start(nav.get(), s, t, &mode, &path.p, &ps.p, &pa.p), AFM_OK);
    EXPECT_EQ(mode, AFM_NAV_SHORTEST);
    EXPECT_GT(pa.p.length - ps.p.length, 0.25 * ps.p.length);
    EXPECT_GT(pa.max_y(), 8.9) << "the GPMD takes the corridor";
    EXPECT_NEAR(path.p.length, ps.p.length, 1e-12);
    afm_grid_t cost{};
    ASSERT_EQ(afm_navigator_cost(nav.get(), &cost), AFM_OK);
    EXPECT_EQ(cost.cells[20 * 100 + 50], 0.0f) << "nothing revealed yet";

    // A detection far from the work space reveals nothing: same way on.
    afm_navigator_params_t p;
    afm_navigator_params_default(&p);
    const double early[2] = {0.55, 2.05};
    Path same;
    const double far_center[2] = {0.55, 6.05};
    ASSERT_EQ(afm_navigator_detect(nav.get(), early, far_center, &same.p), AFM_OK);
    EXPECT_NEAR(same.p.length, ps.p.length, 1e-9);
    EXPECT_EQ(same.p.social, 0.0);

    // A detection at 3 m from the work space: its cells within range get
    // their cost, and the new path avoids them.
    const double robot[2] = {3.05, 2.05};
    Path re;
    ASSERT_EQ(afm_navigator_detect(nav.get(), robot, nullptr, &re.p), AFM_OK) << afm_error_detail();
    ASSERT_EQ(afm_navigator_cost(nav.get(), &cost), AFM_OK);
    EXPECT_EQ(cost.cells[20 * 100 + 45], 10.0f) << "(4.5, 2.0) is 1.45 m from the robot";
    EXPECT_EQ(cost.cells[20 * 100 + 63], 0.0f) << "(6.35, 2.05) is 3.3 m away: not revealed";
    EXPECT_NEAR(re.p.xy[0], 3.05, 1e-9) << "replanned from the robot";
    EXPECT_GT(re.max_y(), 8.9) << "the replanned path takes the corridor";
    EXPECT_LT(social_on(re.p, soc), 1e-9);

    // A detection's own range: 3.5 m from the robot reaches (6.35, 2.05);
    // <= 0 is the navigator's 3 m.
    Path wider;
    ASSERT_EQ(afm_navigator_detect_within(nav.get(), robot, nullptr, 3.5, &wider.p), AFM_OK) << afm_error_detail();
    ASSERT_EQ(afm_navigator_cost(nav.get(), &cost), AFM_OK);
    EXPECT_EQ(cost.cells[20 * 100 + 63], 10.0f) << "(6.35, 2.05) is 3.3 m away: within 3.5 m";
    EXPECT_EQ(cost.cells[10 * 100 + 64], 0.0f) << "(6.45, 1.05), in the work space, is 3.54 m away";
    Path bad;
    EXPECT_EQ(afm_navigator_detect_within(nav.get(), robot, nullptr, NAN, &bad.p), AFM_EINVAL);
    EXPECT_EQ(afm_navigator_detect_within(nav.get(), robot, nullptr, 2e3, &bad.p), AFM_EINVAL);
    EXPECT_EQ(bad.p.xy, nullptr);

    // Errors: a detection before any task, a robot inside a wall.
    Nav fresh(afm_navigator_create(&obst.g, &soc.g, nullptr));
    Path none;
    EXPECT_EQ(afm_navigator_detect(fresh.get(), robot, nullptr, &none.p), AFM_EINVAL);
    const double in_wall[2] = {5.05, 0.55};
    EXPECT_EQ(afm_navigator_detect(nav.get(), in_wall, nullptr, &none.p), AFM_EINVAL);
    EXPECT_EQ(none.p.xy, nullptr);
}

TEST(PlanContext, StartErrors) {
    Grid obst(20, 20, 0.1, 0.0f), soc(20, 20, 0.1, 0.0f);
    obst.fill(1.0, 0.0, 1.1, 2.0, 1.0f); // splits the map
    afm_navigator_params_t p;
    afm_navigator_params_default(&p);
    p.sensor_range = 0;
    EXPECT_EQ(afm_navigator_create(&obst.g, &soc.g, &p), nullptr);
    p.sensor_range = 3;
    p.w = -1;
    EXPECT_EQ(afm_navigator_create(&obst.g, &soc.g, &p), nullptr);
    p.w = 1;
    p.reading = 2;
    EXPECT_EQ(afm_navigator_create(&obst.g, &soc.g, &p), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("reading = 2"), std::string::npos) << afm_error_detail();
    Grid wrong(20, 21, 0.1, 0.0f);
    EXPECT_EQ(afm_navigator_create(&obst.g, &wrong.g, nullptr), nullptr);

    Nav nav(afm_navigator_create(&obst.g, &soc.g, nullptr));
    ASSERT_TRUE(nav);
    const double s[2] = {0.25, 0.25}, across[2] = {1.55, 0.25}, out[2] = {2.5, 0.25}, wall[2] = {1.05, 1.0};
    int mode = -1;
    Path path;
    EXPECT_EQ(afm_navigator_start(nav.get(), s, across, &mode, &path.p, nullptr, nullptr), AFM_ENOTFOUND);
    EXPECT_EQ(afm_navigator_start(nav.get(), s, out, &mode, &path.p, nullptr, nullptr), AFM_ERANGE);
    EXPECT_EQ(afm_navigator_start(nav.get(), s, wall, &mode, &path.p, nullptr, nullptr), AFM_EINVAL);
    EXPECT_EQ(mode, -1);
    EXPECT_EQ(path.p.xy, nullptr);
    const double here[2] = {0.25, 0.35};
    ASSERT_EQ(afm_navigator_start(nav.get(), s, here, &mode, &path.p, nullptr, nullptr), AFM_OK);
    EXPECT_EQ(mode, AFM_NAV_GPMD) << "equal paths: the GPMD";
}

} // namespace
