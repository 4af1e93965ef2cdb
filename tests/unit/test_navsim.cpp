// Human-aware navigation measures (afm/navsim.h) against dense sampling,
// and a run of Alg. 3 among seated people.
#include "afm/navsim.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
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
    double unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
};

afm_map_skeleton_t person(double x, double y) {
    afm_map_skeleton_t s{};
    s.x = float(x);
    s.y = float(y);
    s.probability = 1;
    return s;
}

TEST(NavSim, MeasuresMatchDenseSampling) {
    Rng rng(3);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<double> xy;
        const size_t n = 1 + rng.next() % 8;
        for (size_t i = 0; i < n; ++i) {
            xy.push_back(rng.unit() * 8);
            xy.push_back(rng.unit() * 6);
        }
        if (trial % 5 == 0 && n > 2) { // a repeated point: a zero-length segment
            xy[2] = xy[0];
            xy[3] = xy[1];
        }
        std::vector<afm_map_skeleton_t> people;
        for (size_t k = 0; k < rng.next() % 5; ++k)
            people.push_back(person(rng.unit() * 8, rng.unit() * 6));
        afm_path_t path{xy.data(), n, 0, 0, 0};
        afm_nav_measure_params_t p;
        afm_nav_measure_params_default(&p);
        EXPECT_EQ(p.personal_radius, 1.2);
        EXPECT_EQ(p.speed, 0.5);
        afm_nav_measures_t m;
        ASSERT_EQ(afm_nav_measure(&path, people.data(), people.size(), &p, &m), AFM_OK) << afm_error_detail();
        // Dense sampling: 20 000 steps per segment.
        double length = 0, inside = 0, dmin = INFINITY;
        for (size_t i = 0; i + 1 < n || i == 0; ++i) {
            const double *a = &xy[2 * i], *b = n > 1 ? &xy[2 * i + 2] : a;
            const double L = std::hypot(b[0] - a[0], b[1] - a[1]);
            length += L;
            const int steps = 20000;
            for (int s = 0; s <= steps; ++s) {
                const double t = (s + 0.5) / (steps + 1);
                const double x = a[0] + t * (b[0] - a[0]), y = a[1] + t * (b[1] - a[1]);
                double d = INFINITY;
                for (const auto &q : people)
                    d = std::min(d, std::hypot(x - q.x, y - q.y));
                if (d <= 1.2)
                    inside += L / (steps + 1);
            }
            for (const auto &q : people) // the ends, exactly
                dmin = std::min({dmin, std::hypot(a[0] - q.x, a[1] - q.y), std::hypot(b[0] - q.x, b[1] - q.y)});
            for (int s = 0; s <= steps; ++s) {
                const double t = double(s) / steps;
                for (const auto &q : people)
                    dmin = std::min(dmin, std::hypot(a[0] + t * (b[0] - a[0]) - q.x, a[1] + t * (b[1] - a[1]) - q.y));
            }
            if (n == 1)
                break;
        }
        EXPECT_NEAR(m.length, length, 1e-9) << "trial " << trial;
        EXPECT_NEAR(m.personal_length, inside, 2e-3 * (1 + length)) << "trial " << trial;
        EXPECT_NEAR(m.personal_time, m.personal_length / 0.5, 1e-12);
        if (people.empty()) {
            EXPECT_TRUE(std::isinf(m.min_distance));
        } else {
            EXPECT_NEAR(m.min_distance, dmin, 1e-3) << "trial " << trial;
        }
        EXPECT_LE(m.min_distance, dmin + 1e-12) << "exact is never above the sampled";
    }
}

TEST(NavSim, MeasuresByHand) {
    // A straight 4 m path past a person 0.6 m off its middle: the chord of
    // a 1.2 m circle at 0.6 m is 2·√(1.44 − 0.36).
    double xy[4] = {0, 0, 4, 0};
    afm_path_t path{xy, 2, 0, 0, 0};
    const afm_map_skeleton_t p[2] = {person(2, 0.6), person(2.5, 0.6)};
    afm_nav_measures_t m;
    ASSERT_EQ(afm_nav_measure(&path, p, 1, nullptr, &m), AFM_OK);
    EXPECT_NEAR(m.length, 4, 1e-12);
    EXPECT_NEAR(m.personal_length, 2 * std::sqrt(1.44 - 0.36), 1e-6);
    EXPECT_NEAR(m.personal_time, 2 * m.personal_length, 1e-9);
    EXPECT_NEAR(m.min_distance, 0.6, 1e-6);
    // Two overlapping personal spaces count once: the union [2 − c, 2.5 + c].
    ASSERT_EQ(afm_nav_measure(&path, p, 2, nullptr, &m), AFM_OK);
    EXPECT_NEAR(m.personal_length, 0.5 + 2 * std::sqrt(1.44 - 0.36), 1e-6);
    // Errors.
    afm_nav_measure_params_t bad;
    afm_nav_measure_params_default(&bad);
    bad.speed = 0;
    EXPECT_EQ(afm_nav_measure(&path, p, 1, &bad, &m), AFM_EINVAL);
    afm_path_t empty{xy, 0, 0, 0, 0};
    EXPECT_EQ(afm_nav_measure(&empty, p, 1, nullptr, &m), AFM_EINVAL);
    EXPECT_EQ(afm_nav_measure(&path, nullptr, 1, nullptr, &m), AFM_EINVAL);
    xy[1] = NAN;
    EXPECT_EQ(afm_nav_measure(&path, p, 1, nullptr, &m), AFM_EINVAL);
}

struct Grid {
    afm_grid_t g{};
    std::vector<float> cells;
    Grid(int nx, int ny, double res) : cells(size_t(nx) * size_t(ny), 0.0f) {
        g.nx = nx;
        g.ny = ny;
        g.resolution = res;
        g.cells = cells.data();
    }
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

struct Path {
    afm_path_t p{};
    ~Path() { afm_path_free(&p); }
};

// Thesis experiment 3 as a world: a wall with a gap through a work space, a
// long corridor round it; someone is working in the gap.
TEST(NavSim, Alg3ReplansWhenItSeesSomeone) {
    Grid obst(100, 100, 0.1), soc(100, 100, 0.1);
    obst.fill(5.0, 0.0, 5.2, 1.5, 1.0f);
    obst.fill(5.0, 2.5, 5.2, 9.0, 1.0f);
    soc.fill(4.0, 1.0, 6.5, 3.0, 10.0f);
    std::unique_ptr<afm_navigator_t, NavDeleter> nav(afm_navigator_create(&obst.g, &soc.g, nullptr));
    ASSERT_TRUE(nav);
    const double s[2] = {0.55, 2.05}, t[2] = {9.55, 2.05};
    const afm_map_skeleton_t worker = person(4.6, 2.9);

    // The thesis's rule raises the cost within 3 m of the robot when it
    // first sees the worker, 3 m off: only the near part of the work space,
    // so the robot still takes the gap (8 m shorter than the corridor).
    Path thesis;
    int mode = -1;
    size_t det = 99;
    ASSERT_EQ(afm_navigator_simulate(nav.get(), s, t, &worker, 1, AFM_NAV_REVEAL_ROBOT, &thesis.p, &mode, &det),
              AFM_OK)
        << afm_error_detail();
    EXPECT_EQ(mode, AFM_NAV_SHORTEST);
    EXPECT_EQ(det, 1u);
    EXPECT_NEAR(thesis.p.xy[2 * thesis.p.n - 2], 9.55, 1e-9) << "reaches the goal";
    auto max_y = [](const afm_path_t &p) {
        double m = 0;
        for (size_t i = 0; i < p.n; ++i)
            m = std::max(m, p.xy[2 * i + 1]);
        return m;
    };
    EXPECT_LT(max_y(thesis.p), 5.0) << "still through the gap, not the corridor";

    // Raising it around the person covers their whole work space: the
    // robot turns back to the corridor and stays out of their personal space.
    Path walked;
    ASSERT_EQ(afm_navigator_simulate(nav.get(), s, t, &worker, 1, AFM_NAV_REVEAL_PERSON, &walked.p, &mode, &det),
              AFM_OK)
        << afm_error_detail();
    EXPECT_EQ(det, 1u);
    EXPECT_NEAR(walked.p.xy[0], 0.55, 1e-9);
    EXPECT_NEAR(walked.p.xy[2 * walked.p.n - 2], 9.55, 1e-9);
    EXPECT_GT(max_y(walked.p), 8.9) << "turned back to the corridor after seeing the worker";
    afm_nav_measures_t m;
    ASSERT_EQ(afm_nav_measure(&walked.p, &worker, 1, nullptr, &m), AFM_OK);
    EXPECT_GT(m.min_distance, 1.2) << "never entered their personal space";
    EXPECT_NEAR(m.length, walked.p.length, 1e-9);
    afm_nav_measures_t mt;
    ASSERT_EQ(afm_nav_measure(&thesis.p, &worker, 1, nullptr, &mt), AFM_OK);
    EXPECT_LT(mt.min_distance, 1.2);

    // Nobody there: the shortest path through the gap, no replanning.
    Path alone;
    ASSERT_EQ(afm_navigator_simulate(nav.get(), s, t, nullptr, 0, AFM_NAV_REVEAL_ROBOT, &alone.p, &mode, &det), AFM_OK);
    EXPECT_EQ(det, 0u);
    Path ps;
    afm_path_t chosen{};
    ASSERT_EQ(afm_navigator_start(nav.get(), s, t, &mode, &chosen, &ps.p, nullptr), AFM_OK);
    afm_path_free(&chosen);
    EXPECT_NEAR(alone.p.length, ps.p.length, 1e-9);
    EXPECT_LT(alone.p.length, walked.p.length);

    // A person far from the path is never detected.
    const afm_map_skeleton_t far = person(9.5, 9.5);
    Path still;
    ASSERT_EQ(afm_navigator_simulate(nav.get(), s, t, &far, 1, AFM_NAV_REVEAL_ROBOT, &still.p, &mode, &det), AFM_OK);
    EXPECT_EQ(det, 0u);

    // Errors leave the outputs alone.
    Path none;
    const afm_map_skeleton_t nowhere = person(NAN, 0);
    EXPECT_EQ(afm_navigator_simulate(nav.get(), s, t, &nowhere, 1, AFM_NAV_REVEAL_ROBOT, &none.p, &mode, &det), AFM_EINVAL);
    const double out[2] = {20, 2};
    EXPECT_EQ(afm_navigator_simulate(nav.get(), s, out, nullptr, 0, AFM_NAV_REVEAL_ROBOT, &none.p, &mode, &det), AFM_ERANGE);
    EXPECT_EQ(afm_navigator_simulate(nav.get(), s, t, nullptr, 0, 7, &none.p, &mode, &det), AFM_EINVAL);
    EXPECT_EQ(none.p.xy, nullptr);
}

TEST(NavSim, Alg3FollowsTheGpmdRegardlessOfPeople) {
    Grid obst(100, 40, 0.1), soc(100, 40, 0.1);
    soc.fill(4, 1, 6, 3, 10.0f);
    std::unique_ptr<afm_navigator_t, NavDeleter> nav(afm_navigator_create(&obst.g, &soc.g, nullptr));
    const double s[2] = {0.55, 2.05}, t[2] = {9.55, 2.05};
    const afm_map_skeleton_t worker = person(5.0, 2.0);
    Path walked, pa;
    int mode = -1;
    size_t det = 99;
    ASSERT_EQ(afm_navigator_simulate(nav.get(), s, t, &worker, 1, AFM_NAV_REVEAL_ROBOT, &walked.p, &mode, &det), AFM_OK);
    EXPECT_EQ(mode, AFM_NAV_GPMD);
    EXPECT_EQ(det, 0u);
    afm_path_t chosen{};
    ASSERT_EQ(afm_navigator_start(nav.get(), s, t, &mode, &chosen, nullptr, &pa.p), AFM_OK);
    afm_path_free(&chosen);
    ASSERT_EQ(walked.p.n, pa.p.n);
    EXPECT_TRUE(std::equal(walked.p.xy, walked.p.xy + 2 * walked.p.n, pa.p.xy));
}

} // namespace
