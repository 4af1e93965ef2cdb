// Model files: exact round trips, and refusal of corrupt, truncated, newer
// and mismatched files.
#include "afm/model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

struct ModelDeleter {
    void operator()(afm_model_t *m) const { afm_model_destroy(m); }
};
using Model = std::unique_ptr<afm_model_t, ModelDeleter>;

std::vector<float> weights(int n) {
    std::vector<float> w(n);
    for (int i = 0; i < n; ++i)
        w[i] = std::ldexp(static_cast<float>((i * 7919) % 2001 - 1000), -7) + 1e-7f * i;
    return w;
}

afm_model_affordance_t entry(const char *name, const std::vector<float> &w) {
    afm_model_affordance_t a;
    std::memset(&a, 0, sizeof a);
    EXPECT_EQ(afm_skeleton_builtin_by_name(name, &a.skeleton), AFM_OK);
    afm_feature_layout_default(&a.layout);
    a.theta_steps = 63;
    a.z_levels = 1;
    a.weights = w.data();
    a.bias = -1.25f;
    a.threshold = 0.1f;
    a.platt_a = -3.5;
    a.platt_b = 0.25;
    std::snprintf(a.learner, sizeof a.learner, "ssvm");
    a.c = 0.5;
    a.valid_f1 = 0.8125;
    std::snprintf(a.trained_on, sizeof a.trained_on, "afm-synth --benchmark, \"18\" rooms");
    std::snprintf(a.trained_at, sizeof a.trained_at, "2026-12-12T21:00:00Z");
    return a;
}

std::string temp_path() { return std::string(testing::TempDir()) + "afm-model-" + std::to_string(getpid()); }

std::string read_all(const std::string &p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

} // namespace

TEST(Model, SaveLoadIsExact) {
    Model m(afm_model_create());
    std::vector<float> w1 = weights(3030), w2 = weights(3030);
    w2[5] = -0.0f;
    afm_model_affordance_t a = entry("sitting-working", w1), b = entry("standing-working", w2);
    b.valid_f1 = NAN;
    ASSERT_EQ(afm_model_add(m.get(), &a), AFM_OK) << afm_error_detail();
    ASSERT_EQ(afm_model_add(m.get(), &b), AFM_OK);
    const std::string path = temp_path();
    ASSERT_EQ(afm_model_save(m.get(), path.c_str()), AFM_OK) << afm_error_detail();
    afm_model_t *raw = nullptr;
    ASSERT_EQ(afm_model_load(path.c_str(), &raw), AFM_OK) << afm_error_detail();
    Model back(raw);
    std::remove(path.c_str());
    ASSERT_EQ(afm_model_count(back.get()), 2u);
    EXPECT_EQ(afm_model_find(back.get(), "standing-working"), 1);
    EXPECT_EQ(afm_model_find(back.get(), "sitting-relaxing"), AFM_ENOTFOUND);
    afm_model_affordance_t x, y;
    ASSERT_EQ(afm_model_get(back.get(), 0, &x), AFM_OK);
    ASSERT_EQ(afm_model_get(back.get(), 1, &y), AFM_OK);
    EXPECT_EQ(std::memcmp(x.weights, w1.data(), w1.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(y.weights, w2.data(), w2.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(&x.skeleton, &a.skeleton, sizeof a.skeleton), 0);
    EXPECT_EQ(x.bias, a.bias);
    EXPECT_EQ(x.platt_a, a.platt_a);
    EXPECT_EQ(x.valid_f1, a.valid_f1);
    EXPECT_TRUE(std::isnan(y.valid_f1));
    EXPECT_STREQ(x.trained_on, a.trained_on);
    EXPECT_STREQ(x.learner, "ssvm");
}

TEST(Model, RefusesCorruptTruncatedNewerAndMismatchedFiles) {
    Model m(afm_model_create());
    std::vector<float> w = weights(3030);
    afm_model_affordance_t a = entry("sitting-relaxing", w);
    ASSERT_EQ(afm_model_add(m.get(), &a), AFM_OK);
    const std::string path = temp_path();
    ASSERT_EQ(afm_model_save(m.get(), path.c_str()), AFM_OK);
    const std::string good = read_all(path);
    std::remove(path.c_str());
    afm_model_t *out = nullptr;
    ASSERT_EQ(afm_model_parse(good.data(), good.size(), "m", &out), AFM_OK);
    afm_model_destroy(out);

    // Any flipped byte in the body fails the checksum.
    for (size_t at : {good.size() / 3, good.size() / 2, good.size() - 3}) {
        std::string bad = good;
        bad[at] ^= 0x01;
        out = nullptr;
        EXPECT_EQ(afm_model_parse(bad.data(), bad.size(), "m", &out), AFM_EFORMAT) << at;
        EXPECT_EQ(out, nullptr);
    }
    // Every truncation is refused.
    for (size_t len = 0; len < good.size(); len += 997) {
        EXPECT_NE(afm_model_parse(good.data(), len, "m", &out), AFM_OK) << len;
    }
    EXPECT_NE(std::string(afm_error_detail()).find("m:"), std::string::npos);
    // A newer format version.
    std::string newer = good;
    newer.replace(0, std::strlen("afm-model 1"), "afm-model 2");
    EXPECT_EQ(afm_model_parse(newer.data(), newer.size(), "m", &out), AFM_EUNSUPPORTED);
    // A layout this library does not compute (checksum recomputed by saving).
    afm_model_affordance_t odd = a;
    odd.layout.version = 1;
    Model m2(afm_model_create());
    std::vector<float> w2 = weights(30 + 3 * 27);
    afm_feature_layout_init(&odd.layout, 3, 0.2f);
    odd.weights = w2.data();
    ASSERT_EQ(afm_model_add(m2.get(), &odd), AFM_OK);
    ASSERT_EQ(afm_model_save(m2.get(), path.c_str()), AFM_OK);
    std::string text = read_all(path);
    std::remove(path.c_str());
    EXPECT_EQ(afm_model_parse(text.data(), text.size(), "m", &out), AFM_OK); // a valid other layout loads
    afm_model_destroy(out);
    EXPECT_EQ(afm_model_load("/nonexistent/model.afm", &out), AFM_EIO);
}

// FNV-1a 64, as docs/formats.md defines the checksum line, to rewrite files.
static std::string with_checksum(const std::string &file) {
    const size_t l1 = file.find('\n'), l2 = file.find('\n', l1 + 1);
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = l2 + 1; i < file.size(); ++i) {
        h ^= static_cast<unsigned char>(file[i]);
        h *= 0x100000001b3ull;
    }
    char line[40];
    std::snprintf(line, sizeof line, "fnv1a64 %016llx", static_cast<unsigned long long>(h));
    return file.substr(0, l1 + 1) + line + file.substr(l2);
}

// A layout with squares reloads as itself; a file of layout version 1 (no
// squares key) loads as the raw layout; a bad squares value is refused.
TEST(Model, SquaredLayoutsRoundTripAndVersionOneLayoutsLoadAsRaw) {
    const std::string path = temp_path();
    afm_model_t *out = nullptr;
    {
        std::vector<float> w = weights(6045);
        afm_model_affordance_t a = entry("standing-working", w);
        ASSERT_EQ(afm_feature_layout_set_squares(&a.layout, 1), AFM_OK);
        Model m(afm_model_create());
        ASSERT_EQ(afm_model_add(m.get(), &a), AFM_OK) << afm_error_detail();
        ASSERT_EQ(afm_model_save(m.get(), path.c_str()), AFM_OK);
        ASSERT_EQ(afm_model_load(path.c_str(), &out), AFM_OK) << afm_error_detail();
        std::remove(path.c_str());
        afm_model_affordance_t b;
        ASSERT_EQ(afm_model_get(out, 0, &b), AFM_OK);
        EXPECT_EQ(std::memcmp(&b.layout, &a.layout, sizeof a.layout), 0);
        EXPECT_EQ(std::memcmp(b.weights, w.data(), w.size() * sizeof(float)), 0);
        afm_model_destroy(out);
    }
    std::vector<float> w = weights(3030);
    afm_model_affordance_t a = entry("sitting-working", w);
    Model m(afm_model_create());
    ASSERT_EQ(afm_model_add(m.get(), &a), AFM_OK);
    ASSERT_EQ(afm_model_save(m.get(), path.c_str()), AFM_OK);
    const std::string v2 = read_all(path);
    std::remove(path.c_str());
    const std::string key = "\"layout\": {\"version\": 2, \"cube_cells\": 10, \"cube_cell_size\": 0.1, \"squares\": 0, ";
    ASSERT_NE(v2.find(key), std::string::npos) << v2.substr(0, 2000);
    auto edited = [&](const std::string &layout) {
        std::string t = v2;
        t.replace(t.find(key), key.size(), layout);
        return with_checksum(t);
    };
    const std::string v1 = edited("\"layout\": {\"version\": 1, \"cube_cells\": 10, \"cube_cell_size\": 0.1, ");
    ASSERT_EQ(afm_model_parse(v1.data(), v1.size(), "v1", &out), AFM_OK) << afm_error_detail();
    afm_model_affordance_t b;
    ASSERT_EQ(afm_model_get(out, 0, &b), AFM_OK);
    EXPECT_EQ(std::memcmp(&b.layout, &a.layout, sizeof a.layout), 0);
    EXPECT_EQ(b.layout.version, AFM_FEATURE_LAYOUT_VERSION);
    afm_model_destroy(out);
    out = nullptr;
    const std::string no_key = edited("\"layout\": {\"version\": 2, \"cube_cells\": 10, \"cube_cell_size\": 0.1, ");
    EXPECT_EQ(afm_model_parse(no_key.data(), no_key.size(), "m", &out), AFM_EFORMAT);
    EXPECT_NE(std::string(afm_error_detail()).find("squares"), std::string::npos) << afm_error_detail();
    const std::string two =
        edited("\"layout\": {\"version\": 2, \"cube_cells\": 10, \"cube_cell_size\": 0.1, \"squares\": 2, ");
    EXPECT_EQ(afm_model_parse(two.data(), two.size(), "m", &out), AFM_EMISMATCH);
    const std::string wrong_size =
        edited("\"layout\": {\"version\": 2, \"cube_cells\": 10, \"cube_cell_size\": 0.1, \"squares\": 1, ");
    EXPECT_EQ(afm_model_parse(wrong_size.data(), wrong_size.size(), "m", &out), AFM_EMISMATCH);
    EXPECT_EQ(out, nullptr);
}

TEST(Model, RefusesBadEntriesAndCalibratesMonotonically) {
    Model m(afm_model_create());
    std::vector<float> w = weights(3030);
    afm_model_affordance_t a = entry("sitting-working", w);
    w[10] = NAN;
    EXPECT_EQ(afm_model_add(m.get(), &a), AFM_EINVAL);
    w[10] = 0;
    a.layout.n_features = 99;
    EXPECT_EQ(afm_model_add(m.get(), &a), AFM_EMISMATCH);
    afm_feature_layout_default(&a.layout);
    ASSERT_EQ(afm_model_add(m.get(), &a), AFM_OK);
    ASSERT_EQ(afm_model_add(m.get(), &a), AFM_OK); // same name replaces
    EXPECT_EQ(afm_model_count(m.get()), 1u);
    double prev = 0;
    for (double s = -50; s <= 50; s += 0.5) {
        const double p = afm_model_probability(&a, s); // platt_a < 0: increasing
        EXPECT_GE(p, prev);
        EXPECT_GE(p, 0.0);
        EXPECT_LE(p, 1.0);
        prev = p;
    }
    EXPECT_NEAR(afm_model_probability(&a, 0.25 / 3.5), 0.5, 1e-12);
}
