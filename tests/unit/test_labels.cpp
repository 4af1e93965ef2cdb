// Region labels: the labelling rule on hand-made cases, expansion against
// brute force over every pose, and the JSON label file.
#include "afm/labels.h"

#include "label_fixtures.h"
#include "scene_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <sys/stat.h>
#include <unistd.h>

using fixtures::make_cloud;
using fixtures::make_scene;
using fixtures::Labels;
using fixtures::rect;
using fixtures::seated;

namespace {

// Floor at z = 0.02 over [0, 3] × [0, 2]; a seat box [0.82, 1.18]² with its
// top at 0.42; optionally a desk top at 0.72 over x [1.32, 2.0].
std::vector<float> seat_scene(bool desk) {
    std::vector<float> xyz;
    const double f_lo[2] = {0.02, 0.02}, f_hi[2] = {2.98, 1.98};
    fixtures::add_plane(xyz, 2, 0.02, f_lo, f_hi, 0.02);
    fixtures::add_box(xyz, 0.82, 0.82, 0.02, 1.18, 1.18, 0.42, 0.02);
    if (desk) {
        const double d_lo[2] = {1.32, 0.52}, d_hi[2] = {1.98, 1.48};
        fixtures::add_plane(xyz, 2, 0.72, d_lo, d_hi, 0.02);
    }
    return xyz;
}

afm_region_label_t seat_label(const char *affordance) {
    afm_region_label_t l;
    std::memset(&l, 0, sizeof l);
    std::snprintf(l.affordance, sizeof l.affordance, "%s", affordance);
    std::snprintf(l.source, sizeof l.source, "test seat");
    l.hips = rect(0.8, 0.8, 1.2, 1.2, 0.40, 0.62);
    l.feet = rect(1.2, 0.7, 1.9, 1.3, -0.03, 0.27);
    return l;
}

std::set<std::tuple<long, long, long, long>> keys(const afm_pose_t *p, size_t n) {
    std::set<std::tuple<long, long, long, long>> s;
    for (size_t i = 0; i < n; ++i)
        s.insert({std::lround(p[i].x * 100), std::lround(p[i].y * 100), std::lround(p[i].z * 100),
                  std::lround(p[i].theta * 1000)});
    return s;
}

} // namespace

TEST(LabelsRegion, ContainsRotatedRectanglesAndHeightBands) {
    afm_region_t r{1.0, 2.0, 2.0, 0.5, M_PI / 2, 0.0, 1.0}; // 2 m along +y, 0.5 m along x
    const double in1[3] = {1.0, 2.9, 0.5}, in2[3] = {1.2, 1.1, 0.0}, out1[3] = {1.3, 2.0, 0.5},
                 out2[3] = {1.0, 2.0, 1.01}, out3[3] = {1.0, 3.1, 0.5};
    EXPECT_EQ(afm_region_contains(&r, in1), 1);
    EXPECT_EQ(afm_region_contains(&r, in2), 1);
    EXPECT_EQ(afm_region_contains(&r, out1), 0);
    EXPECT_EQ(afm_region_contains(&r, out2), 0);
    EXPECT_EQ(afm_region_contains(&r, out3), 0);
}

// The hand-computed case: hips on the seat (torso x in [0.8, 1.2], y in
// [0.9, 1.1]), feet in front (+x), facing +x only, torso at the two z levels
// whose hips fall in the band: 16 poses on a grid of four headings.
TEST(LabelsRule, SkeletonOnASeatFacingItsFeetRegion) {
    auto cloud = make_cloud(seat_scene(false));
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = seated();
    Labels labels(afm_labels_create());
    afm_region_label_t l = seat_label("sitting-test");
    ASSERT_EQ(afm_labels_add_region(labels.get(), &l), AFM_OK);
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    g.theta_steps = 4;
    ASSERT_EQ(afm_labels_expand(labels.get(), s.get(), &sk, 1, &g), AFM_OK) << afm_error_detail();
    const afm_pose_t *p;
    size_t n;
    ASSERT_EQ(afm_labels_poses(labels.get(), "sitting-test", &p, &n), AFM_OK);
    std::set<std::tuple<long, long, long, long>> want;
    for (long x : {85, 95, 105, 115})
        for (long y : {95, 105})
            for (long z : {65, 75})
                want.insert({x, y, z, 0});
    EXPECT_EQ(keys(p, n), want);
    // The knee, not held by any region, collides with the seat one level lower.
    afm_pose_t low = {1.15, 1.05, 0.55, 0};
    EXPECT_EQ(afm_label_accepts(&l, s.get(), &sk, &low), 0);
    afm_pose_t ok = {1.15, 1.05, 0.65, 0}, turned = {1.15, 1.05, 0.65, M_PI};
    EXPECT_EQ(afm_label_accepts(&l, s.get(), &sk, &ok), 1);
    EXPECT_EQ(afm_label_accepts(&l, s.get(), &sk, &turned), 0);
}

// Sitting-working needs a hand over the work surface: a desk in front of the
// seat gives positives, the same label with the desk behind gives none.
TEST(LabelsRule, WorkSurfaceMustBeInFront) {
    auto cloud = make_cloud(seat_scene(true));
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = seated();
    afm_region_label_t front = seat_label("sitting-test");
    front.has_work_surface = 1;
    front.work_surface = rect(1.3, 0.5, 2.0, 1.5, 0.67, 1.0);
    afm_region_label_t behind = front;
    behind.work_surface = rect(0.0, 0.5, 0.7, 1.5, 0.67, 1.0);
    Labels a(afm_labels_create()), b(afm_labels_create());
    ASSERT_EQ(afm_labels_add_region(a.get(), &front), AFM_OK);
    ASSERT_EQ(afm_labels_add_region(b.get(), &behind), AFM_OK);
    ASSERT_EQ(afm_labels_expand(a.get(), s.get(), &sk, 1, nullptr), AFM_OK);
    ASSERT_EQ(afm_labels_expand(b.get(), s.get(), &sk, 1, nullptr), AFM_OK);
    const afm_pose_t *p;
    size_t na, nb;
    ASSERT_EQ(afm_labels_poses(a.get(), "sitting-test", &p, &na), AFM_OK);
    for (size_t i = 0; i < na; ++i) {
        double t = std::remainder(p[i].theta, 2 * M_PI);
        EXPECT_LT(std::abs(t), M_PI / 4) << "facing the desk at +x, not " << p[i].theta;
    }
    ASSERT_EQ(afm_labels_poses(b.get(), "sitting-test", &p, &nb), AFM_OK);
    EXPECT_GT(na, 0u);
    EXPECT_EQ(nb, 0u);
}

// Expansion tests only poses near each label; it must find exactly what
// testing every pose of the grid finds.
TEST(LabelsExpand, EqualsBruteForceOverEveryPose) {
    auto cloud = make_cloud(seat_scene(true));
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = seated();
    afm_region_label_t l1 = seat_label("sitting-test");
    afm_region_label_t l2 = seat_label("sitting-test");
    l2.hips.yaw = 0.4; // a second, rotated label overlapping the first
    l2.feet = rect(1.0, 0.9, 1.8, 1.8, -0.03, 0.27);
    Labels labels(afm_labels_create());
    ASSERT_EQ(afm_labels_add_region(labels.get(), &l1), AFM_OK);
    ASSERT_EQ(afm_labels_add_region(labels.get(), &l2), AFM_OK);
    ASSERT_EQ(afm_labels_expand(labels.get(), s.get(), &sk, 1, nullptr), AFM_OK);
    const afm_pose_t *p;
    size_t n;
    ASSERT_EQ(afm_labels_poses(labels.get(), "sitting-test", &p, &n), AFM_OK);

    afm_pose_iter_t *it = afm_pose_iter_create(s.get(), &sk, nullptr, nullptr);
    ASSERT_NE(it, nullptr);
    std::vector<afm_pose_t> brute;
    for (uint64_t i = 0; i < afm_pose_iter_count(it); ++i) {
        afm_pose_t q;
        afm_pose_iter_get(it, i, &q, nullptr);
        if (afm_label_accepts(&l1, s.get(), &sk, &q) == 1 || afm_label_accepts(&l2, s.get(), &sk, &q) == 1)
            brute.push_back(q);
    }
    afm_pose_iter_destroy(it);
    ASSERT_GT(brute.size(), 0u);
    ASSERT_EQ(n, brute.size());
    for (size_t i = 0; i < n; ++i)
        ASSERT_EQ(std::memcmp(&p[i], &brute[i], sizeof(afm_pose_t)), 0) << i; // same order too
}

TEST(LabelsExpand, AffordanceWithoutLabelsGetsZeroPoses) {
    auto cloud = make_cloud(seat_scene(false));
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = seated();
    Labels labels(afm_labels_create());
    ASSERT_EQ(afm_labels_expand(labels.get(), s.get(), &sk, 1, nullptr), AFM_OK);
    ASSERT_EQ(afm_labels_affordance_count(labels.get()), 1u);
    EXPECT_STREQ(afm_labels_affordance(labels.get(), 0), "sitting-test");
    const afm_pose_t *p;
    size_t n = 99;
    ASSERT_EQ(afm_labels_poses(labels.get(), "sitting-test", &p, &n), AFM_OK);
    EXPECT_EQ(n, 0u);
}

TEST(LabelsFile, RoundTripIsExact) {
    auto cloud = make_cloud(seat_scene(true));
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = seated();
    Labels labels(afm_labels_create());
    afm_region_label_t l = seat_label("sitting-test");
    l.has_work_surface = 1;
    l.work_surface = rect(1.3, 0.5, 2.0, 1.5, 0.67, 1.0);
    l.hips.yaw = 0.123456789012345;
    std::snprintf(l.source, sizeof l.source, "chair \"3\"\\left");
    ASSERT_EQ(afm_labels_add_region(labels.get(), &l), AFM_OK);
    ASSERT_EQ(afm_labels_expand(labels.get(), s.get(), &sk, 1, nullptr), AFM_OK);
    std::string path = std::string(testing::TempDir()) + "afm-labels-" + std::to_string(getpid()) + ".json";
    ASSERT_EQ(afm_labels_save(labels.get(), "seat.ply", path.c_str()), AFM_OK) << afm_error_detail();
    afm_labels_t *raw = nullptr;
    ASSERT_EQ(afm_labels_load(path.c_str(), &raw), AFM_OK) << afm_error_detail();
    Labels back(raw);
    std::remove(path.c_str());
    ASSERT_EQ(afm_labels_region_count(back.get()), 1u);
    afm_region_label_t r;
    ASSERT_EQ(afm_labels_region(back.get(), 0, &r), AFM_OK);
    EXPECT_EQ(std::memcmp(&r.hips, &l.hips, sizeof r.hips), 0);
    EXPECT_EQ(std::memcmp(&r.work_surface, &l.work_surface, sizeof r.hips), 0);
    EXPECT_STREQ(r.source, l.source);
    EXPECT_EQ(r.has_work_surface, 1);
    const afm_pose_t *p1, *p2;
    size_t n1, n2;
    afm_labels_poses(labels.get(), "sitting-test", &p1, &n1);
    afm_labels_poses(back.get(), "sitting-test", &p2, &n2);
    ASSERT_EQ(n1, n2);
    ASSERT_GT(n1, 0u);
    EXPECT_EQ(std::memcmp(p1, p2, n1 * sizeof *p1), 0);
}

// A don't-care label: the poses it accepts are ignored, not positive, unless
// a positive label accepts them too; they survive a save and a load.
TEST(LabelsDontCare, ItsPosesAreIgnoredAndPositiveOnesWin) {
    auto cloud = make_cloud(seat_scene(true));
    auto s = make_scene(cloud.get());
    afm_skeleton_t sk = seated();
    afm_region_label_t dc = seat_label("sitting-test");
    dc.dont_care = 1;
    Labels labels(afm_labels_create());
    ASSERT_EQ(afm_labels_add_region(labels.get(), &dc), AFM_OK);
    ASSERT_EQ(afm_labels_expand(labels.get(), s.get(), &sk, 1, nullptr), AFM_OK);
    const afm_pose_t *p, *q;
    size_t np, nq;
    ASSERT_EQ(afm_labels_poses(labels.get(), "sitting-test", &p, &np), AFM_OK);
    ASSERT_EQ(afm_labels_ignored(labels.get(), "sitting-test", &q, &nq), AFM_OK);
    EXPECT_EQ(np, 0u);
    ASSERT_GT(nq, 0u);
    // The same poses as a positive label gives (brute force over the grid).
    afm_region_label_t pos = seat_label("sitting-test");
    size_t accepted = 0;
    for (size_t i = 0; i < nq; ++i)
        accepted += afm_label_accepts(&pos, s.get(), &sk, &q[i]) == 1;
    EXPECT_EQ(accepted, nq);
    const size_t ignored_alone = nq;

    // With a positive label over part of the same seat, its poses are
    // positive and no longer ignored.
    pos.hips = rect(0.8, 0.8, 1.0, 1.2, 0.40, 0.62);
    ASSERT_EQ(afm_labels_add_region(labels.get(), &pos), AFM_OK);
    ASSERT_EQ(afm_labels_expand(labels.get(), s.get(), &sk, 1, nullptr), AFM_OK);
    ASSERT_EQ(afm_labels_poses(labels.get(), "sitting-test", &p, &np), AFM_OK);
    ASSERT_EQ(afm_labels_ignored(labels.get(), "sitting-test", &q, &nq), AFM_OK);
    ASSERT_GT(np, 0u);
    EXPECT_EQ(np + nq, ignored_alone);
    const auto kp = keys(p, np), kq = keys(q, nq);
    for (const auto &k : kp)
        EXPECT_EQ(kq.count(k), 0u);

    std::string path = std::string(testing::TempDir()) + "afm-labels-dc-" + std::to_string(getpid()) + ".json";
    ASSERT_EQ(afm_labels_save(labels.get(), "seat.ply", path.c_str()), AFM_OK) << afm_error_detail();
    afm_labels_t *raw = nullptr;
    ASSERT_EQ(afm_labels_load(path.c_str(), &raw), AFM_OK) << afm_error_detail();
    Labels back(raw);
    std::remove(path.c_str());
    afm_region_label_t r;
    ASSERT_EQ(afm_labels_region(back.get(), 0, &r), AFM_OK);
    EXPECT_EQ(r.dont_care, 1);
    ASSERT_EQ(afm_labels_region(back.get(), 1, &r), AFM_OK);
    EXPECT_EQ(r.dont_care, 0);
    const afm_pose_t *q2;
    size_t nq2;
    ASSERT_EQ(afm_labels_ignored(back.get(), "sitting-test", &q2, &nq2), AFM_OK);
    ASSERT_EQ(nq2, nq);
    EXPECT_EQ(std::memcmp(q, q2, nq * sizeof *q), 0);

    // Bad values are refused naming the place.
    const std::string bad = R"({"format": "afm-labels", "version": 1, "regions": [
      {"affordance": "a", "hips": {"center": [0, 0], "size": [1, 1], "yaw": 0, "z": [0, 1]},
       "feet": {"center": [0, 0], "size": [1, 1], "yaw": 0, "z": [0, 1]}, "dont_care": 1}]})";
    afm_labels_t *out = nullptr;
    EXPECT_EQ(afm_labels_parse(bad.data(), bad.size(), "dc.json", &out), AFM_EFORMAT);
    EXPECT_NE(std::string(afm_error_detail()).find("dc.json: $.regions[0].dont_care"), std::string::npos)
        << afm_error_detail();
    dc.dont_care = 2;
    EXPECT_EQ(afm_labels_add_region(labels.get(), &dc), AFM_EINVAL);
}

TEST(LabelsFile, MalformedFilesNameTheFault) {
    const char *hips = "\"hips\": {\"center\": [1, 1], \"size\": [0.4, 0.4], \"yaw\": 0, \"z\": [0.4, 0.6]}";
    const char *feet = "\"feet\": {\"center\": [1.5, 1], \"size\": [0.6, 0.6], \"yaw\": 0, \"z\": [0, 0.2]}";
    struct Case {
        std::string text;
        int code;
        const char *detail;
    } cases[] = {
        {"{", AFM_EFORMAT, "not valid JSON"},
        {"[]", AFM_EFORMAT, "$: expected an object"},
        {"{\"format\": \"other\", \"version\": 1}", AFM_EFORMAT, "$.format"},
        {"{\"format\": \"afm-labels\"}", AFM_EFORMAT, "$.version: missing"},
        {"{\"format\": \"afm-labels\", \"version\": 9}", AFM_EUNSUPPORTED, "version 9"},
        {"{\"format\": \"afm-labels\", \"version\": 1, \"regions\": {}}", AFM_EFORMAT, "$.regions: expected an array"},
        {std::string("{\"format\": \"afm-labels\", \"version\": 1, \"regions\": [{\"affordance\": \"a\", ") + feet + "}]}",
         AFM_EFORMAT, "$.regions[0].hips: missing"},
        {std::string("{\"format\": \"afm-labels\", \"version\": 1, \"regions\": [{\"affordance\": 3, ") + hips + ", " +
             feet + "}]}",
         AFM_EFORMAT, "$.regions[0].affordance: expected a string"},
        {"{\"format\": \"afm-labels\", \"version\": 1, \"regions\": [{\"affordance\": \"a\", \"hips\": {\"center\": "
         "[1, 1], \"size\": [-1, 0.4], \"yaw\": 0, \"z\": [0.4, 0.6]}, " +
             std::string(feet) + "}]}",
         AFM_EFORMAT, "size -1 x 0.4 must be positive"},
        {"{\"format\": \"afm-labels\", \"version\": 1, \"poses\": {\"a\": [[1, 2, 3]]}}", AFM_EFORMAT,
         "$.poses.a[0]: expected [x, y, z, theta]"},
        {"{\"format\": \"afm-labels\", \"version\": 1, \"poses\": {\"a\": [[1, 2, \"z\", 0]]}}", AFM_EFORMAT,
         "expected a number"},
    };
    for (const Case &c : cases) {
        afm_labels_t *out = reinterpret_cast<afm_labels_t *>(0x1);
        EXPECT_EQ(afm_labels_parse(c.text.data(), c.text.size(), "bad.json", &out), c.code) << c.text;
        EXPECT_EQ(out, reinterpret_cast<afm_labels_t *>(0x1)) << "output touched on failure";
        std::string d = afm_error_detail();
        EXPECT_NE(d.find("bad.json"), std::string::npos) << d;
        EXPECT_NE(d.find(c.detail), std::string::npos) << "want '" << c.detail << "' in: " << d;
    }
    afm_labels_t *out = nullptr;
    EXPECT_EQ(afm_labels_load("/nonexistent/labels.json", &out), AFM_EIO);
}

TEST(LabelsRegion, BadLabelsAreRefused) {
    Labels labels(afm_labels_create());
    afm_region_label_t l = seat_label("x");
    l.feet.zmin = l.feet.zmax;
    EXPECT_EQ(afm_labels_add_region(labels.get(), &l), AFM_EINVAL);
    l = seat_label("");
    EXPECT_EQ(afm_labels_add_region(labels.get(), &l), AFM_EINVAL);
    l = seat_label("x");
    l.hips.cx = NAN;
    EXPECT_EQ(afm_labels_add_region(labels.get(), &l), AFM_EINVAL);
    EXPECT_EQ(afm_labels_region_count(labels.get()), 0u);
}

TEST(LabelsRoom, LoadsAPlyOrPcdRoomWithItsLabels) {
    const std::string dir = std::string(testing::TempDir()) + "afm-room-" + std::to_string(getpid());
    ASSERT_EQ(mkdir(dir.c_str(), 0777), 0);
    auto cloud = make_cloud(seat_scene(false));
    ASSERT_EQ(afm_cloud_save(cloud.get(), (dir + "/room.pcd").c_str(), AFM_FORMAT_PCD_BINARY), AFM_OK);
    Labels labels(afm_labels_create());
    afm_region_label_t l = seat_label("sitting-test");
    ASSERT_EQ(afm_labels_add_region(labels.get(), &l), AFM_OK);
    ASSERT_EQ(afm_labels_save(labels.get(), "room.pcd", (dir + "/labels.json").c_str()), AFM_OK);
    afm_scene_t *scene = nullptr;
    afm_labels_t *back = nullptr;
    ASSERT_EQ(afm_labels_load_room(dir.c_str(), nullptr, &scene, &back), AFM_OK) << afm_error_detail();
    EXPECT_EQ(afm_labels_region_count(back), 1u);
    afm_scene_info_t info;
    ASSERT_EQ(afm_scene_info(scene, &info), AFM_OK);
    EXPECT_EQ(info.n_points, afm_cloud_size(cloud.get()));
    afm_scene_destroy(scene);
    afm_labels_destroy(back);
    std::remove((dir + "/labels.json").c_str());
    scene = nullptr;
    EXPECT_EQ(afm_labels_load_room(dir.c_str(), nullptr, &scene, &back), AFM_EIO); // no labels.json
    EXPECT_EQ(scene, nullptr);
    std::remove((dir + "/room.pcd").c_str());
    EXPECT_EQ(afm_labels_load_room(dir.c_str(), nullptr, &scene, &back), AFM_EIO);
    EXPECT_NE(std::string(afm_error_detail()).find("neither room.ply nor room.pcd"), std::string::npos);
    rmdir(dir.c_str());
}
