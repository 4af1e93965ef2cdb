// Models and maps for the map tests (test_map.cpp, test_map_update.cpp):
// random linear models over the built-in skeletons, inference with the
// test's parameters, and a bit-for-bit comparison of two maps.
#ifndef AFM_TESTS_UNIT_MAP_FIXTURES_H
#define AFM_TESTS_UNIT_MAP_FIXTURES_H

#include "afm/map.h"
#include "afm/model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

namespace map_fixtures {

struct ModelDeleter {
    void operator()(afm_model_t *m) const { afm_model_destroy(m); }
};
struct MapDeleter {
    void operator()(afm_map_t *m) const { afm_map_destroy(m); }
};
using Model = std::unique_ptr<afm_model_t, ModelDeleter>;
using Map = std::unique_ptr<afm_map_t, MapDeleter>;

constexpr int kThetaSteps = 12; // fewer headings than the thesis's 63: the oracle is slow

// Two affordances with random weights, small enough that scores stay near
// the bias; thresholds[a] decides which poses are positive. With squares,
// the second affordance's features hold their squares (afm/features.h), so
// that one map mixes both layouts.
inline Model random_model(const std::vector<float> &thresholds, unsigned seed = 7, bool squares = false) {
    Model m(afm_model_create());
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0.0f, 0.05f);
    for (size_t a = 0; a < thresholds.size(); ++a) {
        afm_model_affordance_t e{};
        EXPECT_EQ(afm_skeleton_builtin(static_cast<int>(a), &e.skeleton), AFM_OK);
        afm_feature_layout_default(&e.layout);
        EXPECT_EQ(afm_feature_layout_set_squares(&e.layout, squares && a == 1), AFM_OK);
        e.theta_steps = kThetaSteps;
        e.z_levels = 1;
        std::vector<float> w(static_cast<size_t>(e.layout.n_features));
        for (float &x : w)
            x = n(rng);
        e.weights = w.data();
        e.bias = 0.1f;
        e.threshold = thresholds[a];
        e.platt_a = -2.0;
        e.platt_b = 0.5;
        std::snprintf(e.learner, sizeof e.learner, "test");
        e.valid_f1 = NAN;
        EXPECT_EQ(afm_model_add(m.get(), &e), AFM_OK) << afm_error_detail();
    }
    return m;
}

inline Map infer(const afm_model_t *model, const afm_scene_t *scene, int nthreads = 0, const double *lo = nullptr,
          const double *hi = nullptr, double nms = 0.5) {
    afm_map_params_t p;
    afm_map_params_default(&p);
    p.nthreads = nthreads;
    p.nms_radius = nms;
    afm_map_t *m = nullptr;
    EXPECT_EQ(afm_map_infer(model, scene, lo, hi, &p, &m), AFM_OK) << afm_error_detail();
    return Map(m);
}

// The score volume's q-quantile, to place thresholds where some poses pass.
inline float quantile(const afm_map_t *m, size_t a, double q) {
    int d[3];
    const float *v = afm_map_volume(m, a, d);
    std::vector<float> s(v, v + static_cast<size_t>(d[0]) * d[1] * d[2]);
    std::sort(s.begin(), s.end());
    return s[static_cast<size_t>(q * (s.size() - 1))];
}

// A model whose thresholds pass about the top 0.5 % of each volume.
inline Model model_with_positives(const afm_scene_t *scene, bool squares = false) {
    Model probe = random_model({1e30f, 1e30f}, 7, squares);
    Map m = infer(probe.get(), scene);
    return random_model({quantile(m.get(), 0, 0.995), quantile(m.get(), 1, 0.995)}, 7, squares);
}

inline bool same_bits(const float *a, const float *b, size_t n) { return std::memcmp(a, b, n * sizeof(float)) == 0; }

inline void expect_same_map(const afm_map_t *a, const afm_map_t *b) {
    ASSERT_EQ(afm_map_count(a), afm_map_count(b));
    for (size_t k = 0; k < afm_map_count(a); ++k) {
        int da[3], db[3];
        const float *va = afm_map_volume(a, k, da), *vb = afm_map_volume(b, k, db);
        ASSERT_TRUE(std::equal(da, da + 3, db));
        EXPECT_TRUE(same_bits(va, vb, static_cast<size_t>(da[0]) * da[1] * da[2])) << "volume of " << k;
        for (int layer = 0; layer < AFM_MAP_LAYER_COUNT; ++layer) {
            afm_grid_t ga, gb;
            ASSERT_EQ(afm_map_layer(a, k, layer, &ga), AFM_OK);
            ASSERT_EQ(afm_map_layer(b, k, layer, &gb), AFM_OK);
            EXPECT_TRUE(same_bits(ga.cells, gb.cells, static_cast<size_t>(ga.nx) * ga.ny)) << "layer " << layer;
        }
        const afm_map_skeleton_t *sa, *sb;
        size_t na, nb;
        afm_map_positives(a, k, &sa, &na);
        afm_map_positives(b, k, &sb, &nb);
        ASSERT_EQ(na, nb);
        if (na > 0) { // memcmp must not see NULL, even for 0 bytes
            EXPECT_EQ(std::memcmp(sa, sb, na * sizeof *sa), 0);
        }
        afm_map_skeletons(a, k, &sa, &na);
        afm_map_skeletons(b, k, &sb, &nb);
        ASSERT_EQ(na, nb);
        if (na > 0) {
            EXPECT_EQ(std::memcmp(sa, sb, na * sizeof *sa), 0);
        }
    }
}

} // namespace map_fixtures

#endif
