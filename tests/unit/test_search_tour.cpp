// The object-search tour (afm/search.h): the visiting order against brute
// force over all permutations, the improvement moves never lengthening a
// tour, and the tour over planned paths.
#include "afm/search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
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
    double unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
};

// Random points in a 10 m square; the Euclidean distances between them, or,
// when asymmetric, those plus a random extra per direction.
std::vector<double> random_costs(Rng &rng, size_t n, bool asymmetric) {
    std::vector<double> x(n), y(n), c(n * n);
    for (size_t i = 0; i < n; ++i) {
        x[i] = rng.unit() * 10;
        y[i] = rng.unit() * 10;
    }
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < n; ++j)
            c[i * n + j] = i == j ? 0 : std::hypot(x[i] - x[j], y[i] - y[j]) + (asymmetric ? rng.unit() * 3 : 0);
    return c;
}

double cost_of(const std::vector<double> &c, size_t n, const std::vector<size_t> &order) {
    double s = 0;
    for (size_t i = 1; i < order.size(); ++i)
        s += c[order[i - 1] * n + order[i]];
    return s;
}

// The optimum by trying every order of nodes 1..n−1 after node 0.
double brute_force(const std::vector<double> &c, size_t n) {
    std::vector<size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    double best = INFINITY;
    do
        best = std::min(best, cost_of(c, n, perm));
    while (std::next_permutation(perm.begin() + 1, perm.end()));
    return best;
}

std::vector<size_t> run(const std::vector<double> &c, size_t n, size_t exact_max, int improve, double *total) {
    afm_tour_params_t p;
    afm_tour_params_default(&p);
    p.exact_max = exact_max;
    p.improve = improve;
    std::vector<size_t> order(n, 999);
    EXPECT_EQ(afm_search_tour_order(c.data(), n, &p, order.data(), total), AFM_OK) << afm_error_detail();
    // A permutation that starts at 0, whose cost is the total.
    EXPECT_EQ(order[0], 0u);
    std::vector<size_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < n; ++i)
        EXPECT_EQ(sorted[i], i);
    EXPECT_NEAR(*total, cost_of(c, n, order), 1e-9 * (1 + *total));
    return order;
}

TEST(SearchTour, ExactEqualsBruteForce) {
    Rng rng(31);
    afm_tour_params_t d;
    afm_tour_params_default(&d);
    EXPECT_EQ(d.exact_max, 12u);
    EXPECT_EQ(d.improve, 1);
    for (int trial = 0; trial < 300; ++trial) {
        const size_t n = 1 + size_t(trial % 8); // 1..8 nodes
        const std::vector<double> c = random_costs(rng, n, trial % 3 == 0);
        double total;
        run(c, n, 12, 1, &total);
        EXPECT_NEAR(total, brute_force(c, n), 1e-9) << "trial " << trial << ", n " << n;
    }
}

TEST(SearchTour, ImprovementNeverWorsensAndOftenFindsTheOptimum) {
    Rng rng(37);
    int optimal = 0, trials = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const size_t n = 2 + size_t(trial % 6); // 2..7 nodes
        const bool asym = trial % 4 == 0;
        const std::vector<double> c = random_costs(rng, n, asym);
        double nn, improved;
        run(c, n, 0, 0, &nn);
        run(c, n, 0, 1, &improved);
        EXPECT_LE(improved, nn + 1e-12) << "trial " << trial;
        const double opt = brute_force(c, n);
        EXPECT_GE(improved, opt - 1e-9);
        if (!asym) {
            ++trials;
            optimal += improved <= opt + 1e-9;
        }
    }
    // Measured: NN + 2-opt + Or-opt finds the optimum of 283 of these 300
    // symmetric instances (94 %); local search is not exact, but a
    // regression in the moves shows up here.
    EXPECT_GE(optimal, trials * 90 / 100) << optimal << " of " << trials << " optimal";
}

TEST(SearchTour, LargeToursAreTwoOptLocalOptima) {
    Rng rng(41);
    for (int trial = 0; trial < 10; ++trial) {
        const size_t n = 30 + size_t(trial) * 5;
        const std::vector<double> c = random_costs(rng, n, false);
        double nn, improved;
        run(c, n, 12, 0, &nn);
        const std::vector<size_t> t = run(c, n, 12, 1, &improved);
        EXPECT_LT(improved, nn) << "on 30+ random points NN is never 2-opt optimal";
        // No segment reversal shortens the result.
        for (size_t i = 1; i + 1 < n; ++i)
            for (size_t j = i + 1; j < n; ++j) {
                std::vector<size_t> r = t;
                std::reverse(r.begin() + long(i), r.begin() + long(j) + 1);
                EXPECT_GE(cost_of(c, n, r), improved - 1e-9) << "trial " << trial << " reversal " << i << ".." << j;
            }
    }
}

TEST(SearchTour, OrderErrors) {
    const double c[4] = {0, 1, 1, 0};
    size_t order[2];
    double total;
    EXPECT_EQ(afm_search_tour_order(c, 0, nullptr, order, &total), AFM_EINVAL);
    EXPECT_EQ(afm_search_tour_order(nullptr, 2, nullptr, order, &total), AFM_EINVAL);
    const double neg[4] = {0, -1, 1, 0}, nan[4] = {0, NAN, 1, 0};
    EXPECT_EQ(afm_search_tour_order(neg, 2, nullptr, order, &total), AFM_EINVAL);
    EXPECT_EQ(afm_search_tour_order(nan, 2, nullptr, order, &total), AFM_EINVAL);
    afm_tour_params_t p;
    afm_tour_params_default(&p);
    p.exact_max = 17;
    EXPECT_EQ(afm_search_tour_order(c, 2, &p, order, &total), AFM_EINVAL);
    ASSERT_EQ(afm_search_tour_order(c, 1, nullptr, order, &total), AFM_OK);
    EXPECT_EQ(order[0], 0u);
    EXPECT_EQ(total, 0.0);
}

struct PlannerDeleter {
    void operator()(afm_planner_t *p) const { afm_planner_destroy(p); }
};

TEST(SearchTour, TourOverPlannedPaths) {
    // 6 m × 4 m at 0.1 m; a wall at x = 3 with a door at the top, and a
    // closed box in the lower right corner.
    const int nx = 60, ny = 40;
    std::vector<float> cells(size_t(nx) * ny, 0.0f);
    for (int iy = 0; iy < 34; ++iy)
        cells[size_t(iy) * nx + 30] = 1.0f;
    for (int i = 50; i < 60; ++i) {
        cells[size_t(8) * nx + size_t(i)] = 1.0f; // the box's top ...
        cells[size_t(i - 50) * nx + 50] = 1.0f;   // ... and its side
    }
    afm_grid_t og{nx, ny, 0.1, 0.0, 0.0, cells.data()};
    std::unique_ptr<afm_planner_t, PlannerDeleter> pl(afm_planner_create(&og, nullptr));
    ASSERT_TRUE(pl);
    const afm_viewpoint_t vp[] = {
        {5.55, 0.35, 0, 1},  // 0: inside the closed box: unreachable
        {4.05, 0.55, 0, 1},  // 1: right of the wall
        {1.05, 3.55, 0, 1},  // 2: left, near the door
        {3.05, 1.05, 0, 1},  // 3: in the wall: blocked
        {0.55, 0.55, 0, 1},  // 4: left, bottom
        {9.0, 1.0, 0, 1},    // 5: outside the grid
        {5.55, 3.55, 0, 1},  // 6: right, top
    };
    const double start[2] = {0.25, 2.05};
    size_t order[7];
    size_t n_order = 99;
    double total = -1;
    ASSERT_EQ(afm_search_tour(pl.get(), start, vp, 7, 0.0, nullptr, order, &n_order, &total), AFM_OK)
        << afm_error_detail();
    ASSERT_EQ(n_order, 4u);
    std::vector<size_t> got(order, order + n_order), sorted = got;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, (std::vector<size_t>{1, 2, 4, 6}));
    // The total is the sum of the A* path lengths along the order, and no
    // other order of the four is shorter (four nodes: solved exactly).
    auto leg = [&](const double *a, const double *b) {
        afm_path_t p{};
        EXPECT_EQ(afm_planner_plan(pl.get(), a, b, 0.0, &p), AFM_OK);
        const double l = p.length;
        afm_path_free(&p);
        return l;
    };
    double sum = 0;
    const double *prev = start;
    for (size_t k : got) {
        const double here[2] = {vp[k].x, vp[k].y};
        sum += leg(prev, here);
        prev = &vp[k].x;
    }
    EXPECT_NEAR(total, sum, 1e-9);
    std::vector<size_t> perm = {1, 2, 4, 6};
    do {
        double s = 0;
        const double *p0 = start;
        for (size_t k : perm) {
            const double here[2] = {vp[k].x, vp[k].y};
            s += leg(p0, here);
            p0 = &vp[k].x;
        }
        EXPECT_GE(s, total - 1e-9);
    } while (std::next_permutation(perm.begin(), perm.end()));

    // Nothing reachable: an empty tour. A start in the wall: an error.
    ASSERT_EQ(afm_search_tour(pl.get(), start, vp, 1, 0.0, nullptr, order, &n_order, &total), AFM_OK);
    EXPECT_EQ(n_order, 0u);
    EXPECT_EQ(total, 0.0);
    const double in_wall[2] = {3.05, 1.05};
    EXPECT_EQ(afm_search_tour(pl.get(), in_wall, vp, 7, 0.0, nullptr, order, &n_order, &total), AFM_EINVAL);
    EXPECT_EQ(afm_search_tour(pl.get(), start, vp, 7, -1.0, nullptr, order, &n_order, &total), AFM_EINVAL);
}

// On a planner of the cell reading the legs' costs are directed (entering
// a costly viewpoint's cell costs, leaving it does not): the tour's total
// is still the cost of the planned paths along its order, and no order is
// cheaper (five viewpoints: solved exactly).
TEST(SearchTour, TourOnDirectedCellCosts) {
    const int nx = 40, ny = 30;
    std::vector<float> cells(size_t(nx) * ny, 0.0f), soc(size_t(nx) * ny, 0.0f);
    for (int iy = 0; iy < 22; ++iy)
        cells[size_t(iy) * nx + 20] = 1.0f; // a wall with a gap at the top
    const afm_viewpoint_t vp[] = {{0.55, 0.55, 0, 1}, {3.55, 0.55, 0, 1}, {1.55, 2.55, 0, 1},
                                  {3.25, 2.75, 0, 1}, {2.55, 1.25, 0, 1}};
    const float g[] = {9.0f, 0.0f, 4.0f, 1.0f, 7.0f};
    for (size_t k = 0; k < 5; ++k) // a bump of g_S at each viewpoint, g[k] at its cell
        for (int iy = 0; iy < ny; ++iy)
            for (int ix = 0; ix < nx; ++ix) {
                const double dx = (ix + 0.5) * 0.1 - vp[k].x, dy = (iy + 0.5) * 0.1 - vp[k].y;
                float &c = soc[size_t(iy) * nx + size_t(ix)];
                c = std::max(c, float(g[k] * std::exp(-(dx * dx + dy * dy) / 0.08)));
            }
    afm_grid_t og{nx, ny, 0.1, 0.0, 0.0, cells.data()}, sg{nx, ny, 0.1, 0.0, 0.0, soc.data()};
    std::unique_ptr<afm_planner_t, PlannerDeleter> pl(afm_planner_create(&og, &sg));
    ASSERT_TRUE(pl);
    ASSERT_EQ(afm_planner_set_reading(pl.get(), AFM_PLAN_COST_CELL), AFM_OK);
    const double w = 0.05, start[2] = {0.25, 2.05};
    size_t order[5], n_order = 0;
    double total = -1;
    ASSERT_EQ(afm_search_tour(pl.get(), start, vp, 5, w, nullptr, order, &n_order, &total), AFM_OK)
        << afm_error_detail();
    ASSERT_EQ(n_order, 5u);
    auto leg = [&](const double *a, const double *b) {
        afm_path_t p{};
        EXPECT_EQ(afm_planner_plan(pl.get(), a, b, w, &p), AFM_OK);
        const double c = p.cost;
        afm_path_free(&p);
        return c;
    };
    auto tour = [&](const std::vector<size_t> &ord) {
        double sum = 0;
        const double *prev = start;
        for (size_t k : ord) {
            sum += leg(prev, &vp[k].x);
            prev = &vp[k].x;
        }
        return sum;
    };
    EXPECT_NEAR(total, tour(std::vector<size_t>(order, order + 5)), 1e-9 * (1 + total));
    std::vector<size_t> perm = {0, 1, 2, 3, 4};
    double best = INFINITY;
    do
        best = std::min(best, tour(perm));
    while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(total, best, 1e-9 * (1 + best));
    EXPECT_NEAR(leg(&vp[0].x, &vp[1].x) - leg(&vp[1].x, &vp[0].x), w * (g[1] - g[0]), 1e-5)
        << "the legs are directed: they differ by w·(g_S(end) − g_S(start))";
}

} // namespace
