// The body module: placing templates (eq. 3.21), normalising recorded
// skeletons, k-means, the template text format and the built-in templates
// (thesis §3.2.7.1; docs/skeletons.md).
#include "afm/body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

const double kPi = 3.14159265358979323846;

// A plausible standing person in their own frame (facing +x, left +y).
afm_skeleton_t make_person(float lean = 0.0f) {
    afm_skeleton_t t{};
    std::snprintf(t.name, sizeof t.name, "test");
    t.torso_height = 1.0f;
    const float j[AFM_JOINT_COUNT][3] = {
        {0.05f + lean, 0, 0.40f}, {0.02f + lean, 0, 0.20f}, {0, 0, 0}, {0, 0.15f, 0.20f}, {0.05f, 0.25f, 0},
        {0, -0.15f, 0.20f}, {0.05f, -0.25f, 0}, {0, 0.10f, -0.20f}, {0.02f, 0.10f, -0.55f}, {0, -0.10f, -0.20f},
        {0.02f, -0.10f, -0.55f}, {0.30f, 0.20f, -0.10f}, {0.30f, -0.20f, -0.10f}, {0.05f, 0.10f, -0.93f},
        {0.05f, -0.10f, -0.93f},
    };
    std::memcpy(t.joints, j, sizeof j);
    return t;
}

std::string temp_path(const char *tag) {
    return std::string("/tmp/afm-test-body-") + tag + "-" + std::to_string(getpid()) + ".txt";
}

} // namespace

TEST(BodyJoints, NamesAreInOpenNiOrder) {
    EXPECT_STREQ(afm_joint_name(AFM_JOINT_HEAD), "head");
    EXPECT_STREQ(afm_joint_name(AFM_JOINT_LEFT_HIP), "left_hip");
    EXPECT_STREQ(afm_joint_name(AFM_JOINT_RIGHT_FOOT), "right_foot");
    EXPECT_EQ(afm_joint_name(-1), nullptr);
    EXPECT_EQ(afm_joint_name(AFM_JOINT_COUNT), nullptr);
}

TEST(BodyPlace, HandComputedRotations) {
    afm_skeleton_t t{};
    t.joints[AFM_JOINT_HEAD][0] = 1.0f; // 1 m in front
    t.joints[AFM_JOINT_LEFT_HAND][1] = 1.0f; // 1 m to the left
    t.joints[AFM_JOINT_LEFT_FOOT][2] = -0.5f;
    struct Case {
        double theta;
        float head[2], hand[2];
    } cases[] = {
        {0, {1, 0}, {0, 1}},
        {kPi / 2, {0, 1}, {-1, 0}},
        {kPi, {-1, 0}, {0, -1}},
        {0.3, {float(std::cos(0.3)), float(std::sin(0.3))}, {float(-std::sin(0.3)), float(std::cos(0.3))}},
    };
    for (const Case &c : cases) {
        afm_pose_t pose = {2.0, -3.0, 0.6, c.theta};
        float out[AFM_JOINT_COUNT][3];
        afm_skeleton_place(&t, &pose, out);
        EXPECT_NEAR(out[AFM_JOINT_HEAD][0], 2.0 + c.head[0], 1e-6) << c.theta;
        EXPECT_NEAR(out[AFM_JOINT_HEAD][1], -3.0 + c.head[1], 1e-6) << c.theta;
        EXPECT_NEAR(out[AFM_JOINT_HEAD][2], 0.6, 1e-6);
        EXPECT_NEAR(out[AFM_JOINT_LEFT_HAND][0], 2.0 + c.hand[0], 1e-6) << c.theta;
        EXPECT_NEAR(out[AFM_JOINT_LEFT_HAND][1], -3.0 + c.hand[1], 1e-6) << c.theta;
        EXPECT_NEAR(out[AFM_JOINT_TORSO][0], 2.0, 1e-6);
        EXPECT_NEAR(out[AFM_JOINT_TORSO][1], -3.0, 1e-6);
        EXPECT_NEAR(out[AFM_JOINT_LEFT_FOOT][2], 0.1, 1e-6);
    }
}

TEST(BodyNormalize, UndoesYawAndTranslation) {
    const afm_skeleton_t ref = make_person(0.1f);
    for (double yaw : {0.0, 0.7, kPi / 2, 2.5, -2.0}) {
        afm_pose_t pose = {3.0, -1.0, 0.8 + 1.0, yaw}; // floor at z = 0.8
        float world[AFM_JOINT_COUNT][3];
        afm_skeleton_place(&ref, &pose, world);
        afm_skeleton_t got;
        ASSERT_EQ(afm_skeleton_normalize(world, 0.8f, "again", &got), 0) << afm_error_detail();
        EXPECT_STREQ(got.name, "again");
        EXPECT_NEAR(got.torso_height, 1.0, 1e-5);
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(got.joints[j][c], ref.joints[j][c], 1e-5) << afm_joint_name(j) << " yaw " << yaw;
        EXPECT_EQ(got.joints[AFM_JOINT_TORSO][0], 0.0f);
        EXPECT_GT(got.joints[AFM_JOINT_LEFT_HIP][1], 0.05f);
        EXPECT_GT(got.joints[AFM_JOINT_LEFT_HAND][0], 0.2f); // hands in front: facing +x
    }
}

TEST(BodyNormalize, RejectsBadInput) {
    afm_skeleton_t t = make_person(), out = make_person();
    std::strcpy(out.name, "untouched");
    t.joints[AFM_JOINT_NECK][1] = NAN;
    EXPECT_EQ(afm_skeleton_normalize(t.joints, 0, nullptr, &out), AFM_EINVAL);
    EXPECT_NE(std::strstr(afm_error_detail(), "neck"), nullptr) << afm_error_detail();
    EXPECT_STREQ(out.name, "untouched");

    afm_skeleton_t flat{}; // every joint at one point: no heading
    EXPECT_EQ(afm_skeleton_normalize(flat.joints, 0, nullptr, &out), AFM_EINVAL);
    EXPECT_NE(std::strstr(afm_error_detail(), "heading"), nullptr);
    EXPECT_EQ(afm_skeleton_normalize(make_person().joints, NAN, nullptr, &out), AFM_EINVAL);
    std::string longname(AFM_SKELETON_NAME_MAX, 'x');
    EXPECT_EQ(afm_skeleton_normalize(make_person().joints, 0, longname.c_str(), &out), AFM_EINVAL);
    EXPECT_EQ(afm_skeleton_normalize(nullptr, 0, nullptr, &out), AFM_EINVAL);
}

TEST(BodyKmeans, RecoversSeparatedClustersDeterministically) {
    // Three well-separated poses, 40 noisy copies each, interleaved.
    std::vector<afm_skeleton_t> s;
    std::vector<int> truth;
    uint32_t r = 12345;
    auto noise = [&] {
        r = r * 1664525u + 1013904223u;
        return (static_cast<float>(r >> 8) / 16777216.0f - 0.5f) * 0.02f;
    };
    for (int i = 0; i < 120; ++i) {
        afm_skeleton_t t = make_person();
        int g = i % 3;
        for (auto &p : t.joints)
            for (float &v : p)
                v += g * 0.5f + noise();
        t.torso_height = 0.5f + 0.3f * g;
        s.push_back(t);
        truth.push_back(g);
    }
    std::vector<afm_skeleton_t> c(3), c2(3);
    std::vector<int> a(s.size()), a2(s.size());
    ASSERT_EQ(afm_skeleton_kmeans(s.data(), s.size(), 3, 7, c.data(), a.data()), 0) << afm_error_detail();
    for (size_t i = 0; i < s.size(); ++i)
        for (size_t k = 0; k < s.size(); ++k)
            EXPECT_EQ(a[i] == a[k], truth[i] == truth[k]);
    EXPECT_STREQ(c[0].name, "cluster-0");
    // The centroid of a cluster is the mean of its members.
    for (int m = 0; m < 3; ++m) {
        int g = truth[static_cast<size_t>(std::find(a.begin(), a.end(), m) - a.begin())];
        EXPECT_NEAR(c[static_cast<size_t>(m)].torso_height, 0.5f + 0.3f * g, 1e-5);
    }
    ASSERT_EQ(afm_skeleton_kmeans(s.data(), s.size(), 3, 7, c2.data(), a2.data()), 0);
    EXPECT_EQ(a, a2);
    EXPECT_EQ(std::memcmp(c.data(), c2.data(), sizeof(afm_skeleton_t) * 3), 0);
}

TEST(BodyKmeans, EdgeCases) {
    std::vector<afm_skeleton_t> s(4, make_person()); // identical samples
    std::vector<afm_skeleton_t> c(4);
    std::vector<int> a(4);
    ASSERT_EQ(afm_skeleton_kmeans(s.data(), 4, 4, 1, c.data(), a.data()), 0) << afm_error_detail();
    std::vector<int> seen(4, 0);
    for (int x : a)
        ++seen[static_cast<size_t>(x)];
    for (int n : seen)
        EXPECT_EQ(n, 1); // every cluster re-seeded, none left empty
    ASSERT_EQ(afm_skeleton_kmeans(s.data(), 4, 1, 1, c.data(), nullptr), 0);
    EXPECT_EQ(afm_skeleton_kmeans(s.data(), 4, 5, 1, c.data(), a.data()), AFM_EINVAL);
    EXPECT_EQ(afm_skeleton_kmeans(s.data(), 4, 0, 1, c.data(), a.data()), AFM_EINVAL);
    EXPECT_EQ(afm_skeleton_kmeans(nullptr, 4, 1, 1, c.data(), a.data()), AFM_EINVAL);
    s[2].joints[5][1] = INFINITY;
    EXPECT_EQ(afm_skeleton_kmeans(s.data(), 4, 2, 1, c.data(), a.data()), AFM_EINVAL);
    EXPECT_NE(std::strstr(afm_error_detail(), "sample 2"), nullptr) << afm_error_detail();
}

TEST(BodyTemplateFile, SaveLoadIsExact) {
    afm_skeleton_t t[2] = {make_person(), make_person(0.0123456789f)};
    std::strcpy(t[1].name, "leaning.v2");
    t[1].torso_height = 0.1f + 1e-7f;
    t[1].joints[AFM_JOINT_HEAD][2] = -1.17549435e-38f; // smallest normal float
    std::string path = temp_path("rt");
    ASSERT_EQ(afm_skeleton_save(path.c_str(), t, 2), 0) << afm_error_detail();
    afm_skeleton_t back[3];
    int n = -1;
    ASSERT_EQ(afm_skeleton_load(path.c_str(), back, 3, &n), 0) << afm_error_detail();
    ASSERT_EQ(n, 2);
    for (int i = 0; i < 2; ++i)
        EXPECT_EQ(std::memcmp(&back[i], &t[i], sizeof t[i]), 0) << i;
    EXPECT_EQ(afm_skeleton_load(path.c_str(), back, 1, &n), AFM_ERANGE);
    std::remove(path.c_str());
    EXPECT_EQ(afm_skeleton_load(path.c_str(), back, 3, &n), AFM_EIO);
    EXPECT_NE(std::strstr(afm_error_detail(), path.c_str()), nullptr);
}

TEST(BodyTemplateFile, SaveRefusesBadTemplates) {
    afm_skeleton_t t[2] = {make_person(), make_person()};
    std::string path = temp_path("bad");
    EXPECT_EQ(afm_skeleton_save(path.c_str(), t, 2), AFM_EINVAL); // same name twice
    std::strcpy(t[1].name, "has space");
    EXPECT_EQ(afm_skeleton_save(path.c_str(), t, 2), AFM_EINVAL);
    std::strcpy(t[1].name, "ok");
    t[1].joints[AFM_JOINT_TORSO][0] = 0.01f;
    EXPECT_EQ(afm_skeleton_save(path.c_str(), t, 2), AFM_EINVAL);
    EXPECT_EQ(access(path.c_str(), F_OK), -1); // nothing written
    EXPECT_EQ(afm_skeleton_save("/nonexistent-dir/x.txt", t, 1), AFM_EIO);
}

namespace {

// A valid file with one template; "@@" is replaced by a test's line.
std::string valid_text() {
    std::string s = "# afm skeleton templates v1\n\ntemplate one   # a comment\ntorso_height 0.6\n";
    for (int j = 0; j < AFM_JOINT_COUNT; ++j)
        s += std::string("joint ") + afm_joint_name(j) + (j == AFM_JOINT_TORSO ? " 0 0 0\n" : " 0.1 -0.2 3e-1\n");
    return s + "end\n";
}

std::string replace(std::string s, const std::string &from, const std::string &to) {
    size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

} // namespace

TEST(BodyTemplateFile, ParsesValidText) {
    std::string s = valid_text();
    afm_skeleton_t t[2];
    int n = 0;
    ASSERT_EQ(afm_skeleton_parse(s.data(), s.size(), "x.txt", t, 2, &n), 0) << afm_error_detail();
    ASSERT_EQ(n, 1);
    EXPECT_STREQ(t[0].name, "one");
    EXPECT_FLOAT_EQ(t[0].torso_height, 0.6f);
    EXPECT_FLOAT_EQ(t[0].joints[AFM_JOINT_LEFT_HIP][2], 0.3f);
    // CRLF line ends and a torso a hair off the origin (snapped to 0) are fine.
    std::string crlf = replace(replace(s, "joint torso 0 0 0", "joint torso 0.00005 0 0"), "\n", "\r\n");
    ASSERT_EQ(afm_skeleton_parse(crlf.data(), crlf.size(), nullptr, t, 2, &n), 0) << afm_error_detail();
    EXPECT_EQ(t[0].joints[AFM_JOINT_TORSO][0], 0.0f);
    ASSERT_EQ(afm_skeleton_parse("", 0, nullptr, t, 2, &n), 0);
    EXPECT_EQ(n, 0);
}

TEST(BodyTemplateFile, MalformedFilesGiveFileAndLine) {
    const std::string v = valid_text();
    struct Case {
        std::string text, error;
    } cases[] = {
        {replace(v, "joint left_hip 0.1 -0.2 3e-1", "joint left_hip 0.1 -0.2 3e-1\njoint left_hip 0 0 0"),
         "t.txt:13: joint 'left_hip' given twice"},
        {replace(v, "joint left_hip 0.1 -0.2 3e-1\n", ""), "t.txt:19: template 'one' has no joint 'left_hip'"},
        {replace(v, "joint neck", "joint nose"), "t.txt:6: unknown joint 'nose'"},
        {replace(v, "joint neck 0.1", "joint neck nan"), "t.txt:6: coordinate 'nan' is not finite"},
        {replace(v, "joint neck 0.1", "joint neck inf"), "t.txt:6: coordinate 'inf' is not finite"},
        {replace(v, "joint neck 0.1", "joint neck 1e99"), "t.txt:6: coordinate '1e99' is out of the range"},
        {replace(v, "joint neck 0.1", "joint neck 0.1x"), "t.txt:6: coordinate '0.1x' is not a number"},
        {replace(v, "joint neck 0.1 -0.2 3e-1", "joint neck 0.1 -0.2"), "t.txt:6: expected 'joint NAME X Y Z'"},
        {replace(v, "joint torso 0 0 0", "joint torso 0 0 0.01"), "t.txt:7: torso at (0, 0, 0.01)"},
        {replace(v, "torso_height 0.6\n", ""), "t.txt:19: template 'one' has no torso_height"},
        {replace(v, "torso_height 0.6", "torso_height 0.6\ntorso_height 0.7"), "t.txt:5: torso_height given twice"},
        {replace(v, "end\n", ""), "t.txt:3: template 'one' has no 'end'"},
        {replace(v, "template one", "template " + std::string(AFM_SKELETON_NAME_MAX, 'n')), "t.txt:3: template name"},
        {replace(v, "template one", "template"), "t.txt:3: expected 'template NAME'"},
        {replace(v, "template one", "template a/b"), "t.txt:3: template name 'a/b' may only hold"},
        {replace(v, "torso_height 0.6", "height 0.6"), "t.txt:4: unknown keyword 'height'"},
        {"joint head 0 0 0\n", "t.txt:1: expected 'template NAME', found 'joint'"},
        {v + v, "t.txt:23: template 'one' given twice"},
        {replace(v, "end\n", "template two\n"), "t.txt:20: 'template' inside template 'one'"},
        {replace(v, "end", "end now"), "t.txt:20: unexpected text after 'end'"},
        {std::string("template a\0b\n", 13), "t.txt:1: NUL byte"},
    };
    for (const Case &c : cases) {
        afm_skeleton_t out[2];
        std::strcpy(out[0].name, "untouched");
        int n = -1;
        EXPECT_EQ(afm_skeleton_parse(c.text.data(), c.text.size(), "t.txt", out, 2, &n), AFM_EFORMAT) << c.error;
        EXPECT_EQ(std::string(afm_error_detail()).find(c.error), 0u)
            << "want: " << c.error << "\ngot:  " << afm_error_detail();
        EXPECT_EQ(n, -1);
        EXPECT_STREQ(out[0].name, "untouched");
    }
}

TEST(BodyBuiltin, ThreeSaneTemplates) {
    ASSERT_EQ(afm_skeleton_builtin_count(), 3);
    const char *names[] = {"sitting-relaxing", "sitting-working", "standing-working"};
    for (int i = 0; i < 3; ++i) {
        afm_skeleton_t t, by_name;
        ASSERT_EQ(afm_skeleton_builtin(i, &t), 0);
        EXPECT_STREQ(t.name, names[i]);
        ASSERT_EQ(afm_skeleton_builtin_by_name(names[i], &by_name), 0);
        EXPECT_EQ(std::memcmp(&t, &by_name, sizeof t), 0);
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            for (int c = 0; c < 3; ++c)
                EXPECT_TRUE(std::isfinite(t.joints[j][c]));
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(t.joints[AFM_JOINT_TORSO][c], 0.0f);
        const bool sitting = i < 2;
        if (sitting) {
            EXPECT_GT(t.torso_height, 0.5f) << t.name;
            EXPECT_LT(t.torso_height, 0.8f) << t.name;
            // Hip joints about at seat height, 0.35-0.55 m above the floor.
            for (int j : {AFM_JOINT_LEFT_HIP, AFM_JOINT_RIGHT_HIP}) {
                EXPECT_GT(t.torso_height + t.joints[j][2], 0.35f) << t.name;
                EXPECT_LT(t.torso_height + t.joints[j][2], 0.55f) << t.name;
            }
            // Knees in front of the hips: the person faces +x.
            EXPECT_GT(t.joints[AFM_JOINT_LEFT_KNEE][0] - t.joints[AFM_JOINT_LEFT_HIP][0], 0.2f) << t.name;
            EXPECT_GT(t.joints[AFM_JOINT_RIGHT_KNEE][0] - t.joints[AFM_JOINT_RIGHT_HIP][0], 0.2f) << t.name;
        } else {
            EXPECT_GT(t.torso_height, 0.9f);
            EXPECT_LT(t.torso_height, 1.3f);
            EXPECT_GT(t.joints[AFM_JOINT_LEFT_HAND][0], 0.0f);
            EXPECT_GT(t.joints[AFM_JOINT_RIGHT_HAND][0], 0.0f);
        }
        // The lower foot is on the floor, a little above it (the foot joint is the ankle).
        float lower = std::min(t.joints[AFM_JOINT_LEFT_FOOT][2], t.joints[AFM_JOINT_RIGHT_FOOT][2]);
        EXPECT_NEAR(lower, -t.torso_height, 0.15f) << t.name;
        EXPECT_GT(t.joints[AFM_JOINT_LEFT_HIP][1], 0.0f) << t.name; // left is +y
        EXPECT_LT(t.joints[AFM_JOINT_RIGHT_HIP][1], 0.0f) << t.name;
        EXPECT_GT(t.joints[AFM_JOINT_HEAD][2], 0.25f) << t.name;
    }
    afm_skeleton_t t;
    EXPECT_EQ(afm_skeleton_builtin(3, &t), AFM_EINVAL);
    EXPECT_EQ(afm_skeleton_builtin(-1, &t), AFM_EINVAL);
    EXPECT_EQ(afm_skeleton_builtin_by_name("lying", &t), AFM_ENOTFOUND);
    EXPECT_EQ(afm_skeleton_builtin_by_name(nullptr, &t), AFM_EINVAL);
}

TEST(BodyBuiltin, SurviveTheTextFormat) {
    afm_skeleton_t t[3], back[3];
    for (int i = 0; i < 3; ++i)
        ASSERT_EQ(afm_skeleton_builtin(i, &t[i]), 0);
    std::string path = temp_path("builtin");
    ASSERT_EQ(afm_skeleton_save(path.c_str(), t, 3), 0) << afm_error_detail();
    int n = 0;
    ASSERT_EQ(afm_skeleton_load(path.c_str(), back, 3, &n), 0) << afm_error_detail();
    std::remove(path.c_str());
    ASSERT_EQ(n, 3);
    EXPECT_EQ(std::memcmp(t, back, sizeof t), 0);
}
