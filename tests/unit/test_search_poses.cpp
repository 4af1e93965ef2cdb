// The poses eq. 6.4 sums over (afm_search_poses_from_map): the skeleton
// map and the positives as the map holds them, and the likelihood layer's
// cells against a walk over the layers written out; eq. 6.4 over them
// against its brute-force sum; the errors.
#include "afm/map.h"
#include "afm/search.h"

#include "map_fixtures.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

using namespace map_fixtures;

namespace {

struct Poses {
    afm_map_skeleton_t *p = nullptr;
    size_t n = 0;
    ~Poses() { std::free(p); }
};

bool same_pose(const afm_map_skeleton_t &a, const afm_map_skeleton_t &b) {
    return a.x == b.x && a.y == b.y && a.z == b.z && a.theta == b.theta && a.score == b.score &&
           a.probability == b.probability && a.collides == b.collides;
}

TEST(SearchPoses, EachSourceIsWhatTheMapHolds) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = model_with_positives(scene.get());
    Map map = infer(model.get(), scene.get());
    for (size_t a = 0; a < afm_map_count(map.get()); ++a) {
        const afm_map_skeleton_t *k, *q;
        size_t nk, nq;
        ASSERT_EQ(afm_map_skeletons(map.get(), a, &k, &nk), AFM_OK);
        ASSERT_EQ(afm_map_positives(map.get(), a, &q, &nq), AFM_OK);
        ASSERT_GT(nq, nk) << "suppression should have thinned the positives";
        Poses s, p;
        ASSERT_EQ(afm_search_poses_from_map(map.get(), a, AFM_SEARCH_POSES_SKELETONS, 0, &s.p, &s.n), AFM_OK);
        ASSERT_EQ(afm_search_poses_from_map(map.get(), a, AFM_SEARCH_POSES_POSITIVES, 0.9, &p.p, &p.n), AFM_OK)
            << "min_probability is the likelihood source's alone";
        ASSERT_EQ(s.n, nk);
        ASSERT_EQ(p.n, nq);
        for (size_t i = 0; i < nk; ++i)
            EXPECT_TRUE(same_pose(s.p[i], k[i])) << "skeleton " << i;
        for (size_t i = 0; i < nq; ++i)
            EXPECT_TRUE(same_pose(p.p[i], q[i])) << "positive " << i;

        // The likelihood layer: every cell with P >= min (and > 0), at the
        // cell's centre, its best θ and z, in row order.
        afm_grid_t P, T, Z, S;
        ASSERT_EQ(afm_map_layer(map.get(), a, AFM_MAP_LIKELIHOOD, &P), AFM_OK);
        ASSERT_EQ(afm_map_layer(map.get(), a, AFM_MAP_THETA, &T), AFM_OK);
        ASSERT_EQ(afm_map_layer(map.get(), a, AFM_MAP_Z, &Z), AFM_OK);
        ASSERT_EQ(afm_map_layer(map.get(), a, AFM_MAP_SCORE, &S), AFM_OK);
        for (double min : {0.0, 0.3, 0.7, 1.0}) {
            std::vector<afm_map_skeleton_t> want;
            for (int iy = 0; iy < P.ny; ++iy)
                for (int ix = 0; ix < P.nx; ++ix) {
                    const size_t i = size_t(iy) * size_t(P.nx) + size_t(ix);
                    if (!(P.cells[i] > 0) || double(P.cells[i]) < min || !std::isfinite(T.cells[i]))
                        continue;
                    afm_map_skeleton_t w{};
                    w.x = float(P.origin_x + (ix + 0.5) * P.resolution);
                    w.y = float(P.origin_y + (iy + 0.5) * P.resolution);
                    w.z = Z.cells[i];
                    w.theta = T.cells[i];
                    w.score = S.cells[i];
                    w.probability = P.cells[i];
                    want.push_back(w);
                }
            Poses l;
            ASSERT_EQ(afm_search_poses_from_map(map.get(), a, AFM_SEARCH_POSES_LIKELIHOOD, min, &l.p, &l.n), AFM_OK);
            ASSERT_EQ(l.n, want.size()) << "min " << min;
            EXPECT_EQ(l.p == nullptr, l.n == 0);
            for (size_t i = 0; i < l.n; ++i)
                EXPECT_TRUE(same_pose(l.p[i], want[i])) << "cell pose " << i << ", min " << min;
            if (min == 0.0) {
                EXPECT_GT(l.n, nk) << "the layer has more cells than the skeleton map";
            }
        }
    }
}

// Eq. 6.4 over the positives is the sum over every positive written out:
// the likelihood at a few free cells, the best of 72 headings, against the
// Gaussians of eq. 6.1–6.3 summed by hand.
TEST(SearchPoses, LikelihoodOverThePositivesIsTheSumOverEveryPositive) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = model_with_positives(scene.get());
    Map map = infer(model.get(), scene.get());
    Poses p;
    ASSERT_EQ(afm_search_poses_from_map(map.get(), 0, AFM_SEARCH_POSES_POSITIVES, 0, &p.p, &p.n), AFM_OK);
    ASSERT_GT(p.n, 0u);
    afm_grid_t layer;
    ASSERT_EQ(afm_map_layer(map.get(), 0, AFM_MAP_LIKELIHOOD, &layer), AFM_OK);
    std::vector<float> free_cells(size_t(layer.nx) * size_t(layer.ny), 0.0f);
    afm_grid_t obst = layer;
    obst.cells = free_cells.data();
    afm_search_params_t sp;
    afm_search_params_default(&sp);
    sp.cutoff = 20; // nothing dropped, so the sum is the whole of eq. 6.4
    afm_grid_t L{}, H{};
    ASSERT_EQ(afm_search_likelihood(p.p, p.n, &obst, &sp, &L, &H), AFM_OK) << afm_error_detail();
    const double kPi = 3.14159265358979323846;
    const double *c = sp.cov; // diagonal by default
    ASSERT_EQ(c[1], 0.0);
    ASSERT_EQ(c[2], 0.0);
    ASSERT_EQ(c[5], 0.0);
    const double norm = 1.0 / (std::pow(2 * kPi, 1.5) * std::sqrt(c[0] * c[4] * c[8]));
    int checked = 0;
    for (int iy = 0; iy < obst.ny; iy += 3)
        for (int ix = 0; ix < obst.nx; ix += 3) {
            const double x = obst.origin_x + (ix + 0.5) * obst.resolution;
            const double y = obst.origin_y + (iy + 0.5) * obst.resolution;
            double best = 0;
            for (int t = 0; t < sp.n_theta; ++t) {
                const double th = 2 * kPi * t / sp.n_theta;
                double sum = 0;
                for (size_t k = 0; k < p.n; ++k) {
                    const double ct = std::cos(double(p.p[k].theta)), st = std::sin(double(p.p[k].theta));
                    const double mx = p.p[k].x + ct * sp.mu[0] - st * sp.mu[1];
                    const double my = p.p[k].y + st * sp.mu[0] + ct * sp.mu[1];
                    const double dx = x - mx, dy = y - my;
                    const double ex = ct * dx + st * dy, ey = -st * dx + ct * dy;
                    double et = th - (double(p.p[k].theta) + sp.mu[2]);
                    et -= 2 * kPi * std::floor((et + kPi) / (2 * kPi));
                    sum += double(p.p[k].probability) * norm *
                           std::exp(-0.5 * (ex * ex / c[0] + ey * ey / c[4] + et * et / c[8]));
                }
                best = std::max(best, sum);
            }
            const double got = L.cells[size_t(iy) * size_t(obst.nx) + size_t(ix)];
            EXPECT_NEAR(got, best, 1e-5 * (1 + best)) << "cell " << ix << "," << iy;
            checked += best > 1e-3;
        }
    EXPECT_GT(checked, 3) << "some checked cells should see a positive";
    afm_grid_free(&L);
    afm_grid_free(&H);
}

TEST(SearchPoses, Errors) {
    fixtures::Cloud cloud = fixtures::make_cloud(fixtures::small_room());
    fixtures::Scene scene = fixtures::make_scene(cloud.get());
    Model model = model_with_positives(scene.get());
    Map map = infer(model.get(), scene.get());
    Poses p;
    EXPECT_EQ(afm_search_poses_from_map(nullptr, 0, AFM_SEARCH_POSES_SKELETONS, 0, &p.p, &p.n), AFM_EINVAL);
    EXPECT_EQ(afm_search_poses_from_map(map.get(), 0, AFM_SEARCH_POSES_SKELETONS, 0, nullptr, &p.n), AFM_EINVAL);
    EXPECT_EQ(afm_search_poses_from_map(map.get(), 0, AFM_SEARCH_POSES_SKELETONS, 0, &p.p, nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_search_poses_from_map(map.get(), 99, AFM_SEARCH_POSES_SKELETONS, 0, &p.p, &p.n), AFM_EINVAL);
    EXPECT_EQ(afm_search_poses_from_map(map.get(), 0, 3, 0, &p.p, &p.n), AFM_EINVAL);
    EXPECT_NE(std::strstr(afm_error_detail(), "source 3"), nullptr) << afm_error_detail();
    EXPECT_EQ(afm_search_poses_from_map(map.get(), 0, AFM_SEARCH_POSES_LIKELIHOOD, 1.5, &p.p, &p.n), AFM_EINVAL);
    EXPECT_EQ(afm_search_poses_from_map(map.get(), 0, AFM_SEARCH_POSES_LIKELIHOOD, NAN, &p.p, &p.n), AFM_EINVAL);
    EXPECT_EQ(p.p, nullptr) << "outputs untouched on failure";
    EXPECT_EQ(p.n, 0u);
}

} // namespace
