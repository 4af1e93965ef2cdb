// The A* planner (afm/plan.h) against a plain Dijkstra oracle on random
// grids, the validity of every path it returns, and its argument errors.
#include "afm/plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace {

// splitmix64: a fixed, portable random sequence.
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed) {}
    uint64_t next() {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    int uniform(int lo, int hi) { return lo + int(next() % uint64_t(hi - lo + 1)); } // [lo, hi]
    double unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }       // [0, 1)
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
    float at(int ix, int iy) const { return cells[size_t(iy) * size_t(g.nx) + size_t(ix)]; }
    void centre(int ix, int iy, double xy[2]) const {
        xy[0] = g.origin_x + (ix + 0.5) * g.resolution;
        xy[1] = g.origin_y + (iy + 0.5) * g.resolution;
    }
};

struct PlannerDeleter {
    void operator()(afm_planner_t *p) const { afm_planner_destroy(p); }
};
using Planner = std::unique_ptr<afm_planner_t, PlannerDeleter>;

// The oracle: Dijkstra from (sx, sy) over the same moves and step costs as
// afm/plan.h defines them (8 neighbours, no corner cutting; a step u→v
// costs ℓ·(1 + w·(g_S(u) + g_S(v))/2) in the line reading and ℓ + w·g_S(v)
// in the cell reading, each written out as the header says, directed), with
// a std::priority_queue and no heuristic. Returns every cell's cost,
// INFINITY where unreachable.
std::vector<double> dijkstra(const Grid &obst, const Grid &soc, int sx, int sy, double w,
                             int reading = AFM_PLAN_COST_LINE) {
    const int nx = obst.g.nx, ny = obst.g.ny;
    const double res = obst.g.resolution;
    auto blocked = [&](int x, int y) { return x < 0 || y < 0 || x >= nx || y >= ny || !(obst.at(x, y) < 0.5f); };
    std::vector<double> dist(size_t(nx) * size_t(ny), std::numeric_limits<double>::infinity());
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> pq;
    dist[size_t(sy * nx + sx)] = 0;
    pq.push({0.0, sy * nx + sx});
    while (!pq.empty()) {
        auto [d, i] = pq.top();
        pq.pop();
        if (d > dist[size_t(i)])
            continue;
        const int x = i % nx, y = i / nx;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                if (dx == 0 && dy == 0)
                    continue;
                const int vx = x + dx, vy = y + dy;
                if (blocked(vx, vy))
                    continue;
                if (dx != 0 && dy != 0 && (blocked(x + dx, y) || blocked(x, y + dy)))
                    continue;
                const double l = (dx != 0 && dy != 0) ? res * std::sqrt(2.0) : res;
                const double nd = reading == AFM_PLAN_COST_CELL
                                      ? d + l + w * double(soc.at(vx, vy))
                                      : d + l * (1 + w * 0.5 * (double(soc.at(x, y)) + double(soc.at(vx, vy))));
                const size_t j = size_t(vy * nx + vx);
                if (nd < dist[j]) {
                    dist[j] = nd;
                    pq.push({nd, int(j)});
                }
            }
    }
    return dist;
}

// Checks that path runs from the centre of cell s to that of cell t through
// free, 8-adjacent cells without cutting corners, and that its length,
// social and cost fields match its points.
void expect_valid_path(const afm_path_t &p, const Grid &obst, const Grid &soc, int sx, int sy, int tx, int ty,
                       double w, const std::string &what, int reading = AFM_PLAN_COST_LINE) {
    ASSERT_GE(p.n, 1u) << what;
    const double res = obst.g.resolution;
    auto cell = [&](size_t i, int *ix, int *iy) {
        *ix = int(std::floor((p.xy[2 * i] - obst.g.origin_x) / res));
        *iy = int(std::floor((p.xy[2 * i + 1] - obst.g.origin_y) / res));
    };
    int ix, iy;
    cell(0, &ix, &iy);
    EXPECT_EQ(ix, sx) << what;
    EXPECT_EQ(iy, sy) << what;
    cell(p.n - 1, &ix, &iy);
    EXPECT_EQ(ix, tx) << what;
    EXPECT_EQ(iy, ty) << what;
    double length = 0, social = 0, entered = 0;
    for (size_t i = 0; i < p.n; ++i) {
        cell(i, &ix, &iy);
        ASSERT_TRUE(ix >= 0 && iy >= 0 && ix < obst.g.nx && iy < obst.g.ny) << what << " point " << i;
        EXPECT_LT(obst.at(ix, iy), 0.5f) << what << ": point " << i << " in a blocked cell";
        double c[2];
        obst.centre(ix, iy, c);
        EXPECT_NEAR(p.xy[2 * i], c[0], 1e-9) << what;
        EXPECT_NEAR(p.xy[2 * i + 1], c[1], 1e-9) << what;
        if (i == 0)
            continue;
        int px, py;
        cell(i - 1, &px, &py);
        const int dx = ix - px, dy = iy - py;
        ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx != 0 || dy != 0))
            << what << ": step " << i << " is not a move to a neighbour";
        if (dx != 0 && dy != 0) {
            EXPECT_LT(obst.at(px + dx, py), 0.5f) << what << ": step " << i << " cuts a corner";
            EXPECT_LT(obst.at(px, py + dy), 0.5f) << what << ": step " << i << " cuts a corner";
        }
        const double l = (dx != 0 && dy != 0) ? res * std::sqrt(2.0) : res;
        length += l;
        social += l * 0.5 * (double(soc.at(px, py)) + double(soc.at(ix, iy)));
        entered += double(soc.at(ix, iy));
    }
    EXPECT_NEAR(p.length, length, 1e-9 * (1 + length)) << what;
    EXPECT_NEAR(p.social, social, 1e-9 * (1 + social)) << what;
    const double cost = length + w * (reading == AFM_PLAN_COST_CELL ? entered : social);
    EXPECT_NEAR(p.cost, cost, 1e-9 * (1 + p.cost)) << what;
}

// A random grid: obstacles with the given density, a social cost field of
// blobs (zero in most places, so that plateaus and ties occur).
void random_world(Rng &rng, Grid &obst, Grid &soc, double density) {
    for (float &v : obst.cells)
        v = rng.unit() < density ? 1.0f : 0.0f;
    const int blobs = rng.uniform(0, 4);
    for (int b = 0; b < blobs; ++b) {
        const double cx = rng.unit() * obst.g.nx, cy = rng.unit() * obst.g.ny, r = 1 + rng.unit() * 6;
        const double amp = 1 + rng.unit() * 9;
        for (int iy = 0; iy < obst.g.ny; ++iy)
            for (int ix = 0; ix < obst.g.nx; ++ix) {
                const double d2 = (ix - cx) * (ix - cx) + (iy - cy) * (iy - cy);
                float &c = soc.at(ix, iy);
                c = float(std::min(10.0, double(c) + amp * std::exp(-d2 / (2 * r * r))));
            }
    }
    if (rng.unit() < 0.3) // sometimes a few cells at the maximum
        for (int k = 0; k < 5; ++k)
            soc.at(rng.uniform(0, obst.g.nx - 1), rng.uniform(0, obst.g.ny - 1)) = 10.0f;
}

// Both readings of eq. 7.2, each against its own oracle. w = 0 is the
// one-sided search, 0 < w the bidirectional one, w = 1e4 the heap (too many
// buckets). The cell reading's costs are directed, and its bidirectional
// search runs on a symmetric stand-in (engine.cpp), so every path is also
// planned back from the target and checked against a Dijkstra from there.
TEST(Plan, AStarCostEqualsDijkstraOnRandomGrids) {
    Rng rng(7);
    int queries = 0, reachable = 0, reversed = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const int nx = rng.uniform(1, 40), ny = rng.uniform(1, 40);
        const double res = 0.05 + rng.unit() * 0.2;
        Grid obst(nx, ny, res, -3 + rng.unit() * 6, -3 + rng.unit() * 6, 0.0f);
        Grid soc(nx, ny, res, obst.g.origin_x, obst.g.origin_y, 0.0f);
        random_world(rng, obst, soc, rng.unit() * 0.45);
        for (const int reading : {AFM_PLAN_COST_LINE, AFM_PLAN_COST_CELL}) {
            const double ws[] = {0.0, 0.5, 1.0, 3.0, 1e4};
            const double cell_ws[] = {0.0, 0.01, 0.1, 3.0, 1e4};
            for (int q = 0; q < 5; ++q) {
                int sx = rng.uniform(0, nx - 1), sy = rng.uniform(0, ny - 1);
                obst.at(sx, sy) = 0.0f; // free the start in the oracle's view too
                Planner p2(afm_planner_create(&obst.g, &soc.g));
                ASSERT_TRUE(p2) << afm_error_detail();
                ASSERT_EQ(afm_planner_set_reading(p2.get(), reading), AFM_OK);
                const double w = reading == AFM_PLAN_COST_CELL ? cell_ws[q] : ws[q];
                const std::vector<double> dist = dijkstra(obst, soc, sx, sy, w, reading);
                double s[2];
                obst.centre(sx, sy, s);
                for (int k = 0; k < 5; ++k) {
                    const int tx = rng.uniform(0, nx - 1), ty = rng.uniform(0, ny - 1);
                    double t[2];
                    obst.centre(tx, ty, t);
                    const std::string what = std::string(reading == AFM_PLAN_COST_CELL ? "cell" : "line") +
                                             " trial " + std::to_string(trial) + " w " + std::to_string(w) + " (" +
                                             std::to_string(sx) + "," + std::to_string(sy) + ")->(" +
                                             std::to_string(tx) + "," + std::to_string(ty) + ")";
                    afm_path_t path{};
                    const int rc = afm_planner_plan(p2.get(), s, t, w, &path);
                    ++queries;
                    if (obst.at(tx, ty) >= 0.5f) {
                        EXPECT_EQ(rc, AFM_EINVAL) << what;
                        continue;
                    }
                    const double want = dist[size_t(ty * nx + tx)];
                    if (std::isinf(want)) {
                        EXPECT_EQ(rc, AFM_ENOTFOUND) << what;
                        continue;
                    }
                    ASSERT_EQ(rc, AFM_OK) << what << ": " << afm_error_detail();
                    ++reachable;
                    EXPECT_NEAR(path.cost, want, 1e-9 * (1 + want)) << what;
                    expect_valid_path(path, obst, soc, sx, sy, tx, ty, w, what, reading);
                    afm_path_free(&path);
                    EXPECT_EQ(path.xy, nullptr);
                    if (reading != AFM_PLAN_COST_CELL)
                        continue;
                    // Back from the target: its own oracle, not the identity
                    // the planner relies on.
                    const double back = dijkstra(obst, soc, tx, ty, w, reading)[size_t(sy * nx + sx)];
                    ASSERT_EQ(afm_planner_plan(p2.get(), t, s, w, &path), AFM_OK) << what << " back";
                    EXPECT_NEAR(path.cost, back, 1e-9 * (1 + back)) << what << " back";
                    expect_valid_path(path, obst, soc, tx, ty, sx, sy, w, what + " back", reading);
                    afm_path_free(&path);
                    reversed += double(soc.at(sx, sy)) != double(soc.at(tx, ty)) && w > 0;
                }
            }
        }
    }
    EXPECT_GT(reachable, queries / 3) << "the random grids should mostly connect";
    EXPECT_GT(reversed, 100) << "the cell reading should often be tested where its two directions differ";
}

TEST(Plan, CostsMatchDijkstraForManyTargets) {
    Rng rng(11);
    for (int trial = 0; trial < 60; ++trial) {
        const int nx = rng.uniform(2, 30), ny = rng.uniform(2, 30);
        Grid obst(nx, ny, 0.1, 0, 0, 0.0f), soc(nx, ny, 0.1, 0, 0, 0.0f);
        random_world(rng, obst, soc, rng.unit() * 0.4);
        const int sx = rng.uniform(0, nx - 1), sy = rng.uniform(0, ny - 1);
        obst.at(sx, sy) = 0.0f;
        std::vector<double> targets;
        std::vector<int> cells;
        for (int k = 0; k < 8; ++k) {
            const int tx = rng.uniform(0, nx - 1), ty = rng.uniform(0, ny - 1);
            obst.at(tx, ty) = 0.0f;
            double t[2];
            obst.centre(tx, ty, t);
            targets.insert(targets.end(), t, t + 2);
            cells.push_back(ty * nx + tx);
        }
        const double w = rng.unit() * 2;
        const int reading = trial % 2 ? AFM_PLAN_COST_CELL : AFM_PLAN_COST_LINE;
        const std::vector<double> dist = dijkstra(obst, soc, sx, sy, w, reading);
        Planner pl(afm_planner_create(&obst.g, &soc.g));
        ASSERT_TRUE(pl);
        ASSERT_EQ(afm_planner_set_reading(pl.get(), reading), AFM_OK);
        ASSERT_EQ(afm_planner_reading(pl.get()), reading);
        double s[2];
        obst.centre(sx, sy, s);
        std::vector<double> costs(cells.size());
        ASSERT_EQ(afm_planner_costs(pl.get(), s, targets.data(), cells.size(), w, costs.data()), AFM_OK)
            << afm_error_detail();
        for (size_t k = 0; k < cells.size(); ++k) {
            const double want = dist[size_t(cells[k])];
            if (std::isinf(want))
                EXPECT_TRUE(std::isinf(costs[k])) << "trial " << trial << " target " << k;
            else
                EXPECT_NEAR(costs[k], want, 1e-9 * (1 + want)) << "trial " << trial << " target " << k;
        }
    }
}

TEST(Plan, HeuristicSavesExpansionsInOpenSpace) {
    Grid obst(200, 200, 0.05, 0, 0, 0.0f);
    Planner pl(afm_planner_create(&obst.g, nullptr));
    ASSERT_TRUE(pl);
    const double s[2] = {0.5, 0.5}, t[2] = {9.5, 9.5};
    afm_path_t p{};
    ASSERT_EQ(afm_planner_plan(pl.get(), s, t, 1.0, &p), AFM_OK);
    EXPECT_NEAR(p.length, 180 * 0.05 * std::sqrt(2.0), 1e-9);
    EXPECT_EQ(p.n, 181u);
    // Dijkstra to the same goal settles every cell nearer than it; A* with
    // its octile heuristic a small share of them.
    const size_t astar = afm_planner_expanded(pl.get());
    double c;
    ASSERT_EQ(afm_planner_costs(pl.get(), s, t, 1, 1.0, &c), AFM_OK);
    EXPECT_NEAR(c, p.cost, 1e-9);
    const size_t dijkstra = afm_planner_expanded(pl.get());
    EXPECT_GT(dijkstra, 39000u);
    EXPECT_LT(astar, dijkstra / 10) << astar << " cells expanded by A*, " << dijkstra << " by Dijkstra";
    afm_path_free(&p);
}

TEST(Plan, BidirectionalSearchSettlesFewerCellsUnderASocialCost) {
    // A uniform social cost makes every metre cost 6 at w = 1, so the octile
    // heuristic (1 per metre) barely guides: one-sided A* would settle
    // nearly Dijkstra's disc; from both ends, two discs of half the radius.
    Grid obst(200, 200, 0.05, 0, 0, 0.0f), soc(200, 200, 0.05, 0, 0, 5.0f);
    Planner pl(afm_planner_create(&obst.g, &soc.g));
    ASSERT_TRUE(pl);
    const double s[2] = {2.5, 5.0}, t[2] = {7.5, 5.0};
    afm_path_t p{};
    ASSERT_EQ(afm_planner_plan(pl.get(), s, t, 1.0, &p), AFM_OK);
    EXPECT_NEAR(p.cost, 6.0 * 5.0, 1e-9);
    const size_t both = afm_planner_expanded(pl.get());
    double c;
    ASSERT_EQ(afm_planner_costs(pl.get(), s, t, 1, 1.0, &c), AFM_OK);
    EXPECT_NEAR(c, p.cost, 1e-9);
    const size_t dijkstra = afm_planner_expanded(pl.get());
    EXPECT_LT(both, dijkstra * 6 / 10) << both << " cells expanded from both ends, " << dijkstra << " by Dijkstra";
    afm_path_free(&p);
}

TEST(Plan, SocialCostBendsThePathAndWeightZeroIgnoresIt) {
    // A 3 m corridor-free room with a costly band across the straight line.
    Grid obst(60, 40, 0.05, 0, 0, 0.0f), soc(60, 40, 0.05, 0, 0, 0.0f);
    for (int iy = 0; iy < 30; ++iy)
        for (int ix = 28; ix < 32; ++ix)
            soc.at(ix, iy) = 10.0f;
    Planner pl(afm_planner_create(&obst.g, &soc.g));
    ASSERT_TRUE(pl);
    const double s[2] = {0.5, 0.5}, t[2] = {2.5, 0.5};
    afm_path_t shortest{}, social{};
    ASSERT_EQ(afm_planner_plan(pl.get(), s, t, 0.0, &shortest), AFM_OK);
    ASSERT_EQ(afm_planner_plan(pl.get(), s, t, 1.0, &social), AFM_OK);
    EXPECT_NEAR(shortest.length, 2.0, 1e-9);
    EXPECT_GT(shortest.social, 0.0);
    EXPECT_EQ(social.social, 0.0) << "a detour above the band costs nothing";
    EXPECT_GT(social.length, shortest.length);
    EXPECT_LT(social.cost, shortest.length + 1.0 * shortest.social);
    afm_path_free(&shortest);
    afm_path_free(&social);
}

TEST(Plan, StartEqualsGoal) {
    Grid obst(5, 5, 0.1, 0, 0, 0.0f);
    Planner pl(afm_planner_create(&obst.g, nullptr));
    const double s[2] = {0.21, 0.22}, t[2] = {0.29, 0.28};
    afm_path_t p{};
    ASSERT_EQ(afm_planner_plan(pl.get(), s, t, 1.0, &p), AFM_OK);
    EXPECT_EQ(p.n, 1u);
    EXPECT_EQ(p.length, 0.0);
    EXPECT_EQ(p.cost, 0.0);
    EXPECT_NEAR(p.xy[0], 0.25, 1e-12);
    afm_path_free(&p);
}

TEST(Plan, NoCornerCutting) {
    // Two blocked cells touching at a corner: the diagonal between them is
    // closed, so the path goes round.
    Grid obst(2, 2, 1.0, 0, 0, 0.0f);
    obst.at(1, 0) = 1.0f;
    obst.at(0, 1) = 1.0f;
    Planner pl(afm_planner_create(&obst.g, nullptr));
    const double s[2] = {0.5, 0.5}, t[2] = {1.5, 1.5};
    afm_path_t p{};
    EXPECT_EQ(afm_planner_plan(pl.get(), s, t, 0.0, &p), AFM_ENOTFOUND);
    EXPECT_NE(std::string(afm_error_detail()).find("not reachable"), std::string::npos) << afm_error_detail();
}

TEST(Plan, Errors) {
    Grid obst(10, 10, 0.1, 1.0, 2.0, 0.0f);
    for (int iy = 0; iy < 10; ++iy)
        obst.at(5, iy) = 1.0f; // a wall splitting the map
    obst.at(2, 2) = NAN;       // unknown counts as blocked
    obst.at(3, 3) = -1.0f;     // ROS's "unknown" too
    Planner pl(afm_planner_create(&obst.g, nullptr));
    ASSERT_TRUE(pl);
    afm_path_t p{};
    const double s[2] = {1.05, 2.05}, left[2] = {1.35, 2.85}, right[2] = {1.95, 2.95};
    EXPECT_EQ(afm_planner_plan(pl.get(), s, left, 0.0, &p), AFM_OK);
    afm_path_free(&p);

    EXPECT_EQ(afm_planner_plan(pl.get(), s, right, 0.0, &p), AFM_ENOTFOUND);
    EXPECT_EQ(p.xy, nullptr) << "outputs untouched on failure";

    const double outside[2] = {0.99, 2.5};
    EXPECT_EQ(afm_planner_plan(pl.get(), outside, left, 0.0, &p), AFM_ERANGE);
    EXPECT_NE(std::string(afm_error_detail()).find("start (0.99, 2.5) is outside"), std::string::npos)
        << afm_error_detail();
    const double far_goal[2] = {1.5, 3.0}; // y = 3.0 is the grid's upper edge, outside
    EXPECT_EQ(afm_planner_plan(pl.get(), s, far_goal, 0.0, &p), AFM_ERANGE);
    EXPECT_NE(std::string(afm_error_detail()).find("goal"), std::string::npos) << afm_error_detail();
    const double nan_pt[2] = {NAN, 2.5};
    EXPECT_EQ(afm_planner_plan(pl.get(), nan_pt, left, 0.0, &p), AFM_ERANGE);

    const double in_wall[2] = {1.55, 2.55};
    EXPECT_EQ(afm_planner_plan(pl.get(), s, in_wall, 0.0, &p), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("goal (1.55, 2.55) lies in the blocked cell (5, 5)"),
              std::string::npos)
        << afm_error_detail();
    const double in_nan[2] = {1.25, 2.25}, in_unknown[2] = {1.35, 2.35};
    EXPECT_EQ(afm_planner_plan(pl.get(), in_nan, left, 0.0, &p), AFM_EINVAL);
    EXPECT_EQ(afm_planner_plan(pl.get(), s, in_unknown, 0.0, &p), AFM_EINVAL);

    EXPECT_EQ(afm_planner_plan(pl.get(), s, left, -1.0, &p), AFM_EINVAL);
    EXPECT_EQ(afm_planner_plan(pl.get(), s, left, INFINITY, &p), AFM_EINVAL);
    EXPECT_EQ(afm_planner_plan(nullptr, s, left, 0.0, &p), AFM_EINVAL);
    EXPECT_EQ(afm_planner_plan(pl.get(), s, left, 0.0, nullptr), AFM_EINVAL);
    EXPECT_EQ(p.xy, nullptr);

    double c[2];
    EXPECT_EQ(afm_planner_costs(pl.get(), s, in_wall, 1, 0.0, c), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("target 0"), std::string::npos) << afm_error_detail();
    const double two[4] = {left[0], left[1], right[0], right[1]};
    ASSERT_EQ(afm_planner_costs(pl.get(), s, two, 2, 0.0, c), AFM_OK);
    EXPECT_TRUE(std::isfinite(c[0]));
    EXPECT_TRUE(std::isinf(c[1]));
    EXPECT_EQ(afm_planner_costs(pl.get(), s, nullptr, 0, 0.0, nullptr), AFM_OK);

    EXPECT_EQ(afm_planner_reading(pl.get()), AFM_PLAN_COST_LINE) << "the default reading";
    EXPECT_EQ(afm_planner_set_reading(pl.get(), 2), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("cost reading 2"), std::string::npos) << afm_error_detail();
    EXPECT_EQ(afm_planner_reading(pl.get()), AFM_PLAN_COST_LINE) << "unchanged on failure";
    EXPECT_EQ(afm_planner_set_reading(nullptr, AFM_PLAN_COST_CELL), AFM_EINVAL);
    EXPECT_EQ(afm_planner_reading(nullptr), -1);
}

// The cell reading charges the cell entered, once per step whatever its
// length: on one row of cells with g_S = 2 in the middle one, w = 0.5 adds
// exactly 1 to the length, against 0.5·2·0.1 = 0.1 in the line reading
// (the middle cell's cost met over one cell's length).
TEST(Plan, CellReadingChargesTheCellEntered) {
    Grid obst(3, 1, 0.1, 0, 0, 0.0f), soc(3, 1, 0.1, 0, 0, 0.0f);
    soc.at(1, 0) = 2.0f;
    Planner pl(afm_planner_create(&obst.g, &soc.g));
    ASSERT_TRUE(pl);
    const double a[2] = {0.05, 0.05}, b[2] = {0.25, 0.05}, m[2] = {0.15, 0.05};
    afm_path_t p{};
    ASSERT_EQ(afm_planner_plan(pl.get(), a, b, 0.5, &p), AFM_OK);
    EXPECT_NEAR(p.cost, 0.2 + 0.1, 1e-12);
    afm_path_free(&p);
    ASSERT_EQ(afm_planner_set_reading(pl.get(), AFM_PLAN_COST_CELL), AFM_OK);
    ASSERT_EQ(afm_planner_plan(pl.get(), a, b, 0.5, &p), AFM_OK);
    EXPECT_NEAR(p.cost, 0.2 + 1.0, 1e-12);
    EXPECT_NEAR(p.social, 0.2, 1e-12) << "social is the line integral in either reading";
    afm_path_free(&p);
    // Directed: into the expensive cell costs its g_S, out of it nothing.
    double c = 0;
    ASSERT_EQ(afm_planner_costs(pl.get(), a, m, 1, 0.5, &c), AFM_OK);
    EXPECT_NEAR(c, 0.1 + 1.0, 1e-12);
    ASSERT_EQ(afm_planner_costs(pl.get(), m, a, 1, 0.5, &c), AFM_OK);
    EXPECT_NEAR(c, 0.1, 1e-12);
    ASSERT_EQ(afm_planner_plan(pl.get(), m, a, 0.5, &p), AFM_OK);
    EXPECT_NEAR(p.cost, 0.1, 1e-12);
    afm_path_free(&p);
}

TEST(Plan, CreateChecksItsGrids) {
    Grid obst(10, 10, 0.1, 0, 0, 0.0f), soc(10, 10, 0.1, 0, 0, 0.0f);
    EXPECT_EQ(afm_planner_create(nullptr, nullptr), nullptr);
    afm_grid_t bad = obst.g;
    bad.resolution = 0;
    EXPECT_EQ(afm_planner_create(&bad, nullptr), nullptr);
    bad = obst.g;
    bad.cells = nullptr;
    EXPECT_EQ(afm_planner_create(&bad, nullptr), nullptr);

    Grid other(10, 11, 0.1, 0, 0, 0.0f);
    EXPECT_EQ(afm_planner_create(&obst.g, &other.g), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("social cost grid"), std::string::npos) << afm_error_detail();
    soc.at(3, 4) = 10.5f;
    EXPECT_EQ(afm_planner_create(&obst.g, &soc.g), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("cell (3, 4)"), std::string::npos) << afm_error_detail();
    soc.at(3, 4) = NAN;
    EXPECT_EQ(afm_planner_create(&obst.g, &soc.g), nullptr);
    soc.at(3, 4) = 10.0f;

    Planner pl(afm_planner_create(&obst.g, &soc.g));
    ASSERT_TRUE(pl);
    EXPECT_EQ(afm_planner_set_social(pl.get(), &other.g), AFM_EMISMATCH);
    afm_grid_t og{}, sg{};
    ASSERT_EQ(afm_planner_grids(pl.get(), &og, &sg), AFM_OK);
    EXPECT_EQ(sg.cells[4 * 10 + 3], 10.0f) << "unchanged by the failed set_social";
    EXPECT_EQ(og.nx, 10);
    ASSERT_EQ(afm_planner_set_social(pl.get(), nullptr), AFM_OK);
    ASSERT_EQ(afm_planner_grids(pl.get(), nullptr, &sg), AFM_OK);
    EXPECT_EQ(sg.cells[4 * 10 + 3], 0.0f);
    afm_planner_destroy(nullptr);
}

TEST(Plan, ReusedPlannerGivesTheSameAnswers) {
    // Buffers are stamped per query: a second run of the same query, after
    // other queries, must give the same path point for point.
    Rng rng(3);
    Grid obst(50, 50, 0.1, 0, 0, 0.0f), soc(50, 50, 0.1, 0, 0, 0.0f);
    random_world(rng, obst, soc, 0.2);
    obst.at(1, 1) = 0;
    obst.at(48, 48) = 0;
    obst.at(10, 40) = 0;
    Planner pl(afm_planner_create(&obst.g, &soc.g));
    const double s[2] = {0.15, 0.15}, t[2] = {4.85, 4.85}, u[2] = {1.05, 4.05};
    afm_path_t a{}, b{}, c{};
    ASSERT_EQ(afm_planner_plan(pl.get(), s, t, 1.0, &a), AFM_OK) << afm_error_detail();
    ASSERT_EQ(afm_planner_plan(pl.get(), u, t, 0.3, &c), AFM_OK) << afm_error_detail();
    afm_path_free(&c);
    ASSERT_EQ(afm_planner_plan(pl.get(), s, t, 1.0, &b), AFM_OK);
    ASSERT_EQ(a.n, b.n);
    EXPECT_EQ(std::memcmp(a.xy, b.xy, a.n * 2 * sizeof(double)), 0);
    EXPECT_EQ(a.cost, b.cost);
    afm_path_free(&a);
    afm_path_free(&b);
}

} // namespace
