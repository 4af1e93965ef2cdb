// A* with the social cost of eq. 7.2 (afm/plan.h) on a 1000 × 1000 grid
// (50 m × 50 m at 0.05 m), against plain Dijkstra on the same grid, costs
// and moves: the budget of docs/DESIGN is 50 ms per query.
//
// The grid: 15 % of cells blocked at random, a few walls with doors, and a
// social cost field of 300 Gaussian "work spaces" (g_S up to 10). Queries
// run corner to corner (the longest) and between fixed random pairs, with
// w = 1 (the GPMD) and w = 0 (the shortest path).
//
// The peer is Dijkstra as a textbook writes it: std::priority_queue of
// (cost, cell), lazy deletion, stopping when the goal is settled, its
// arrays allocated per query. Before timing, every query runs through both
// and the bench aborts unless the costs agree to 1e-9.
#include "bench_util.h"

#include "afm/plan.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr int kN = 1000;
constexpr double kRes = 0.05;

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

struct World {
    std::vector<float> obst, soc;
    afm_grid_t og{}, sg{};
    afm_planner_t *planner = nullptr;
    std::vector<std::pair<int, int>> queries; // (start cell, goal cell)

    World() : obst(size_t(kN) * kN, 0.0f), soc(size_t(kN) * kN, 0.0f) {
        Rng rng(2024);
        for (float &v : obst)
            v = rng.unit() < 0.15 ? 1.0f : 0.0f;
        // Walls every 100 cells along x and y: 10 × 10 rooms of 5 m, a 1 m door
        // in the middle of every wall.
        for (int k = 100; k < kN; k += 100)
            for (int i = 0; i < kN; ++i) {
                const bool door = (i % 100) >= 40 && (i % 100) < 60;
                if (!door) {
                    obst[size_t(i) * kN + size_t(k)] = 1.0f;
                    obst[size_t(k) * kN + size_t(i)] = 1.0f;
                }
            }
        for (int b = 0; b < 300; ++b) {
            const double cx = rng.unit() * kN, cy = rng.unit() * kN, r = 8 + rng.unit() * 30;
            const int x0 = std::max(0, int(cx - 3 * r)), x1 = std::min(kN - 1, int(cx + 3 * r));
            const int y0 = std::max(0, int(cy - 3 * r)), y1 = std::min(kN - 1, int(cy + 3 * r));
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
                    float &c = soc[size_t(y) * kN + size_t(x)];
                    c = float(std::min(10.0, double(c) + 10.0 * std::exp(-d2 / (2 * r * r))));
                }
        }
        auto cell = [](int x, int y) { return y * kN + x; };
        queries.push_back({cell(2, 2), cell(kN - 3, kN - 3)});
        for (int q = 0; q < 8; ++q)
            queries.push_back({int(rng.next() % (uint64_t(kN) * kN)), int(rng.next() % (uint64_t(kN) * kN))});
        // Clear a 7 × 7 patch around every end so that each query connects.
        for (auto &q : queries)
            for (int c : {q.first, q.second})
                for (int dy = -3; dy <= 3; ++dy)
                    for (int dx = -3; dx <= 3; ++dx) {
                        const int x = c % kN + dx, y = c / kN + dy;
                        if (x >= 0 && y >= 0 && x < kN && y < kN)
                            obst[size_t(y) * kN + size_t(x)] = 0.0f;
                    }
        og = afm_grid_t{kN, kN, kRes, 0.0, 0.0, obst.data()};
        sg = og;
        sg.cells = soc.data();
        planner = afm_planner_create(&og, &sg);
        if (!planner)
            afm_bench::die("plan: afm_planner_create: %s", afm_error_detail());
    }
    ~World() { afm_planner_destroy(planner); }

    void centre(int cell, double xy[2]) const {
        xy[0] = (cell % kN + 0.5) * kRes;
        xy[1] = (cell / kN + 0.5) * kRes;
    }
};

World &world() {
    static World w;
    return w;
}

// The peer: textbook Dijkstra with the same moves and step costs.
double dijkstra(const World &wd, int s, int t, double w) {
    const float *ob = wd.obst.data(), *sc = wd.soc.data();
    std::vector<double> dist(size_t(kN) * kN, std::numeric_limits<double>::infinity());
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> pq;
    dist[size_t(s)] = 0;
    pq.push({0.0, s});
    auto blocked = [&](int x, int y) { return x < 0 || y < 0 || x >= kN || y >= kN || ob[y * kN + x] >= 0.5f; };
    while (!pq.empty()) {
        auto [d, i] = pq.top();
        pq.pop();
        if (d > dist[size_t(i)])
            continue;
        if (i == t)
            return d;
        const int x = i % kN, y = i / kN;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                if ((dx == 0 && dy == 0) || blocked(x + dx, y + dy))
                    continue;
                if (dx != 0 && dy != 0 && (blocked(x + dx, y) || blocked(x, y + dy)))
                    continue;
                const int j = (y + dy) * kN + x + dx;
                const double l = (dx != 0 && dy != 0) ? kRes * std::sqrt(2.0) : kRes;
                const double nd = d + l * (1 + w * 0.5 * (double(sc[i]) + double(sc[j])));
                if (nd < dist[size_t(j)]) {
                    dist[size_t(j)] = nd;
                    pq.push({nd, j});
                }
            }
    }
    return std::numeric_limits<double>::infinity();
}

std::once_flag checked;

// Every query through both; abort on any disagreement.
void check() {
    World &wd = world();
    for (size_t q = 0; q < wd.queries.size(); ++q)
        for (double w : {0.0, 1.0}) {
            double s[2], t[2];
            wd.centre(wd.queries[q].first, s);
            wd.centre(wd.queries[q].second, t);
            afm_path_t p{};
            const int rc = afm_planner_plan(wd.planner, s, t, w, &p);
            const double want = dijkstra(wd, wd.queries[q].first, wd.queries[q].second, w);
            if (rc != AFM_OK)
                afm_bench::die("plan: query %zu: %s", q, afm_error_detail());
            if (std::fabs(p.cost - want) > 1e-9 * (1 + want))
                afm_bench::die("plan: query %zu, w %g: A* cost %.12g, Dijkstra %.12g", q, w, p.cost, want);
            std::fprintf(stderr, "plan: query %zu w %g: length %.2f m, cost %.2f, %zu cells expanded of %d\n", q, w,
                         p.length, p.cost, afm_planner_expanded(wd.planner), kN * kN);
            afm_path_free(&p);
        }
}

// q < 0: every random pair in turn (the time is per query).
void bm_astar(benchmark::State &state, int q, double w) {
    std::call_once(checked, check);
    World &wd = world();
    size_t k = 0;
    for (auto _ : state) {
        const size_t qi = q >= 0 ? size_t(q) : 1 + (k++ % (wd.queries.size() - 1));
        double s[2], t[2];
        wd.centre(wd.queries[qi].first, s);
        wd.centre(wd.queries[qi].second, t);
        afm_path_t p{};
        const int rc = afm_planner_plan(wd.planner, s, t, w, &p);
        if (rc != AFM_OK && rc != AFM_ENOTFOUND)
            afm_bench::die("plan: %s", afm_error_detail());
        benchmark::DoNotOptimize(p.cost);
        afm_path_free(&p);
    }
}

void bm_dijkstra(benchmark::State &state, int q, double w) {
    std::call_once(checked, check);
    World &wd = world();
    size_t k = 0;
    for (auto _ : state) {
        const size_t qi = q >= 0 ? size_t(q) : 1 + (k++ % (wd.queries.size() - 1));
        benchmark::DoNotOptimize(dijkstra(wd, wd.queries[qi].first, wd.queries[qi].second, w));
    }
}

bool register_all() {
    struct Case {
        const char *name;
        int q;
        double w;
    };
    const Case cases[] = {{"corner_w1", 0, 1.0}, {"corner_w0", 0, 0.0}, {"random_w1", -1, 1.0}};
    for (const Case &c : cases) {
        const std::string mine = std::string("plan/afm_astar/") + c.name, peer = std::string("plan/dijkstra/") + c.name;
        benchmark::RegisterBenchmark(mine.c_str(), bm_astar, c.q, c.w)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark(peer.c_str(), bm_dijkstra, c.q, c.w)->Unit(benchmark::kMillisecond)->UseRealTime();
        afm_bench::peer(mine, peer);
    }
    return true;
}

const bool registered = register_all();

} // namespace
