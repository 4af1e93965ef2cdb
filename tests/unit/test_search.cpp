// Object search (afm/search.h): the viewpoint likelihood of eq. 6.4 against
// a brute-force evaluation of eq. 6.1–6.4, and the picking of viewpoints.
#include "afm/search.h"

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
    double unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
    double range(double lo, double hi) { return lo + (hi - lo) * unit(); }
};

struct Owned {
    afm_grid_t g{};
    ~Owned() { afm_grid_free(&g); }
    float at(int ix, int iy) const { return g.cells[size_t(iy) * size_t(g.nx) + size_t(ix)]; }
};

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

// 3 × 3 inverse and determinant by cofactors.
double inverse3(const double m[9], double inv[9]) {
    const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                       m[2] * (m[3] * m[7] - m[4] * m[6]);
    inv[0] = (m[4] * m[8] - m[5] * m[7]) / det;
    inv[1] = (m[2] * m[7] - m[1] * m[8]) / det;
    inv[2] = (m[1] * m[5] - m[2] * m[4]) / det;
    inv[3] = (m[5] * m[6] - m[3] * m[8]) / det;
    inv[4] = (m[0] * m[8] - m[2] * m[6]) / det;
    inv[5] = (m[2] * m[3] - m[0] * m[5]) / det;
    inv[6] = (m[3] * m[7] - m[4] * m[6]) / det;
    inv[7] = (m[1] * m[6] - m[0] * m[7]) / det;
    inv[8] = (m[0] * m[4] - m[1] * m[3]) / det;
    return det;
}

double wrap(double a) { return a - 2 * M_PI * std::floor((a + M_PI) / (2 * M_PI)); }

// Eq. 6.4 written out: for each skeleton, B (eq. 6.3, its z row dropped),
// the mean x_k + B·μ_s and covariance B·Σ_s·Bᵀ (eq. 6.2), the normal
// density at (x, y, θ), weighted by P(a_k | x_k) and summed.
double eq_6_4(const std::vector<afm_map_skeleton_t> &sks, const afm_search_params_t &p, double x, double y,
              double theta) {
    double sum = 0;
    for (const afm_map_skeleton_t &s : sks) {
        const double c = std::cos(double(s.theta)), sn = std::sin(double(s.theta));
        const double B[9] = {c, -sn, 0, sn, c, 0, 0, 0, 1};
        double mean[3] = {s.x, s.y, s.theta};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                mean[i] += B[3 * i + j] * p.mu[j];
        double BS[9] = {0}, S[9] = {0}, Si[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k)
                    BS[3 * i + j] += B[3 * i + k] * p.cov[3 * k + j];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k)
                    S[3 * i + j] += BS[3 * i + k] * B[3 * j + k];
        const double det = inverse3(S, Si);
        const double d[3] = {x - mean[0], y - mean[1], wrap(theta - mean[2])};
        double q = 0;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                q += d[i] * Si[3 * i + j] * d[j];
        sum += double(s.probability) * std::exp(-0.5 * q) / (std::pow(2 * M_PI, 1.5) * std::sqrt(det));
    }
    return sum;
}

// A random symmetric positive definite covariance: A·Aᵀ + a diagonal.
void random_cov(Rng &rng, double cov[9]) {
    double A[9];
    for (double &a : A)
        a = rng.range(-0.3, 0.3);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k)
                s += A[3 * i + k] * A[3 * j + k];
            cov[3 * i + j] = s + (i == j ? 0.01 + rng.unit() * 0.05 : 0);
        }
}

TEST(Search, LikelihoodEqualsBruteForceEq64) {
    Rng rng(17);
    for (int trial = 0; trial < 8; ++trial) {
        Grid obst(40, 30, 0.1, rng.range(-1, 1), rng.range(-1, 1), 0.0f);
        for (float &v : obst.cells)
            v = rng.unit() < 0.1 ? 1.0f : 0.0f;
        std::vector<afm_map_skeleton_t> sks(size_t(2 + trial));
        for (afm_map_skeleton_t &s : sks) {
            s = afm_map_skeleton_t{};
            s.x = float(obst.g.origin_x + rng.range(0, 4));
            s.y = float(obst.g.origin_y + rng.range(0, 3));
            s.theta = float(rng.range(0, 2 * M_PI));
            s.probability = float(rng.range(0.05, 1));
        }
        afm_search_params_t p;
        afm_search_params_default(&p);
        if (trial % 2) { // the defaults on even trials, random models on odd ones
            p.mu[0] = rng.range(-1, 1);
            p.mu[1] = rng.range(-1, 1);
            p.mu[2] = rng.range(-3, 3);
            random_cov(rng, p.cov);
        }
        p.n_theta = 36;
        p.cutoff = 20; // no term dropped: the sum is exactly eq. 6.4
        Owned L, H;
        ASSERT_EQ(afm_search_likelihood(sks.data(), sks.size(), &obst.g, &p, &L.g, &H.g), AFM_OK)
            << afm_error_detail();
        ASSERT_EQ(L.g.nx, 40);
        ASSERT_EQ(H.g.ny, 30);
        // The same with the default cutoff drops terms below e^-8 of their peak.
        afm_search_params_t pc = p;
        pc.cutoff = 4;
        Owned Lc;
        ASSERT_EQ(afm_search_likelihood(sks.data(), sks.size(), &obst.g, &pc, &Lc.g, nullptr), AFM_OK);
        double peak = 0; // the largest possible term, for the cutoff's bound
        {
            double inv[9];
            const double det = inverse3(p.cov, inv);
            for (const afm_map_skeleton_t &s : sks)
                peak += double(s.probability) / (std::pow(2 * M_PI, 1.5) * std::sqrt(det));
        }
        int checked = 0;
        for (int iy = 0; iy < 30; ++iy)
            for (int ix = 0; ix < 40; ++ix) {
                const double x = obst.g.origin_x + (ix + 0.5) * 0.1, y = obst.g.origin_y + (iy + 0.5) * 0.1;
                if (obst.at(ix, iy) != 0.0f) {
                    EXPECT_EQ(L.at(ix, iy), 0.0f) << "blocked cells see nothing";
                    EXPECT_EQ(H.at(ix, iy), 0.0f);
                    continue;
                }
                double best = 0;
                for (int i = 0; i < 36; ++i)
                    best = std::max(best, eq_6_4(sks, p, x, y, 2 * M_PI * i / 36));
                const std::string what = "trial " + std::to_string(trial) + " cell (" + std::to_string(ix) + ", " +
                                         std::to_string(iy) + ")";
                EXPECT_NEAR(L.at(ix, iy), best, 1e-5 * best + 1e-30) << what;
                if (best > 1e-20) {
                    // The heading returned attains the maximum.
                    const double at_h = eq_6_4(sks, p, x, y, double(H.at(ix, iy)));
                    EXPECT_NEAR(at_h, best, 1e-6 * best) << what;
                    EXPECT_GE(H.at(ix, iy), 0.0f);
                    EXPECT_LT(H.at(ix, iy), float(2 * M_PI));
                    ++checked;
                }
                EXPECT_NEAR(Lc.at(ix, iy), best, 1e-5 * best + peak * std::exp(-8.0)) << what << " (cutoff 4)";
                EXPECT_LE(Lc.at(ix, iy), L.at(ix, iy) * (1 + 1e-6)) << what;
            }
        EXPECT_GT(checked, 100) << "trial " << trial;
    }
}

TEST(Search, DefaultsPutTheRobotBehindTheWorkerFacingTheDesk) {
    afm_search_params_t p;
    afm_search_params_default(&p);
    EXPECT_EQ(p.mu[0], -0.9);
    EXPECT_EQ(p.mu[1], 0.0);
    EXPECT_EQ(p.mu[2], 0.0);
    EXPECT_NEAR(p.cov[0], 0.0625, 1e-12);
    EXPECT_NEAR(p.cov[4], 0.09, 1e-12);
    EXPECT_NEAR(p.cov[8], 0.09, 1e-12);
    EXPECT_EQ(p.n_theta, 72);
    afm_search_params_t q;
    ASSERT_EQ(afm_search_params_for_object("monitor", &q), AFM_OK);
    EXPECT_EQ(q.mu[0], p.mu[0]);
    EXPECT_EQ(afm_search_params_for_object("teapot", &q), AFM_ENOTFOUND);
    EXPECT_NE(std::string(afm_error_detail()).find("teapot"), std::string::npos);
    EXPECT_EQ(afm_search_params_for_object(nullptr, &q), AFM_EINVAL);

    // A worker at (3, 2) facing +y (a desk to the north): the best view is
    // 0.9 m south of them, looking north.
    Grid obst(60, 40, 0.1, 0, 0, 0.0f);
    afm_map_skeleton_t s{};
    s.x = 3.05f;
    s.y = 2.05f;
    s.theta = float(M_PI / 2);
    s.probability = 0.8f;
    Owned L, H;
    ASSERT_EQ(afm_search_likelihood(&s, 1, &obst.g, nullptr, &L.g, &H.g), AFM_OK);
    afm_viewpoint_t vp[20];
    size_t n = 0;
    ASSERT_EQ(afm_search_viewpoints(&L.g, &H.g, nullptr, vp, &n), AFM_OK);
    ASSERT_GE(n, 1u);
    EXPECT_NEAR(vp[0].x, 3.05, 1e-9);
    EXPECT_NEAR(vp[0].y, 1.15, 1e-9);
    EXPECT_NEAR(vp[0].theta, M_PI / 2, 1e-6);
    EXPECT_EQ(n, 1u) << "one worker, one view within the 1 m suppression radius at 5 % of the best";
}

TEST(Search, LikelihoodErrors) {
    Grid obst(10, 10, 0.1, 0, 0, 0.0f);
    afm_map_skeleton_t s{};
    s.x = 0.5f;
    s.y = 0.5f;
    s.probability = 1;
    afm_search_params_t p;
    afm_search_params_default(&p);
    afm_grid_t L{}, H{};
    p.cov[1] = 0.5; // not symmetric
    EXPECT_EQ(afm_search_likelihood(&s, 1, &obst.g, &p, &L, &H), AFM_EINVAL);
    p.cov[3] = 0.5; // symmetric, not positive definite (|0.5| > σx·σy)
    EXPECT_EQ(afm_search_likelihood(&s, 1, &obst.g, &p, &L, &H), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("positive definite"), std::string::npos);
    afm_search_params_default(&p);
    p.n_theta = 0;
    EXPECT_EQ(afm_search_likelihood(&s, 1, &obst.g, &p, &L, &H), AFM_EINVAL);
    afm_search_params_default(&p);
    p.cutoff = -1;
    EXPECT_EQ(afm_search_likelihood(&s, 1, &obst.g, &p, &L, &H), AFM_EINVAL);
    s.theta = NAN;
    EXPECT_EQ(afm_search_likelihood(&s, 1, &obst.g, nullptr, &L, &H), AFM_EINVAL);
    EXPECT_EQ(afm_search_likelihood(nullptr, 1, &obst.g, nullptr, &L, &H), AFM_EINVAL);
    EXPECT_EQ(afm_search_likelihood(&s, 1, nullptr, nullptr, &L, &H), AFM_EINVAL);
    EXPECT_EQ(afm_search_likelihood(&s, 1, &obst.g, nullptr, &L, &L), AFM_EINVAL);
    EXPECT_EQ(L.cells, nullptr);
    EXPECT_EQ(H.cells, nullptr);
    // No skeletons, or only improbable ones: an all-zero grid.
    Owned Z;
    s.theta = 0;
    s.probability = 0.1f;
    afm_search_params_default(&p);
    p.min_probability = 0.5;
    ASSERT_EQ(afm_search_likelihood(&s, 1, &obst.g, &p, &Z.g, nullptr), AFM_OK);
    for (int i = 0; i < 100; ++i)
        EXPECT_EQ(Z.g.cells[i], 0.0f);
}

TEST(Search, ViewpointsAreSuppressedMaxima) {
    Rng rng(23);
    for (int trial = 0; trial < 20; ++trial) {
        Grid L(50, 40, 0.1, -2, 1, 0.0f), H(50, 40, 0.1, -2, 1, 0.0f);
        // A random smooth field: a few bumps, and plateaus of equal values.
        for (int b = 0; b < 6; ++b) {
            const double cx = rng.range(0, 50), cy = rng.range(0, 40), r = rng.range(1, 6), a = rng.range(0.2, 1);
            for (int iy = 0; iy < 40; ++iy)
                for (int ix = 0; ix < 50; ++ix)
                    L.at(ix, iy) = std::max(
                        L.at(ix, iy), float(a * std::exp(-((ix - cx) * (ix - cx) + (iy - cy) * (iy - cy)) / (2 * r * r))));
        }
        for (float &v : L.cells)
            v = std::round(v * 20) / 20; // plateaus
        for (float &v : H.cells)
            v = float(rng.range(-7, 7)); // any angle: returned in [0, 2π)
        afm_viewpoint_params_t p;
        afm_viewpoint_params_default(&p);
        EXPECT_EQ(p.max_count, 20u);
        EXPECT_EQ(p.radius, 1.0);
        EXPECT_EQ(p.min_relative, 0.05);
        p.radius = rng.range(0, 1.5);
        p.max_count = 1 + rng.next() % 30;
        std::vector<afm_viewpoint_t> vp(p.max_count);
        size_t n = 0;
        ASSERT_EQ(afm_search_viewpoints(&L.g, &H.g, &p, vp.data(), &n), AFM_OK);
        ASSERT_LE(n, p.max_count);
        float best = *std::max_element(L.cells.begin(), L.cells.end());
        if (best == 0) {
            EXPECT_EQ(n, 0u);
            continue;
        }
        ASSERT_GE(n, 1u);
        EXPECT_EQ(vp[0].value, double(best));
        for (size_t i = 0; i < n; ++i) {
            EXPECT_GE(vp[i].theta, 0.0);
            EXPECT_LT(vp[i].theta, 2 * M_PI);
            if (i > 0) {
                EXPECT_LE(vp[i].value, vp[i - 1].value) << "best first";
            }
            for (size_t j = 0; j < i; ++j)
                EXPECT_GT(std::hypot(vp[i].x - vp[j].x, vp[i].y - vp[j].y), p.radius) << "suppressed";
        }
        if (n == p.max_count)
            continue;
        // Every eligible cell not picked lies within the radius of a pick at
        // least as good.
        for (int iy = 0; iy < 40; ++iy)
            for (int ix = 0; ix < 50; ++ix) {
                const float v = L.at(ix, iy);
                if (!(v > 0) || v < float(p.min_relative * double(best)))
                    continue;
                const double x = -2 + (ix + 0.5) * 0.1, y = 1 + (iy + 0.5) * 0.1;
                bool covered = false;
                for (size_t i = 0; i < n && !covered; ++i)
                    covered = std::hypot(vp[i].x - x, vp[i].y - y) <= p.radius + 1e-9 && vp[i].value >= double(v);
                EXPECT_TRUE(covered) << "trial " << trial << " cell (" << ix << ", " << iy << ")";
            }
    }
    // Errors.
    Grid L(5, 5, 0.1, 0, 0, 1.0f), other(5, 6, 0.1, 0, 0, 0.0f);
    afm_viewpoint_t vp[20];
    size_t n = 99;
    EXPECT_EQ(afm_search_viewpoints(&L.g, &other.g, nullptr, vp, &n), AFM_EMISMATCH);
    afm_viewpoint_params_t p;
    afm_viewpoint_params_default(&p);
    p.max_count = 0;
    EXPECT_EQ(afm_search_viewpoints(&L.g, nullptr, &p, vp, &n), AFM_EINVAL);
    EXPECT_EQ(afm_search_viewpoints(&L.g, nullptr, nullptr, nullptr, &n), AFM_EINVAL);
    EXPECT_EQ(n, 99u);
    ASSERT_EQ(afm_search_viewpoints(&L.g, nullptr, nullptr, vp, &n), AFM_OK);
    EXPECT_EQ(n, 1u) << "a 0.5 m grid of equal values: the first cell suppresses the rest";
    EXPECT_NEAR(vp[0].x, 0.05, 1e-12);
    EXPECT_EQ(vp[0].theta, 0.0);
}

} // namespace
