// The exact EDT (afm/edt.h) against dynamicEDT3D, the distance map of the
// OctoMap project (Lau, Sprunk & Burgard, "Efficient grid-based spatial
// representations for robot navigation in dynamic environments", RAS 2013),
// on the same grids: a furnished room at 0.10 m and at 0.05 m, and random
// occupancy.
//
// dynamicEDT3D is a brushfire propagation of nearest obstacles, cut off at
// a maximum distance. It gets the squared grid diagonal as that maximum, so
// that it computes the full transform like afm does; we time only its
// initializeMap + update (the distance computation), not the building of
// the bool*** grid it takes as input nor its destructor.
//
// Before any timing, each grid is run once through both and the distances
// compared: dynamicEDT3D's distance is to a real obstacle cell, so it can
// never be below the exact one, and it is known to be slightly above it at
// a few cells where propagation through the 26-neighbourhood keeps a
// suboptimal obstacle. The bench aborts if it is ever below, or above by
// more than kTolVoxels.
#include "bench_util.h"

#include "afm/edt.h"

#include <benchmark/benchmark.h>
#include <dynamicEDT3D/dynamicEDT3D.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace {

// Largest excess of dynamicEDT3D's distance over the exact one that we
// accept as its known approximation, in voxels.
constexpr double kTolVoxels = 1.0;

struct Case {
    std::string name;
    int nx, ny, nz;
    float voxel; // metres
    std::vector<uint8_t> occ;
    std::once_flag checked;

    size_t size() const { return occ.size(); }
    size_t index(int x, int y, int z) const { return size_t(x) + size_t(nx) * (size_t(y) + size_t(ny) * size_t(z)); }
};

// An axis-aligned box in metres, [x0, x1) × [y0, y1) × [z0, z1).
struct Box {
    double x0, y0, z0, x1, y1, z1;
};

// Marks the voxels whose centres lie inside b.
void fill(Case &c, const Box &b) {
    const double v = c.voxel;
    for (int z = 0; z < c.nz; ++z)
        for (int y = 0; y < c.ny; ++y)
            for (int x = 0; x < c.nx; ++x) {
                const double px = (x + 0.5) * v, py = (y + 0.5) * v, pz = (z + 0.5) * v;
                if (px >= b.x0 && px < b.x1 && py >= b.y0 && py < b.y1 && pz >= b.z0 && pz < b.z1)
                    c.occ[c.index(x, y, z)] = 1;
            }
}

// A 12 m × 12 m room of height h: floor, outer walls 0.2 m thick, a
// partition with a door, and furniture boxes (a table on legs, a sofa, a
// bed, shelves, a cabinet, a chair). The same layout at any voxel size.
std::unique_ptr<Case> room(const std::string &name, double h, float voxel) {
    auto c = std::make_unique<Case>();
    c->name = name;
    c->voxel = voxel;
    c->nx = int(std::lround(12.0 / voxel));
    c->ny = int(std::lround(12.0 / voxel));
    c->nz = int(std::lround(h / voxel));
    c->occ.assign(size_t(c->nx) * size_t(c->ny) * size_t(c->nz), 0);
    const double W = 12.0, t = 0.2;
    const Box boxes[] = {
        {0, 0, 0, W, W, t},                     // floor
        {0, 0, 0, t, W, h},     {W - t, 0, 0, W, W, h}, // walls
        {0, 0, 0, W, t, h},     {0, W - t, 0, W, W, h},
        {7.0, t, 0, 7.1, 5.0, h}, {7.0, 6.0, 0, 7.1, W - t, h}, // partition, door at y 5..6 m
        {2.0, 2.0, 0.70, 3.6, 2.9, 0.75},       // table top
        {2.0, 2.0, 0, 2.1, 2.1, 0.70},  {3.5, 2.0, 0, 3.6, 2.1, 0.70}, // table legs
        {2.0, 2.8, 0, 2.1, 2.9, 0.70},  {3.5, 2.8, 0, 3.6, 2.9, 0.70},
        {2.4, 3.3, 0, 2.9, 3.8, 0.45},          // chair seat block
        {0.3, 7.0, 0, 1.2, 9.5, 0.85},          // sofa
        {8.0, 8.5, 0, 10.0, 11.6, 0.55},        // bed
        {11.4, 1.0, 0, 11.8, 4.0, 2.0},         // shelves
        {5.0, 10.8, 0, 6.5, 11.6, 0.9},         // cabinet
        {9.0, 2.0, 0.9, 9.6, 2.6, 1.3},         // a box on ...
        {8.8, 1.8, 0, 9.8, 2.8, 0.9},           // ... a desk
    };
    for (const Box &b : boxes)
        fill(*c, b);
    return c;
}

// Random occupancy from a fixed splitmix64 sequence.
std::unique_ptr<Case> random_grid(const std::string &name, int nx, int ny, int nz, double density) {
    auto c = std::make_unique<Case>();
    c->name = name;
    c->voxel = 0.1f;
    c->nx = nx;
    c->ny = ny;
    c->nz = nz;
    c->occ.assign(size_t(nx) * size_t(ny) * size_t(nz), 0);
    uint64_t s = 12345;
    for (uint8_t &v : c->occ) {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        v = double(z >> 11) * (1.0 / 9007199254740992.0) < density ? 1 : 0;
    }
    return c;
}

// dynamicEDT3D takes ownership of a bool*** indexed [x][y][z] and frees it
// in its destructor.
bool ***make_bool_grid(const Case &c) {
    bool ***g = new bool **[size_t(c.nx)];
    for (int x = 0; x < c.nx; ++x) {
        g[x] = new bool *[size_t(c.ny)];
        for (int y = 0; y < c.ny; ++y) {
            g[x][y] = new bool[size_t(c.nz)];
            for (int z = 0; z < c.nz; ++z)
                g[x][y][z] = c.occ[c.index(x, y, z)] != 0;
        }
    }
    return g;
}

// A maximum distance beyond any distance in the grid.
int full_maxdist_sq(const Case &c) { return c.nx * c.nx + c.ny * c.ny + c.nz * c.nz; }

std::unique_ptr<DynamicEDT3D> run_dynamic(const Case &c) {
    auto d = std::make_unique<DynamicEDT3D>(full_maxdist_sq(c));
    d->initializeMap(c.nx, c.ny, c.nz, make_bool_grid(c));
    d->update(true);
    return d;
}

// Runs both once and compares; aborts the program on a disagreement that is
// not dynamicEDT3D's known approximation. Prints one line per grid.
void check(Case &c) {
    std::vector<uint32_t> sq(c.size());
    std::vector<float> dist(c.size());
    if (afm_edt_compute_sq(c.occ.data(), c.nx, c.ny, c.nz, 1, sq.data()) != 0 ||
        afm_edt_compute(c.occ.data(), c.nx, c.ny, c.nz, c.voxel, 0, dist.data()) != 0)
        afm_bench::die("edt %s: afm_edt_compute failed: %s", c.name.c_str(), afm_error_detail());
    std::unique_ptr<DynamicEDT3D> d = run_dynamic(c);
    const int maxsq = full_maxdist_sq(c);
    size_t differ = 0, occupied = 0;
    double worst = 0;
    for (int z = 0; z < c.nz; ++z)
        for (int y = 0; y < c.ny; ++y)
            for (int x = 0; x < c.nx; ++x) {
                const size_t i = c.index(x, y, z);
                occupied += c.occ[i] != 0;
                const int dsq = d->getSQCellDistance(x, y, z);
                const double mine = std::sqrt(double(sq[i]));
                const double theirs = double(d->getDistance(x, y, z));
                if (std::fabs(double(dist[i]) / c.voxel - mine) > 1e-4 * (1 + mine))
                    afm_bench::die("edt %s: afm_edt_compute and afm_edt_compute_sq disagree at (%d,%d,%d)",
                                   c.name.c_str(), x, y, z);
                if (dsq == int(sq[i]))
                    continue;
                if (dsq >= maxsq && sq[i] >= uint32_t(maxsq))
                    continue; // both beyond dynamicEDT3D's cut-off
                ++differ;
                if (dsq < int(sq[i]))
                    afm_bench::die("edt %s: at (%d,%d,%d) dynamicEDT3D has %d (squared voxels), less than the exact "
                                   "%u: one of them is wrong",
                                   c.name.c_str(), x, y, z, dsq, sq[i]);
                worst = std::max(worst, theirs - mine);
                if (theirs - mine > kTolVoxels)
                    afm_bench::die("edt %s: at (%d,%d,%d) dynamicEDT3D has %.3f voxels, the exact distance is %.3f",
                                   c.name.c_str(), x, y, z, theirs, mine);
            }
    std::fprintf(stderr,
                 "edt %s: %dx%dx%d voxels of %.2f m, %zu occupied; dynamicEDT3D agrees with the exact EDT at %zu of "
                 "%zu voxels, at most %.3f voxels above it elsewhere\n",
                 c.name.c_str(), c.nx, c.ny, c.nz, double(c.voxel), occupied, c.size() - differ, c.size(), worst);
}

void bm_afm(benchmark::State &state, Case *c, int nthreads) {
    std::call_once(c->checked, check, std::ref(*c));
    std::vector<float> out(c->size());
    for (auto _ : state) {
        if (afm_edt_compute(c->occ.data(), c->nx, c->ny, c->nz, c->voxel, nthreads, out.data()) != 0)
            afm_bench::die("edt %s: %s", c->name.c_str(), afm_error_detail());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["Mvoxel/s"] = benchmark::Counter(double(c->size()) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}

void bm_dynamic(benchmark::State &state, Case *c) {
    std::call_once(c->checked, check, std::ref(*c));
    for (auto _ : state) {
        bool ***grid = make_bool_grid(*c); // its input, not timed
        auto d = std::make_unique<DynamicEDT3D>(full_maxdist_sq(*c));
        const auto t0 = std::chrono::steady_clock::now();
        d->initializeMap(c->nx, c->ny, c->nz, grid);
        d->update(true);
        const auto t1 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(d->getDistance(0, 0, 0));
        state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
        d.reset(); // frees grid too; not timed
    }
    state.counters["Mvoxel/s"] = benchmark::Counter(double(c->size()) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}

// Registered at static initialisation; the grids live for the whole program.
bool register_all() {
    static std::vector<std::unique_ptr<Case>> cases;
    cases.push_back(room("room", 4.0, 0.10f));      // 120 × 120 × 40
    cases.push_back(room("room_fine", 3.0, 0.05f)); // 240 × 240 × 60
    cases.push_back(random_grid("random1pct", 128, 128, 64, 0.01));
    for (const auto &cp : cases) {
        Case *c = cp.get();
        const std::string one = "edt/afm_1thread/" + c->name, all = "edt/afm_allthreads/" + c->name,
                          dyn = "edt/dynamicEDT3D/" + c->name;
        benchmark::RegisterBenchmark(one.c_str(), bm_afm, c, 1)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark(all.c_str(), bm_afm, c, 0)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark(dyn.c_str(), bm_dynamic, c)->Unit(benchmark::kMillisecond)->UseManualTime();
        afm_bench::peer(one, dyn);
        afm_bench::peer(all, dyn);
    }
    return true;
}

const bool registered = register_all();

} // namespace
