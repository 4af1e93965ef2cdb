// The exact Euclidean distance transform (afm/edt.h) against a brute-force
// all-pairs oracle, its special grids, thread-count independence and its
// argument errors.
#include "afm/edt.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace {

// splitmix64: a fixed, portable random sequence (std distributions are not
// specified bit for bit across standard libraries).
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

struct Grid {
    int nx, ny, nz;
    std::vector<uint8_t> occ;
    size_t size() const { return occ.size(); }
};

// Every voxel's squared distance to the nearest occupied one, by trying all
// pairs; UINT32_MAX when nothing is occupied.
std::vector<uint32_t> oracle_sq(const Grid &g) {
    std::vector<int> ox, oy, oz;
    for (int z = 0; z < g.nz; ++z)
        for (int y = 0; y < g.ny; ++y)
            for (int x = 0; x < g.nx; ++x)
                if (g.occ[size_t(x) + size_t(g.nx) * (size_t(y) + size_t(g.ny) * size_t(z))]) {
                    ox.push_back(x);
                    oy.push_back(y);
                    oz.push_back(z);
                }
    std::vector<uint32_t> out(g.size(), UINT32_MAX);
    size_t i = 0;
    for (int z = 0; z < g.nz; ++z)
        for (int y = 0; y < g.ny; ++y)
            for (int x = 0; x < g.nx; ++x, ++i) {
                uint64_t best = UINT32_MAX;
                for (size_t j = 0; j < ox.size(); ++j) {
                    const int64_t dx = x - ox[j], dy = y - oy[j], dz = z - oz[j];
                    const uint64_t d = uint64_t(dx * dx + dy * dy + dz * dz);
                    if (d < best)
                        best = d;
                }
                out[i] = uint32_t(best);
            }
    return out;
}

Grid random_grid(Rng &rng, int nx, int ny, int nz, double density) {
    Grid g{nx, ny, nz, std::vector<uint8_t>(size_t(nx) * size_t(ny) * size_t(nz), 0)};
    for (uint8_t &v : g.occ)
        v = rng.unit() < density ? uint8_t(1 + rng.next() % 255) : 0; // any non-zero byte is occupied
    return g;
}

// Checks both entry points on g against the oracle: squared distances exactly,
// metres within 1e-6 relative.
void expect_matches_oracle(const Grid &g, float voxel_size, int nthreads, const char *what) {
    const std::vector<uint32_t> want = oracle_sq(g);
    std::vector<uint32_t> sq(g.size(), 12345);
    ASSERT_EQ(afm_edt_compute_sq(g.occ.data(), g.nx, g.ny, g.nz, nthreads, sq.data()), 0) << what;
    std::vector<float> dist(g.size(), -1.0f);
    ASSERT_EQ(afm_edt_compute(g.occ.data(), g.nx, g.ny, g.nz, voxel_size, nthreads, dist.data()), 0) << what;
    size_t bad = 0;
    for (size_t i = 0; i < g.size() && bad < 5; ++i) {
        if (sq[i] != want[i]) {
            ++bad;
            ADD_FAILURE() << what << ": voxel " << i << " squared distance " << sq[i] << ", want " << want[i];
        }
        if (want[i] == UINT32_MAX) {
            if (dist[i] != AFM_EDT_INFINITY) {
                ++bad;
                ADD_FAILURE() << what << ": voxel " << i << " distance " << dist[i] << ", want AFM_EDT_INFINITY";
            }
        } else {
            const double w = double(voxel_size) * std::sqrt(double(want[i]));
            if (std::fabs(double(dist[i]) - w) > 1e-6 * w) {
                ++bad;
                ADD_FAILURE() << what << ": voxel " << i << " distance " << dist[i] << ", want " << w;
            }
        }
    }
}

// A grid large enough that the implementation really uses several threads.
Grid threads_grid(uint64_t seed, double density) {
    Rng rng(seed);
    Grid g = random_grid(rng, 70, 65, 61, density);
    return g;
}

} // namespace

// Random shapes from 1 to 24 voxels per axis (including lines along each
// axis) and densities from a single voxel to nearly full, over several seeds.
TEST(EdtOracle, RandomGrids) {
    const uint64_t seeds[] = {1, 2, 3, 42, 20240601};
    int grids = 0;
    for (uint64_t seed : seeds) {
        Rng rng(seed);
        for (int t = 0; t < 60; ++t) {
            int nx = rng.uniform(1, 24), ny = rng.uniform(1, 24), nz = rng.uniform(1, 24);
            switch (t % 6) { // lines and slabs, which exercise passes of length 1
            case 0: ny = nz = 1; break;  // N×1×1
            case 1: nx = ny = 1; break;  // 1×1×N
            case 2: nx = nz = 1; break;  // 1×N×1
            case 3: nx = 1; break;       // 1×N×M
            default: break;
            }
            const double densities[] = {0.0005, 0.01, 0.05, 0.2, 0.5, 0.9, 0.99};
            const double density = densities[rng.next() % 7];
            Grid g = random_grid(rng, nx, ny, nz, density);
            if (t % 10 == 9) { // exactly one occupied voxel
                std::fill(g.occ.begin(), g.occ.end(), 0);
                g.occ[rng.next() % g.size()] = 1;
            }
            const float voxel = float(0.01 + 0.2 * rng.unit());
            const std::string what = "seed " + std::to_string(seed) + " grid " + std::to_string(t) + " (" +
                                     std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz) +
                                     ", density " + std::to_string(density) + ")";
            expect_matches_oracle(g, voxel, 1 + t % 3, what.c_str());
            ++grids;
        }
    }
    EXPECT_EQ(grids, 300);
}

// Occupied voxels only far apart and at the borders: long runs of rows and
// columns without any occupied voxel must stay "infinite" through the passes.
TEST(EdtOracle, SparseCornersAndFaces) {
    Grid g{23, 17, 19, std::vector<uint8_t>(23 * 17 * 19, 0)};
    g.occ[0] = 1;                                                // corner
    g.occ[size_t(22) + 23 * (size_t(16) + 17 * size_t(18))] = 1; // opposite corner
    expect_matches_oracle(g, 0.1f, 1, "two corners");
    Grid h{24, 24, 24, std::vector<uint8_t>(24 * 24 * 24, 0)};
    h.occ[size_t(5) + 24 * (size_t(0) + 24 * size_t(23))] = 1;
    expect_matches_oracle(h, 0.05f, 2, "one voxel on a face");
}

TEST(EdtSpecial, EmptyGridIsInfinite) {
    const int nx = 9, ny = 4, nz = 6;
    std::vector<uint8_t> occ(nx * ny * nz, 0);
    std::vector<uint32_t> sq(occ.size(), 0);
    std::vector<float> d(occ.size(), 0.0f);
    ASSERT_EQ(afm_edt_compute_sq(occ.data(), nx, ny, nz, 0, sq.data()), 0);
    ASSERT_EQ(afm_edt_compute(occ.data(), nx, ny, nz, 0.1f, 0, d.data()), 0);
    for (size_t i = 0; i < occ.size(); ++i) {
        EXPECT_EQ(sq[i], UINT32_MAX) << i;
        EXPECT_EQ(d[i], AFM_EDT_INFINITY) << i;
    }
}

TEST(EdtSpecial, FullGridIsZero) {
    const int nx = 5, ny = 8, nz = 3;
    std::vector<uint8_t> occ(nx * ny * nz, 1);
    std::vector<uint32_t> sq(occ.size(), 7);
    std::vector<float> d(occ.size(), 7.0f);
    ASSERT_EQ(afm_edt_compute_sq(occ.data(), nx, ny, nz, 1, sq.data()), 0);
    ASSERT_EQ(afm_edt_compute(occ.data(), nx, ny, nz, 0.1f, 1, d.data()), 0);
    for (size_t i = 0; i < occ.size(); ++i) {
        EXPECT_EQ(sq[i], 0u) << i;
        EXPECT_EQ(d[i], 0.0f) << i;
    }
}

// One occupied voxel: every distance is voxel_size·sqrt(dx² + dy² + dz²).
TEST(EdtSpecial, SingleVoxelGivesEuclideanDistances) {
    const int nx = 13, ny = 7, nz = 11, cx = 9, cy = 2, cz = 5;
    const float voxel = 0.05f;
    std::vector<uint8_t> occ(size_t(nx) * ny * nz, 0);
    occ[size_t(cx) + nx * (size_t(cy) + ny * size_t(cz))] = 1;
    std::vector<uint32_t> sq(occ.size());
    std::vector<float> d(occ.size());
    ASSERT_EQ(afm_edt_compute_sq(occ.data(), nx, ny, nz, 2, sq.data()), 0);
    ASSERT_EQ(afm_edt_compute(occ.data(), nx, ny, nz, voxel, 2, d.data()), 0);
    size_t i = 0;
    for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x, ++i) {
                const uint32_t want = uint32_t((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz));
                EXPECT_EQ(sq[i], want) << x << "," << y << "," << z;
                const double w = double(voxel) * std::sqrt(double(want));
                EXPECT_NEAR(d[i], w, 1e-6 * w) << x << "," << y << "," << z;
            }
}

// The longest axis allowed: squared distances up to 65535² stay exact.
TEST(EdtSpecial, LongestLine) {
    const int n = 65536;
    std::vector<uint8_t> occ(n, 0);
    occ[0] = 1;
    std::vector<uint32_t> sq(n);
    ASSERT_EQ(afm_edt_compute_sq(occ.data(), n, 1, 1, 1, sq.data()), 0);
    EXPECT_EQ(sq[n - 1], uint32_t(65535u) * 65535u);
    EXPECT_EQ(sq[1000], 1000000u);
    std::vector<uint32_t> col(n);
    ASSERT_EQ(afm_edt_compute_sq(occ.data(), 1, 1, n, 1, col.data()), 0);
    EXPECT_EQ(col, sq);
}

// 1, 2, 3 and 7 threads (and "all cores") write the same bytes.
TEST(EdtThreads, ResultIsIndependentOfThreadCount) {
    for (double density : {0.0002, 0.02, 0.3}) {
        const Grid g = threads_grid(7 + uint64_t(density * 1e4), density);
        std::vector<uint32_t> sq1(g.size());
        std::vector<float> d1(g.size());
        ASSERT_EQ(afm_edt_compute_sq(g.occ.data(), g.nx, g.ny, g.nz, 1, sq1.data()), 0);
        ASSERT_EQ(afm_edt_compute(g.occ.data(), g.nx, g.ny, g.nz, 0.1f, 1, d1.data()), 0);
        for (int t : {2, 3, 7, 0, -1}) {
            std::vector<uint32_t> sq(g.size(), 1);
            std::vector<float> d(g.size(), 1.0f);
            ASSERT_EQ(afm_edt_compute_sq(g.occ.data(), g.nx, g.ny, g.nz, t, sq.data()), 0);
            ASSERT_EQ(afm_edt_compute(g.occ.data(), g.nx, g.ny, g.nz, 0.1f, t, d.data()), 0);
            EXPECT_EQ(std::memcmp(sq.data(), sq1.data(), sq.size() * sizeof sq[0]), 0) << t << " threads";
            EXPECT_EQ(std::memcmp(d.data(), d1.data(), d.size() * sizeof d[0]), 0) << t << " threads";
        }
        // Spot-check the large grid against the oracle at a few voxels.
        std::vector<size_t> occupied;
        for (size_t i = 0; i < g.size(); ++i)
            if (g.occ[i])
                occupied.push_back(i);
        Rng rng(99);
        for (int k = 0; k < 300; ++k) {
            const size_t i = size_t(rng.next() % g.size());
            const int x = int(i % size_t(g.nx)), y = int(i / size_t(g.nx) % size_t(g.ny)),
                      z = int(i / (size_t(g.nx) * size_t(g.ny)));
            uint64_t best = UINT32_MAX;
            for (size_t j : occupied) {
                const int64_t dx = x - int(j % size_t(g.nx)), dy = y - int(j / size_t(g.nx) % size_t(g.ny)),
                              dz = z - int(j / (size_t(g.nx) * size_t(g.ny)));
                best = std::min<uint64_t>(best, uint64_t(dx * dx + dy * dy + dz * dz));
            }
            EXPECT_EQ(sq1[i], best) << "voxel " << i;
        }
    }
}

// Bad arguments fail with a code and a detail, and leave the output alone.
TEST(EdtArgs, RejectsBadArguments) {
    std::vector<uint8_t> occ(64, 0);
    occ[3] = 1;
    std::vector<uint32_t> sq(64, 777);
    std::vector<float> d(64, 7.0f);
    const uint8_t *o = occ.data();

    EXPECT_EQ(afm_edt_compute_sq(nullptr, 4, 4, 4, 1, sq.data()), AFM_EINVAL);
    EXPECT_STRNE(afm_error_detail(), "");
    EXPECT_EQ(afm_edt_compute_sq(o, 4, 4, 4, 1, nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_edt_compute(nullptr, 4, 4, 4, 0.1f, 1, d.data()), AFM_EINVAL);
    EXPECT_EQ(afm_edt_compute(o, 4, 4, 4, 0.1f, 1, nullptr), AFM_EINVAL);

    const int bad_sizes[][3] = {{0, 4, 4}, {4, 0, 4}, {4, 4, 0}, {-1, 4, 4}, {4, -3, 4}, {4, 4, INT_MIN}};
    for (const auto &s : bad_sizes) {
        EXPECT_EQ(afm_edt_compute_sq(o, s[0], s[1], s[2], 1, sq.data()), AFM_EINVAL) << s[0] << s[1] << s[2];
        EXPECT_EQ(afm_edt_compute(o, s[0], s[1], s[2], 0.1f, 1, d.data()), AFM_EINVAL) << s[0] << s[1] << s[2];
    }
    // nx·ny·nz overflows size_t.
    EXPECT_EQ(afm_edt_compute_sq(o, INT_MAX, INT_MAX, INT_MAX, 1, sq.data()), AFM_EINVAL);
    EXPECT_EQ(afm_edt_compute(o, INT_MAX, INT_MAX, INT_MAX, 0.1f, 1, d.data()), AFM_EINVAL);
    // Squared distances that would not fit in 32 bits.
    EXPECT_EQ(afm_edt_compute_sq(o, 65537, 1, 1, 1, sq.data()), AFM_ERANGE);
    EXPECT_EQ(afm_edt_compute_sq(o, 50000, 50000, 1, 1, sq.data()), AFM_ERANGE);
    EXPECT_EQ(afm_edt_compute(o, 1, 1, 70000, 0.1f, 1, d.data()), AFM_ERANGE);

    for (float v : {0.0f, -0.1f, NAN, INFINITY, -INFINITY})
        EXPECT_EQ(afm_edt_compute(o, 4, 4, 4, v, 1, d.data()), AFM_EINVAL) << v;
    // Finite, but the far corner would be at AFM_EDT_INFINITY metres.
    EXPECT_EQ(afm_edt_compute(o, 4, 4, 4, 1e38f, 1, d.data()), AFM_EINVAL);
    EXPECT_STRNE(afm_error_detail(), "");

    for (size_t i = 0; i < 64; ++i) {
        EXPECT_EQ(sq[i], 777u);
        EXPECT_EQ(d[i], 7.0f);
    }
}
