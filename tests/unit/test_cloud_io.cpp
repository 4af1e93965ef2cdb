// Point-cloud I/O: PLY, PCD and OctoMap readers and writers, the mesh
// sampler, format detection and the error contract of afm/cloud.h.
#include "afm/cloud.h"

#include <gtest/gtest.h>

#include <lzf.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <unistd.h>
#include <vector>

namespace {

struct CloudDeleter {
    void operator()(afm_cloud_t *c) const { afm_cloud_destroy(c); }
};
using Cloud = std::unique_ptr<afm_cloud_t, CloudDeleter>;

int load(const std::string &bytes, const char *name, Cloud &out, afm_format_t fmt = AFM_FORMAT_AUTO,
         const afm_load_params_t *p = nullptr) {
    afm_cloud_t *c = nullptr;
    int rc = afm_cloud_load_buffer(bytes.data(), bytes.size(), name, fmt, p, &c);
    out.reset(c);
    return rc;
}

std::vector<float> points(const afm_cloud_t *c) {
    const float *p = afm_cloud_points(c);
    return std::vector<float>(p, p + 3 * afm_cloud_size(c));
}

std::vector<float> normals(const afm_cloud_t *c) {
    const float *p = afm_cloud_normals(c);
    return p ? std::vector<float>(p, p + 3 * afm_cloud_size(c)) : std::vector<float>();
}

std::string tmp_path(const char *leaf) {
    static std::string dir = [] {
        char t[] = "/tmp/afm-cloud-io-XXXXXX";
        const char *d = mkdtemp(t);
        return std::string(d ? d : "/tmp");
    }();
    return dir + "/" + leaf;
}

template <typename T> void put(std::string &s, T v, bool big = false) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big)
        std::reverse(b, b + sizeof(T));
    s.append(reinterpret_cast<const char *>(b), sizeof(T));
}

std::string read_all(const std::string &path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// --- construction and accessors ------------------------------------------

TEST(CloudIo, CreateCopiesAndAccessors) {
    float xyz[6] = {1, 2, 3, 4, 5, 6}, n[6] = {0, 0, 1, 1, 0, 0};
    Cloud c(afm_cloud_create(xyz, n, 2));
    ASSERT_TRUE(c);
    xyz[0] = 99;
    EXPECT_EQ(afm_cloud_size(c.get()), 2u);
    EXPECT_EQ(points(c.get()), (std::vector<float>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(normals(c.get()), (std::vector<float>{0, 0, 1, 1, 0, 0}));
    Cloud d(afm_cloud_create(xyz, nullptr, 1));
    ASSERT_TRUE(d);
    EXPECT_EQ(afm_cloud_normals(d.get()), nullptr);
    EXPECT_EQ(afm_cloud_size(nullptr), 0u);
    EXPECT_EQ(afm_cloud_points(nullptr), nullptr);
    afm_cloud_destroy(nullptr);
}

TEST(CloudIo, CreateRefusesBadInput) {
    float xyz[3] = {1, 2, NAN}, ok[3] = {1, 2, 3}, zero[3] = {0, 0, 0};
    EXPECT_EQ(afm_cloud_create(nullptr, nullptr, 1), nullptr);
    EXPECT_EQ(afm_cloud_create(ok, nullptr, 0), nullptr);
    EXPECT_EQ(afm_cloud_create(xyz, nullptr, 1), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("point 0"), std::string::npos) << afm_error_detail();
    EXPECT_EQ(afm_cloud_create(ok, zero, 1), nullptr);
}

TEST(CloudIo, SensorOrigin) {
    float xyz[3] = {1, 2, 3};
    Cloud c(afm_cloud_create(xyz, nullptr, 1));
    double o[3] = {7, 7, 7};
    EXPECT_EQ(afm_cloud_sensor_origin(c.get(), o), AFM_ENOTFOUND);
    EXPECT_EQ(o[0], 7);
    double bad[3] = {0, INFINITY, 0};
    EXPECT_EQ(afm_cloud_set_sensor_origin(c.get(), bad), AFM_EINVAL);
    double in[3] = {0.5, -1, 2};
    EXPECT_EQ(afm_cloud_set_sensor_origin(c.get(), in), 0);
    EXPECT_EQ(afm_cloud_sensor_origin(c.get(), o), 0);
    EXPECT_EQ(o[0], 0.5);
    EXPECT_EQ(o[1], -1);
    EXPECT_EQ(o[2], 2);
    EXPECT_EQ(afm_cloud_sensor_origin(nullptr, o), AFM_EINVAL);
}

TEST(CloudIo, ParamsDefault) {
    afm_load_params_t p;
    afm_load_params_default(&p);
    EXPECT_EQ(p.mesh_sample_spacing, 0.02);
    EXPECT_EQ(p.max_points, 50000000u);
    EXPECT_EQ(p.seed, 1u);
    p.mesh_sample_spacing = 0;
    Cloud c;
    EXPECT_EQ(load("ply\n", "x.ply", c, AFM_FORMAT_AUTO, &p), AFM_EINVAL);
}

// --- round trips ----------------------------------------------------------

class CloudIoRoundTrip : public ::testing::TestWithParam<std::tuple<afm_format_t, bool>> {};

TEST_P(CloudIoRoundTrip, ExactValues) {
    const afm_format_t fmt = std::get<0>(GetParam());
    const bool with_normals = std::get<1>(GetParam());
    // Awkward values: shortest-decimal edge cases, tiny and huge magnitudes.
    std::vector<float> xyz = {0.1f, -2.5e-7f, 1e30f, 3.14159274f, -0.0f, 123456.789f, 1.0f / 3, 2, -7};
    std::vector<float> n = {0, 0, 1, 0.6f, 0.8f, 0, -1, 0, 0};
    Cloud c(afm_cloud_create(xyz.data(), with_normals ? n.data() : nullptr, 3));
    ASSERT_TRUE(c);
    double origin[3] = {1.25, -3, 0.5};
    ASSERT_EQ(afm_cloud_set_sensor_origin(c.get(), origin), 0);
    const bool pcd = fmt >= AFM_FORMAT_PCD_ASCII;
    std::string path = tmp_path(pcd ? "rt.pcd" : "rt.ply");
    ASSERT_EQ(afm_cloud_save(c.get(), path.c_str(), fmt), 0) << afm_error_detail();
    afm_cloud_t *raw = nullptr;
    ASSERT_EQ(afm_cloud_load(path.c_str(), AFM_FORMAT_AUTO, nullptr, &raw), 0) << afm_error_detail();
    Cloud back(raw);
    EXPECT_EQ(points(back.get()), xyz);
    EXPECT_EQ(normals(back.get()), with_normals ? n : std::vector<float>());
    double o[3];
    if (pcd) {
        ASSERT_EQ(afm_cloud_sensor_origin(back.get(), o), 0);
        EXPECT_EQ(o[0], 1.25);
        EXPECT_EQ(o[1], -3);
        EXPECT_EQ(o[2], 0.5);
    }
    // Same bytes through the buffer loader with the explicit format.
    Cloud again;
    ASSERT_EQ(load(read_all(path), "rt", again, fmt), 0) << afm_error_detail();
    EXPECT_EQ(points(again.get()), xyz);
}

INSTANTIATE_TEST_SUITE_P(CloudIo, CloudIoRoundTrip,
                         ::testing::Combine(::testing::Values(AFM_FORMAT_PLY_ASCII, AFM_FORMAT_PLY_BINARY_LE,
                                                              AFM_FORMAT_PLY_BINARY_BE, AFM_FORMAT_PCD_ASCII,
                                                              AFM_FORMAT_PCD_BINARY,
                                                              AFM_FORMAT_PCD_BINARY_COMPRESSED),
                                            ::testing::Bool()));

TEST(CloudIo, CompressedRoundTripOfManyPoints) {
    // Large enough for LZF to find repeats, with incompressible noise too.
    std::vector<float> xyz;
    uint32_t s = 12345;
    for (int i = 0; i < 3000; ++i) {
        s = s * 1664525u + 1013904223u;
        xyz.push_back(static_cast<float>(i % 10));
        xyz.push_back(static_cast<float>(s) * 1e-9f);
        xyz.push_back(1.0f);
    }
    Cloud c(afm_cloud_create(xyz.data(), nullptr, 3000));
    std::string path = tmp_path("many.pcd");
    ASSERT_EQ(afm_cloud_save(c.get(), path.c_str(), AFM_FORMAT_PCD_BINARY_COMPRESSED), 0);
    Cloud back;
    ASSERT_EQ(load(read_all(path), "many.pcd", back), 0) << afm_error_detail();
    EXPECT_EQ(points(back.get()), xyz);
}

TEST(CloudIo, SaveErrors) {
    float xyz[3] = {1, 2, 3};
    Cloud c(afm_cloud_create(xyz, nullptr, 1));
    EXPECT_EQ(afm_cloud_save(c.get(), tmp_path("x.bt").c_str(), AFM_FORMAT_OCTOMAP_BT), AFM_EUNSUPPORTED);
    EXPECT_EQ(afm_cloud_save(c.get(), tmp_path("x.ply").c_str(), AFM_FORMAT_AUTO), AFM_EINVAL);
    EXPECT_EQ(afm_cloud_save(nullptr, tmp_path("x.ply").c_str(), AFM_FORMAT_PLY_ASCII), AFM_EINVAL);
    EXPECT_EQ(afm_cloud_save(c.get(), "/nonexistent-dir/x.ply", AFM_FORMAT_PLY_ASCII), AFM_EIO);
    EXPECT_NE(std::string(afm_error_detail()).find("/nonexistent-dir/x.ply"), std::string::npos);
    // Saving over an existing file replaces it and leaves no temporary.
    std::string path = tmp_path("over.ply");
    ASSERT_EQ(afm_cloud_save(c.get(), path.c_str(), AFM_FORMAT_PLY_ASCII), 0);
    ASSERT_EQ(afm_cloud_save(c.get(), path.c_str(), AFM_FORMAT_PLY_BINARY_LE), 0);
    EXPECT_NE(read_all(path).find("binary_little_endian"), std::string::npos);
}

TEST(CloudIo, LoadMissingFileIsEio) {
    afm_cloud_t *c = reinterpret_cast<afm_cloud_t *>(0x1);
    EXPECT_EQ(afm_cloud_load("/nonexistent/room.ply", AFM_FORMAT_AUTO, nullptr, &c), AFM_EIO);
    EXPECT_EQ(c, reinterpret_cast<afm_cloud_t *>(0x1)); // untouched
    EXPECT_NE(std::string(afm_error_detail()).find("/nonexistent/room.ply"), std::string::npos);
    EXPECT_EQ(afm_cloud_load("/tmp", AFM_FORMAT_AUTO, nullptr, &c), AFM_EIO);
}

TEST(CloudIo, DetectionByMagicThenExtension) {
    const std::string ply = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                            "property float z\nend_header\n1 2 3\n";
    Cloud c;
    EXPECT_EQ(load(ply, "misnamed.pcd", c), 0) << afm_error_detail(); // magic wins
    const std::string pcd = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
    EXPECT_EQ(load(pcd, "noext", c), 0) << afm_error_detail();
    const std::string pcd_no_version = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n";
    EXPECT_EQ(load(pcd_no_version, "noext", c), 0) << afm_error_detail();
    const std::string pcd_comment_first = "# hand made\n" + pcd;
    EXPECT_EQ(load(pcd_comment_first, "a.PCD", c), 0) << afm_error_detail(); // by extension
    EXPECT_EQ(load("garbage", "noext", c), AFM_EFORMAT);
    EXPECT_NE(std::string(afm_error_detail()).find("noext"), std::string::npos);
}

// --- PLY ------------------------------------------------------------------

TEST(Ply, AsciiWithUnknownElementsAndProperties) {
    const std::string f = "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info nothing\r\n"
                          "element camera 1\r\nproperty float view_px\r\nproperty list uchar int junk\r\n"
                          "element vertex 3\r\nproperty uchar red\r\nproperty double x\r\nproperty float y\r\n"
                          "property list int float extra\r\nproperty float z\r\nproperty float nx\r\n"
                          "property float ny\r\nproperty float nz\r\n"
                          "element face 0\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
                          "1.5 3 7 8 9\r\n"
                          "255 1 2 0 3 0 0 2\r\n"
                          "\r\n"
                          "0 4 5 2 1.5 2.5 6 1 0 0\r\n"
                          "7 -1e-3 +8 1 0 9 0 0.6 0.8\r\n";
    Cloud c;
    ASSERT_EQ(load(f, "hand.ply", c), 0) << afm_error_detail();
    EXPECT_EQ(points(c.get()), (std::vector<float>{1, 2, 3, 4, 5, 6, -1e-3f, 8, 9}));
    // (0, 0, 2) is renormalised; the others are unit already.
    EXPECT_EQ(normals(c.get()), (std::vector<float>{0, 0, 1, 1, 0, 0, 0, 0.6f, 0.8f}));
}

TEST(Ply, BinaryBigEndianWithSkippedLists) {
    std::string f = "ply\nformat binary_big_endian 1.0\nelement junk 2\nproperty list uint16 float64 vals\n"
                    "property int8 k\nelement vertex 2\nproperty float64 x\nproperty int16 q\nproperty float32 y\n"
                    "property float32 z\nend_header\n";
    // junk 0: 2 doubles; junk 1: 0 doubles
    put<uint16_t>(f, 2, true), put<double>(f, 1.0, true), put<double>(f, 2.0, true), put<int8_t>(f, 5);
    put<uint16_t>(f, 0, true), put<int8_t>(f, 6);
    put<double>(f, 0.25, true), put<int16_t>(f, -3, true), put<float>(f, 1.5f, true), put<float>(f, -2, true);
    put<double>(f, 1e10, true), put<int16_t>(f, 0, true), put<float>(f, 0, true), put<float>(f, 7, true);
    Cloud c;
    ASSERT_EQ(load(f, "be.ply", c), 0) << afm_error_detail();
    EXPECT_EQ(points(c.get()), (std::vector<float>{0.25f, 1.5f, -2, 1e10f, 0, 7}));
    EXPECT_EQ(afm_cloud_normals(c.get()), nullptr);
}

// A mesh of one unit square in z = 0 made of one quad, as binary LE PLY with
// the given list types.
std::string quad_ply(const char *count_type, const char *index_type, int isize) {
    std::string f = std::string("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
                                "property float y\nproperty float z\nelement face 1\nproperty list ") +
                    count_type + " " + index_type + " vertex_indices\nend_header\n";
    float v[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    for (float x : v)
        put<float>(f, x);
    if (std::string(count_type).find("16") != std::string::npos || std::string(count_type) == "ushort")
        put<uint16_t>(f, 4);
    else if (std::string(count_type).find("32") != std::string::npos || std::string(count_type) == "int")
        put<int32_t>(f, 4);
    else
        put<uint8_t>(f, 4);
    for (int i = 0; i < 4; ++i) {
        if (isize == 1)
            put<uint8_t>(f, static_cast<uint8_t>(i));
        else if (isize == 2)
            put<uint16_t>(f, static_cast<uint16_t>(i));
        else
            put<uint32_t>(f, static_cast<uint32_t>(i));
    }
    return f;
}

TEST(Ply, QuadFaceWithVariousIndexTypes) {
    const struct {
        const char *ct, *it;
        int isize;
    } cases[] = {{"uchar", "int", 4},    {"uchar", "uint", 4},     {"uint8", "int32", 4}, {"ushort", "ushort", 2},
                 {"int", "uchar", 1},    {"uint16", "int16", 2},   {"char", "uint32", 4}, {"int32", "int8", 1}};
    afm_load_params_t p;
    afm_load_params_default(&p);
    p.mesh_sample_spacing = 0.01; // 10000 samples expected on 1 m^2
    for (const auto &k : cases) {
        Cloud c;
        ASSERT_EQ(load(quad_ply(k.ct, k.it, k.isize), "quad.ply", c, AFM_FORMAT_AUTO, &p), 0)
            << k.ct << " " << k.it << ": " << afm_error_detail();
        size_t n = afm_cloud_size(c.get());
        EXPECT_NEAR(static_cast<double>(n), 10000, 5) << k.ct << " " << k.it; // only remainders are random
        std::vector<float> xyz = points(c.get()), nrm = normals(c.get());
        ASSERT_EQ(nrm.size(), xyz.size());
        for (size_t i = 0; i < n; ++i) {
            ASSERT_GE(xyz[3 * i], 0.f);
            ASSERT_LE(xyz[3 * i], 1.f);
            ASSERT_GE(xyz[3 * i + 1], 0.f);
            ASSERT_LE(xyz[3 * i + 1], 1.f);
            ASSERT_EQ(xyz[3 * i + 2], 0.f);
            ASSERT_EQ(nrm[3 * i + 2], 1.f); // counter-clockwise seen from +z
        }
    }
}

// A closed axis-aligned box a x b x c as an ASCII PLY of 12 triangles with
// outward winding, plus its 8 vertices and a few things to skip.
std::string box_ply(double a, double b, double c) {
    std::ostringstream o;
    o << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 8; ++i)
        o << (i & 1 ? a : 0) << ' ' << (i & 2 ? b : 0) << ' ' << (i & 4 ? c : 0) << '\n';
    const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto &t : f)
        o << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    return o.str();
}

TEST(Ply, MeshSamplerCountPlacementNormalsDeterminism) {
    const double a = 0.5, b = 0.3, c = 0.2, area = 2 * (a * b + b * c + a * c);
    afm_load_params_t p;
    afm_load_params_default(&p);
    p.mesh_sample_spacing = 0.005;
    Cloud m;
    ASSERT_EQ(load(box_ply(a, b, c), "box.ply", m, AFM_FORMAT_AUTO, &p), 0) << afm_error_detail();
    const double expected = area / (p.mesh_sample_spacing * p.mesh_sample_spacing);
    const size_t n = afm_cloud_size(m.get());
    EXPECT_NEAR(static_cast<double>(n), expected, 12); // 12 remainders
    std::vector<float> xyz = points(m.get()), nrm = normals(m.get());
    ASSERT_EQ(nrm.size(), xyz.size());
    size_t on_face[6] = {0, 0, 0, 0, 0, 0};
    const double extent[3] = {a, b, c};
    for (size_t i = 0; i < n; ++i) {
        // Each sample lies on the box face its normal says, inside the face.
        int axis = -1;
        for (int k = 0; k < 3; ++k)
            if (std::fabs(nrm[3 * i + k]) == 1.f)
                axis = k;
        ASSERT_GE(axis, 0) << "normal not axis-aligned at sample " << i;
        const bool pos = nrm[3 * i + axis] > 0;
        EXPECT_NEAR(xyz[3 * i + axis], pos ? extent[axis] : 0.0, 1e-6);
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(xyz[3 * i + k], -1e-6);
            EXPECT_LE(xyz[3 * i + k], extent[k] + 1e-6);
        }
        ++on_face[2 * axis + (pos ? 1 : 0)];
    }
    for (int f = 0; f < 6; ++f) {
        double fa = f < 2 ? b * c : f < 4 ? a * c : a * b;
        EXPECT_NEAR(on_face[f], fa / (p.mesh_sample_spacing * p.mesh_sample_spacing), 3) << f;
    }
    // Deterministic for a seed, different for another.
    Cloud again, other;
    ASSERT_EQ(load(box_ply(a, b, c), "box.ply", again, AFM_FORMAT_AUTO, &p), 0);
    EXPECT_EQ(points(again.get()), xyz);
    p.seed = 2;
    ASSERT_EQ(load(box_ply(a, b, c), "box.ply", other, AFM_FORMAT_AUTO, &p), 0);
    EXPECT_NE(points(other.get()), xyz);
}

TEST(Ply, MeshSamplerIsUniformWithinATriangle) {
    // One right triangle; the share of samples in the half near the right
    // angle (x + y < 0.5 of a unit triangle holds 1/4 of its area) must match.
    const std::string f = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    afm_load_params_t p;
    afm_load_params_default(&p);
    p.mesh_sample_spacing = 0.002; // 125000 samples
    Cloud c;
    ASSERT_EQ(load(f, "tri.ply", c, AFM_FORMAT_AUTO, &p), 0);
    std::vector<float> xyz = points(c.get());
    size_t n = xyz.size() / 3, near = 0;
    for (size_t i = 0; i < n; ++i) {
        ASSERT_LE(xyz[3 * i] + xyz[3 * i + 1], 1.0f + 1e-6f);
        near += xyz[3 * i] + xyz[3 * i + 1] < 0.5f;
    }
    EXPECT_NEAR(static_cast<double>(near) / n, 0.25, 0.01);
}

TEST(Ply, TinyTrianglesStillGetSamples) {
    // 1000 triangles of 1/10 of a sample each: about 100 samples in total.
    std::ostringstream o;
    o << "ply\nformat ascii 1.0\nelement vertex 3000\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1000\nproperty list uchar int vertex_indices\nend_header\n";
    const double s = 0.02, leg = std::sqrt(2 * 0.1) * s;
    for (int i = 0; i < 1000; ++i)
        o << i << " 0 0\n" << i + leg << " 0 0\n" << i << ' ' << leg << " 0\n";
    for (int i = 0; i < 1000; ++i)
        o << "3 " << 3 * i << ' ' << 3 * i + 1 << ' ' << 3 * i + 2 << '\n';
    Cloud c;
    ASSERT_EQ(load(o.str(), "tiny.ply", c), 0) << afm_error_detail();
    EXPECT_NEAR(static_cast<double>(afm_cloud_size(c.get())), 100, 35);
}

TEST(Ply, NonFinitePointsAndFacesAreSkipped) {
    const std::string cloud = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                              "property float z\nend_header\n1 2 3\nnan 0 0\n0 inf 0\n4 5 6\n";
    Cloud c;
    ASSERT_EQ(load(cloud, "nan.ply", c), 0) << afm_error_detail();
    EXPECT_EQ(points(c.get()), (std::vector<float>{1, 2, 3, 4, 5, 6}));
    // Two triangles; the second touches a NaN vertex and is skipped.
    const std::string mesh = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\nnan 5 5\n3 0 1 2\n3 0 1 3\n";
    ASSERT_EQ(load(mesh, "nanmesh.ply", c), 0) << afm_error_detail();
    for (float v : points(c.get()))
        ASSERT_TRUE(std::isfinite(v));
    EXPECT_NEAR(static_cast<double>(afm_cloud_size(c.get())), 0.5 / (0.02 * 0.02), 1);
    const std::string all_nan = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\nnan nan nan\n";
    EXPECT_EQ(load(all_nan, "allnan.ply", c), AFM_EEMPTY);
}

TEST(Ply, TruncationAtEveryLengthIsAnError) {
    afm_load_params_t p;
    afm_load_params_default(&p);
    p.mesh_sample_spacing = 0.1;
    const std::string f = quad_ply("uchar", "int", 4);
    const size_t body = f.find("end_header\n") + 11;
    for (size_t len = 0; len < f.size(); ++len) {
        Cloud c;
        int rc = load(f.substr(0, len), "cut.ply", c, AFM_FORMAT_PLY_BINARY_LE, &p);
        // A header cut mid-word may read as an unsupported version instead.
        if (len < body)
            ASSERT_TRUE(rc == AFM_EFORMAT || rc == AFM_EUNSUPPORTED) << len << ": " << rc;
        else
            ASSERT_EQ(rc, AFM_EFORMAT) << len;
        ASSERT_NE(std::string(afm_error_detail()).find("cut.ply"), std::string::npos) << afm_error_detail();
    }
    Cloud c;
    EXPECT_EQ(load(f, "cut.ply", c, AFM_FORMAT_PLY_BINARY_LE, &p), 0);
}

// --- PCD ------------------------------------------------------------------

TEST(Pcd, AsciiWithCountedFieldsAndOrganisedNaN) {
    const std::string f = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                          "FIELDS x hist y z normal_x normal_y normal_z rgb\nSIZE 4 4 8 4 4 4 4 4\n"
                          "TYPE F F F F F F F U\nCOUNT 1 3 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 2\n"
                          "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n"
                          "1 9 9 9 2 3 0 0 1 255\n"
                          "nan 9 9 9 nan nan nan nan nan 0\n"
                          "\n"
                          "4 0 0 0 5 6 1 0 0 0\n"
                          "7 0 0 0 8 9 0 1 0 0\n";
    Cloud c;
    ASSERT_EQ(load(f, "org.pcd", c), 0) << afm_error_detail();
    EXPECT_EQ(points(c.get()), (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
    EXPECT_EQ(normals(c.get()), (std::vector<float>{0, 0, 1, 1, 0, 0, 0, 1, 0}));
    double o[3];
    EXPECT_EQ(afm_cloud_sensor_origin(c.get(), o), AFM_ENOTFOUND); // zero translation
}

TEST(Pcd, BinaryWithCountedFieldsAndViewpoint) {
    std::string f = "VERSION .7\nFIELDS desc x y z\nSIZE 2 8 8 4\nTYPE I F F F\nCOUNT 5 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                    "VIEWPOINT 1.5 -2 3 0.7071 0 0.7071 0\nPOINTS 2\nDATA binary\n";
    for (int i = 0; i < 2; ++i) {
        for (int k = 0; k < 5; ++k)
            put<int16_t>(f, -1);
        put<double>(f, 0.5 + i), put<double>(f, -1.25), put<float>(f, 1e-3f * i);
    }
    Cloud c;
    ASSERT_EQ(load(f, "bin.pcd", c), 0) << afm_error_detail();
    EXPECT_EQ(points(c.get()), (std::vector<float>{0.5f, -1.25f, 0, 1.5f, -1.25f, 1e-3f}));
    double o[3];
    ASSERT_EQ(afm_cloud_sensor_origin(c.get(), o), 0);
    EXPECT_EQ(o[0], 1.5);
    EXPECT_EQ(o[1], -2);
    EXPECT_EQ(o[2], 3);
}

// A binary_compressed PCD laid out as PCL writes it (structure of arrays,
// "_" padding fields holding no data), compressed with liblzf.
TEST(Pcd, CompressedLikePcl) {
    const int n = 50;
    std::string soa;
    for (int i = 0; i < n; ++i)
        put<float>(soa, static_cast<float>(i));
    for (int i = 0; i < n; ++i)
        put<float>(soa, i == 7 ? NAN : 2.0f);
    for (int i = 0; i < n; ++i)
        put<float>(soa, -0.5f * i);
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 2; ++k)
            put<uint8_t>(soa, static_cast<uint8_t>(i + k)); // "label" U 1 COUNT 2
    std::vector<char> lz(soa.size() * 2);
    unsigned cs = lzf_compress(soa.data(), static_cast<unsigned>(soa.size()), lz.data(), static_cast<unsigned>(lz.size()));
    ASSERT_GT(cs, 0u);
    std::string f = "VERSION 0.7\nFIELDS x y z _ label\nSIZE 4 4 4 1 1\nTYPE F F F U U\nCOUNT 1 1 1 4 2\n"
                    "WIDTH 50\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 50\nDATA binary_compressed\n";
    put<uint32_t>(f, cs), put<uint32_t>(f, static_cast<uint32_t>(soa.size()));
    f.append(lz.data(), cs);
    Cloud c;
    ASSERT_EQ(load(f, "lzf.pcd", c), 0) << afm_error_detail();
    ASSERT_EQ(afm_cloud_size(c.get()), 49u); // point 7 is NaN
    std::vector<float> xyz = points(c.get());
    EXPECT_EQ(xyz[0], 0);
    EXPECT_EQ(xyz[3 * 7], 8); // the 8th point left is the original 9th
    EXPECT_EQ(xyz[3 * 7 + 2], -4);
    // Corrupting the LZF stream or lying about a size is refused cleanly.
    for (size_t at : {f.size() - 1, f.size() - cs / 2, f.size() - cs}) {
        std::string bad = f;
        bad[at] = static_cast<char>(bad[at] ^ 0xff);
        Cloud d;
        int rc = load(bad, "lzf.pcd", d);
        EXPECT_TRUE(rc == 0 || rc == AFM_EFORMAT) << rc;
    }
    std::string lie = f;
    size_t size_at = f.size() - cs - 4;
    lie[size_at] = static_cast<char>(lie[size_at] + 1);
    Cloud d;
    EXPECT_EQ(load(lie, "lzf.pcd", d), AFM_EFORMAT);
}

TEST(Pcd, TruncationAtEveryLengthIsAnError) {
    std::vector<float> xyz;
    for (int i = 0; i < 40; ++i)
        xyz.push_back(0.25f * i);
    Cloud c(afm_cloud_create(xyz.data(), nullptr, 13));
    for (afm_format_t fmt : {AFM_FORMAT_PCD_BINARY, AFM_FORMAT_PCD_BINARY_COMPRESSED}) {
        std::string path = tmp_path("trunc.pcd");
        ASSERT_EQ(afm_cloud_save(c.get(), path.c_str(), fmt), 0);
        std::string f = read_all(path);
        const size_t body = f.find("DATA ") + (fmt == AFM_FORMAT_PCD_BINARY ? 12 : 23);
        ASSERT_EQ(f[body - 1], '\n');
        for (size_t len = 0; len < f.size(); ++len) {
            Cloud d;
            int rc = load(f.substr(0, len), "cut.pcd", d, fmt);
            if (len < body) // "DATA binary_compr" is an unsupported DATA kind
                ASSERT_TRUE(rc == AFM_EFORMAT || rc == AFM_EUNSUPPORTED) << len << ": " << rc;
            else
                ASSERT_EQ(rc, AFM_EFORMAT) << fmt << " " << len;
            ASSERT_NE(std::string(afm_error_detail()).find("cut.pcd"), std::string::npos);
        }
    }
}

// --- OctoMap --------------------------------------------------------------

std::set<std::tuple<float, float, float>> as_set(const afm_cloud_t *c) {
    std::set<std::tuple<float, float, float>> s;
    std::vector<float> p = points(c);
    for (size_t i = 0; i + 2 < p.size(); i += 3)
        s.insert(std::make_tuple(p[i], p[i + 1], p[i + 2]));
    return s;
}

// A tree with 3 scattered occupied voxels, one free voxel and a full 2x2x2
// block that prunes into one leaf at depth 15.
template <typename Tree> void fill(Tree &t, std::set<std::tuple<float, float, float>> &want) {
    const double res = t.getResolution();
    auto occ = [&](double x, double y, double z) {
        t.updateNode(octomap::point3d(float(x), float(y), float(z)), true);
        octomap::OcTreeKey k = t.coordToKey(octomap::point3d(float(x), float(y), float(z)));
        want.insert(std::make_tuple(float(t.keyToCoord(k[0])), float(t.keyToCoord(k[1])), float(t.keyToCoord(k[2]))));
    };
    occ(0.05, 0.05, 0.05);
    occ(1.23, -0.4, 2.0);
    occ(-3, 4, -1);
    t.updateNode(octomap::point3d(2, 2, 2), false);
    for (int i = 0; i < 8; ++i)
        occ(0.8 + res * 0.5 + (i & 1) * res, 0.8 + res * 0.5 + (i & 2 ? res : 0), 0.8 + res * 0.5 + (i & 4 ? res : 0));
    t.updateInnerOccupancy();
    t.prune();
}

TEST(Octomap, BinaryTreeRoundTrip) {
    octomap::OcTree tree(0.1);
    std::set<std::tuple<float, float, float>> want;
    fill(tree, want);
    std::stringstream ss;
    ASSERT_TRUE(tree.writeBinary(ss));
    Cloud c;
    ASSERT_EQ(load(ss.str(), "map.bt", c), 0) << afm_error_detail();
    EXPECT_EQ(afm_cloud_size(c.get()), 11u);
    EXPECT_EQ(as_set(c.get()), want);
    EXPECT_EQ(afm_cloud_normals(c.get()), nullptr);
}

TEST(Octomap, FullTreeRoundTripOcTreeAndColorOcTree) {
    {
        octomap::OcTree tree(0.05);
        std::set<std::tuple<float, float, float>> want;
        fill(tree, want);
        std::stringstream ss;
        ASSERT_TRUE(tree.write(ss));
        Cloud c;
        ASSERT_EQ(load(ss.str(), "map.ot", c, AFM_FORMAT_OCTOMAP_OT), 0) << afm_error_detail();
        EXPECT_EQ(as_set(c.get()), want);
    }
    {
        octomap::ColorOcTree tree(0.2);
        std::set<std::tuple<float, float, float>> want;
        fill(tree, want);
        std::stringstream ss;
        ASSERT_TRUE(tree.write(ss));
        Cloud c;
        ASSERT_EQ(load(ss.str(), "color.ot", c), 0) << afm_error_detail();
        EXPECT_EQ(as_set(c.get()), want);
    }
}

TEST(Octomap, CoarseLeafExpandsToFinestVoxels) {
    // Setting a node at depth 14 makes one leaf covering 4x4x4 voxels.
    octomap::OcTree tree(0.1);
    octomap::OcTreeKey k = tree.coordToKey(octomap::point3d(0.5f, 0.5f, 0.5f));
    tree.updateNode(k, true);
    tree.setNodeValue(k, tree.getClampingThresMaxLog());
    for (int i = 0; i < 64; ++i) {
        octomap::OcTreeKey q = k;
        q[0] = static_cast<octomap::key_type>((k[0] & ~3u) + (i & 3));
        q[1] = static_cast<octomap::key_type>((k[1] & ~3u) + ((i >> 2) & 3));
        q[2] = static_cast<octomap::key_type>((k[2] & ~3u) + ((i >> 4) & 3));
        tree.setNodeValue(q, tree.getClampingThresMaxLog());
    }
    tree.prune();
    size_t leaves = 0;
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
        ++leaves;
        EXPECT_EQ(it.getDepth(), 14u);
    }
    ASSERT_EQ(leaves, 1u);
    std::stringstream ss;
    tree.writeBinary(ss);
    Cloud c;
    ASSERT_EQ(load(ss.str(), "coarse.bt", c), 0) << afm_error_detail();
    EXPECT_EQ(afm_cloud_size(c.get()), 64u);
    EXPECT_EQ(as_set(c.get()).size(), 64u);
    afm_load_params_t p;
    afm_load_params_default(&p);
    p.max_points = 63;
    EXPECT_EQ(load(ss.str(), "coarse.bt", c, AFM_FORMAT_AUTO, &p), AFM_ERANGE);
}

TEST(Octomap, TruncatedOrCorruptTreesAreErrors) {
    octomap::OcTree tree(0.1);
    std::set<std::tuple<float, float, float>> want;
    fill(tree, want);
    std::stringstream bt, ot;
    tree.writeBinary(bt);
    tree.write(ot);
    for (const std::string &f : {bt.str(), ot.str()}) {
        for (size_t len = 0; len < f.size(); ++len) {
            Cloud c;
            int rc = load(f.substr(0, len), "cut.bt", c);
            ASSERT_EQ(rc, AFM_EFORMAT) << len << ": " << afm_error_detail();
            ASSERT_NE(std::string(afm_error_detail()).find("cut.bt"), std::string::npos);
        }
    }
    // Every node claiming children forever must stop at depth 16.
    std::string deep = "# Octomap OcTree binary file\nid OcTree\nsize 100\nres 0.1\ndata\n" + std::string(200, '\xff');
    Cloud c;
    EXPECT_EQ(load(deep, "deep.bt", c), AFM_EFORMAT);
    std::string unknown = "# Octomap OcTree file\nid SemanticOcTree\nsize 1\nres 0.1\ndata\nxxxxx";
    EXPECT_EQ(load(unknown, "sem.ot", c), AFM_EUNSUPPORTED);
}

// --- malformed inputs -----------------------------------------------------

TEST(CloudIo, MalformedInputsTable) {
    const std::string v3 = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                           "property float z\n";
    const std::string mesh_hdr = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                 "end_header\n0 0 0\n1 0 0\n0 1 0\n";
    const std::string pcd_hdr = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
    std::string be_lie = "ply\nformat binary_big_endian 1.0\nelement vertex 1000000\nproperty float x\n"
                         "property float y\nproperty float z\nend_header\n" + std::string(24, '\0');
    const struct {
        const char *what;
        std::string bytes;
        int code;
    } cases[] = {
        {"empty", "", AFM_EFORMAT},
        {"ply magic only", "ply\n", AFM_EFORMAT},
        {"ply no format", "ply\nelement vertex 1\nend_header\n", AFM_EFORMAT},
        {"ply bad encoding", "ply\nformat binary_middle_endian 1.0\nend_header\n", AFM_EFORMAT},
        {"ply version 2", "ply\nformat ascii 2.0\nend_header\n", AFM_EUNSUPPORTED},
        {"ply no vertex", "ply\nformat ascii 1.0\nend_header\n", AFM_EFORMAT},
        {"ply no z", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
         AFM_EFORMAT},
        {"ply int x", "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty float y\n"
                      "property float z\nend_header\n1 2 3\n",
         AFM_EUNSUPPORTED},
        {"ply unknown type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", AFM_EFORMAT},
        {"ply property first", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", AFM_EFORMAT},
        {"ply no end_header", v3, AFM_EFORMAT},
        {"ply too few values", v3 + "end_header\n1 2 3\n4 5\n", AFM_EFORMAT},
        {"ply too many values", v3 + "end_header\n1 2 3\n4 5 6 7\n", AFM_EFORMAT},
        {"ply not a number", v3 + "end_header\n1 2 3\n4 five 6\n", AFM_EFORMAT},
        {"ply comma decimal", v3 + "end_header\n1 2 3\n4,5 5 6\n", AFM_EFORMAT},
        {"ply missing vertex", v3 + "end_header\n1 2 3\n", AFM_EFORMAT},
        {"ply zero vertices", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                              "property float z\nend_header\n",
         AFM_EEMPTY},
        {"ply count over max", "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\n"
                               "property float y\nproperty float z\nend_header\n",
         AFM_ERANGE},
        {"ply header lies", be_lie, AFM_EFORMAT},
        {"ply index out of range", mesh_hdr + "3 0 1 3\n", AFM_EFORMAT},
        {"ply negative index", mesh_hdr + "3 0 -1 2\n", AFM_EFORMAT},
        {"ply negative list count", mesh_hdr + "-3 0 1 2\n", AFM_EFORMAT},
        {"ply list too long", mesh_hdr + "4 0 1 2\n", AFM_EFORMAT},
        {"ply float index", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar float vertex_indices\n"
                            "end_header\n",
         AFM_EFORMAT},
        {"ply degenerate mesh", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                "end_header\n0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n",
         AFM_EEMPTY},
        {"ply huge mesh", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                          "end_header\n0 0 0\n1e6 0 0\n0 1e6 0\n3 0 1 2\n",
         AFM_ERANGE},
        {"pcd no data", pcd_hdr + "WIDTH 1\nPOINTS 1\n", AFM_EFORMAT},
        {"pcd no fields", "VERSION .7\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", AFM_EFORMAT},
        {"pcd size count mismatch", "VERSION .7\nFIELDS x y z\nSIZE 4 4\nDATA ascii\n", AFM_EFORMAT},
        {"pcd bad size", "VERSION .7\nFIELDS x y z\nSIZE 4 4 3\nDATA ascii\n", AFM_EFORMAT},
        {"pcd bad type", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nDATA ascii\n", AFM_EFORMAT},
        {"pcd int x", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE I F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
         AFM_EUNSUPPORTED},
        {"pcd no z", "VERSION .7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n", AFM_EFORMAT},
        {"pcd wh mismatch", pcd_hdr + "WIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n", AFM_EFORMAT},
        {"pcd bad viewpoint", pcd_hdr + "WIDTH 1\nVIEWPOINT 0 0 0 1 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n",
         AFM_EFORMAT},
        {"pcd unknown data", pcd_hdr + "WIDTH 1\nPOINTS 1\nDATA zip\n", AFM_EUNSUPPORTED},
        {"pcd too few points", pcd_hdr + "WIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n", AFM_EFORMAT},
        {"pcd short line", pcd_hdr + "WIDTH 2\nPOINTS 2\nDATA ascii\n1 2 3\n4 5\n", AFM_EFORMAT},
        {"pcd binary short", pcd_hdr + "WIDTH 2\nPOINTS 2\nDATA binary\n" + std::string(20, '\0'), AFM_EFORMAT},
        {"pcd compressed lie", pcd_hdr + "WIDTH 1000000\nPOINTS 1000000\nDATA binary_compressed\n" +
                                   std::string("\x04\x00\x00\x00\x00\x1b\xb7\x00", 8) + "abcd",
         AFM_EFORMAT},
        {"pcd over max", pcd_hdr + "WIDTH 99999999999\nPOINTS 99999999999\nDATA binary\n", AFM_ERANGE},
        {"pcd all nan", pcd_hdr + "WIDTH 1\nPOINTS 1\nDATA ascii\nnan nan nan\n", AFM_EEMPTY},
        {"octomap no data line", "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\n", AFM_EFORMAT},
        {"octomap bad res", "# Octomap OcTree binary file\nid OcTree\nsize 1\nres -1\ndata\n\x00\x00",
         AFM_EFORMAT},
        {"octomap no id", "# Octomap OcTree binary file\nsize 1\nres 0.1\ndata\n", AFM_EFORMAT},
        {"octomap size lie", std::string("# Octomap OcTree binary file\nid OcTree\nsize 5\nres 0.1\ndata\n\x02\x00", 62),
         AFM_EFORMAT},
        {"octomap empty", "# Octomap OcTree binary file\nid OcTree\nsize 0\nres 0.1\ndata\n", AFM_EEMPTY},
        {"octomap junk keyword", "# Octomap OcTree file\nid OcTree\nsize 1\nfoo bar\nres 0.1\ndata\n", AFM_EFORMAT},
    };
    for (const auto &k : cases) {
        Cloud c;
        int rc = load(k.bytes, "bad-input.xyz", c);
        EXPECT_EQ(rc, k.code) << k.what << ": " << afm_error_detail();
        EXPECT_FALSE(c) << k.what;
        EXPECT_NE(std::string(afm_error_detail()).find("bad-input.xyz"), std::string::npos)
            << k.what << ": " << afm_error_detail();
    }
}

TEST(CloudIo, AsciiErrorsNameTheLine) {
    const std::string f = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n1 2 3\n4 5 6\n7 8\n";
    Cloud c;
    ASSERT_EQ(load(f, "room.ply", c), AFM_EFORMAT);
    EXPECT_NE(std::string(afm_error_detail()).find("room.ply: line 10"), std::string::npos) << afm_error_detail();
}

// --- per-point labels -----------------------------------------------------

std::vector<uint32_t> labels(const afm_cloud_t *c) {
    const uint32_t *l = afm_cloud_labels(c);
    return l ? std::vector<uint32_t>(l, l + afm_cloud_size(c)) : std::vector<uint32_t>();
}

TEST(CloudIo, SetLabels) {
    float xyz[6] = {1, 2, 3, 4, 5, 6};
    Cloud c(afm_cloud_create(xyz, nullptr, 2));
    ASSERT_TRUE(c);
    EXPECT_EQ(afm_cloud_labels(c.get()), nullptr); // create gives none
    uint32_t l[3] = {7, 4294967295u, 1};
    EXPECT_EQ(afm_cloud_set_labels(c.get(), l, 3), AFM_EINVAL); // n != size
    EXPECT_EQ(afm_cloud_set_labels(c.get(), nullptr, 2), AFM_EINVAL);
    EXPECT_EQ(afm_cloud_set_labels(nullptr, l, 2), AFM_EINVAL);
    EXPECT_EQ(afm_cloud_labels(c.get()), nullptr); // failures leave it unchanged
    ASSERT_EQ(afm_cloud_set_labels(c.get(), l, 2), 0);
    l[0] = 0; // copied
    EXPECT_EQ(labels(c.get()), (std::vector<uint32_t>{7, 4294967295u}));
    ASSERT_EQ(afm_cloud_set_labels(c.get(), nullptr, 0), 0);
    EXPECT_EQ(afm_cloud_labels(c.get()), nullptr);
}

class CloudIoLabelRoundTrip : public ::testing::TestWithParam<std::tuple<afm_format_t, bool>> {};

TEST_P(CloudIoLabelRoundTrip, LabelsSurviveSaveAndLoad) {
    const afm_format_t fmt = std::get<0>(GetParam());
    const bool with_normals = std::get<1>(GetParam());
    std::vector<float> xyz = {0.1f, -2.5e-7f, 1e30f, 3.14159274f, -0.0f, 123456.789f, 1.0f / 3, 2, -7};
    std::vector<float> n = {0, 0, 1, 0.6f, 0.8f, 0, -1, 0, 0};
    // 0, the largest uint32 and one above 2^24 (a float could not hold it).
    const std::vector<uint32_t> lab = {0, 4294967295u, 16777217u};
    Cloud c(afm_cloud_create(xyz.data(), with_normals ? n.data() : nullptr, 3));
    ASSERT_TRUE(c);
    ASSERT_EQ(afm_cloud_set_labels(c.get(), lab.data(), lab.size()), 0);
    const bool pcd = fmt >= AFM_FORMAT_PCD_ASCII;
    std::string path = tmp_path(pcd ? "lab.pcd" : "lab.ply");
    ASSERT_EQ(afm_cloud_save(c.get(), path.c_str(), fmt), 0) << afm_error_detail();
    afm_cloud_t *raw = nullptr;
    ASSERT_EQ(afm_cloud_load(path.c_str(), AFM_FORMAT_AUTO, nullptr, &raw), 0) << afm_error_detail();
    Cloud back(raw);
    EXPECT_EQ(points(back.get()), xyz);
    EXPECT_EQ(normals(back.get()), with_normals ? n : std::vector<float>());
    EXPECT_EQ(labels(back.get()), lab);
    // A cloud without labels writes none and reads back without.
    ASSERT_EQ(afm_cloud_set_labels(c.get(), nullptr, 0), 0);
    ASSERT_EQ(afm_cloud_save(c.get(), path.c_str(), fmt), 0) << afm_error_detail();
    Cloud plain;
    ASSERT_EQ(load(read_all(path), "plain", plain), 0) << afm_error_detail();
    EXPECT_EQ(afm_cloud_labels(plain.get()), nullptr);
}

INSTANTIATE_TEST_SUITE_P(CloudIo, CloudIoLabelRoundTrip,
                         ::testing::Combine(::testing::Values(AFM_FORMAT_PLY_ASCII, AFM_FORMAT_PLY_BINARY_LE,
                                                              AFM_FORMAT_PLY_BINARY_BE, AFM_FORMAT_PCD_ASCII,
                                                              AFM_FORMAT_PCD_BINARY,
                                                              AFM_FORMAT_PCD_BINARY_COMPRESSED),
                                            ::testing::Bool()));

TEST(Ply, LabelsOfEveryIntegerTypeFollowTheirPoints) {
    // Binary big-endian: labels as short, a skipped NaN point, a zero normal
    // (dropped in the builder's compaction) — labels stay with their points.
    std::string f = "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nproperty short label\nproperty float nx\nproperty float ny\n"
                    "property float nz\nend_header\n";
    const float v[4][3] = {{1, 2, 3}, {NAN, 0, 0}, {4, 5, 6}, {7, 8, 9}};
    const int16_t l[4] = {5, 6, 7, 32767};
    const float nz[4] = {1, 1, 0, 1}; // point 2 has a zero normal
    for (int i = 0; i < 4; ++i) {
        for (float x : v[i])
            put<float>(f, x, true);
        put<int16_t>(f, l[i], true);
        put<float>(f, 0, true), put<float>(f, 0, true), put<float>(f, nz[i], true);
    }
    Cloud c;
    ASSERT_EQ(load(f, "be.ply", c), 0) << afm_error_detail();
    EXPECT_EQ(points(c.get()), (std::vector<float>{1, 2, 3, 7, 8, 9}));
    EXPECT_EQ(labels(c.get()), (std::vector<uint32_t>{5, 32767}));

    const char *types[] = {"char", "uchar", "int16", "ushort", "int", "uint32", "float", "double"};
    for (const char *t : types) {
        std::string a = std::string("ply\nformat ascii 1.0\nelement vertex 2\nproperty ") + t +
                        " label\nproperty float x\nproperty float y\nproperty float z\n"
                        "property list uchar int label_list\nend_header\n3 1 2 3 0\n100 4 5 6 2 7 8\n";
        ASSERT_EQ(load(a, "types.ply", c), 0) << t << ": " << afm_error_detail();
        EXPECT_EQ(labels(c.get()), (std::vector<uint32_t>{3, 100})) << t;
    }
}

// ScanNet-style clouds hold a class and an object instance per point:
// label_property picks which is read as the labels.
TEST(CloudIo, LabelPropertyNamesTheLabelsRead) {
    const std::string ply = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                            "property float z\nproperty int label\nproperty int instance\nend_header\n"
                            "1 2 3 5 17\n4 5 6 7 0\n";
    const std::string pcd = "VERSION 0.7\nFIELDS x y z label instance\nSIZE 4 4 4 4 4\nTYPE F F F I I\n"
                            "COUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 5 17\n4 5 6 7 0\n";
    afm_load_params_t p;
    afm_load_params_default(&p);
    EXPECT_STREQ(p.label_property, "label");
    for (const auto &[bytes, name] : {std::make_pair(ply, "two.ply"), std::make_pair(pcd, "two.pcd")}) {
        Cloud c;
        ASSERT_EQ(load(bytes, name, c, AFM_FORMAT_AUTO, &p), 0) << afm_error_detail();
        EXPECT_EQ(labels(c.get()), (std::vector<uint32_t>{5, 7})) << name;
        std::strcpy(p.label_property, "instance");
        ASSERT_EQ(load(bytes, name, c, AFM_FORMAT_AUTO, &p), 0) << afm_error_detail();
        EXPECT_EQ(labels(c.get()), (std::vector<uint32_t>{17, 0})) << name;
        std::strcpy(p.label_property, "segment"); // absent: no labels
        ASSERT_EQ(load(bytes, name, c, AFM_FORMAT_AUTO, &p), 0) << afm_error_detail();
        EXPECT_EQ(afm_cloud_labels(c.get()), nullptr) << name;
        p.label_property[0] = '\0';
        EXPECT_EQ(load(bytes, name, c, AFM_FORMAT_AUTO, &p), AFM_EINVAL) << name;
        std::memset(p.label_property, 'x', sizeof p.label_property); // no NUL
        EXPECT_EQ(load(bytes, name, c, AFM_FORMAT_AUTO, &p), AFM_EINVAL) << name;
        EXPECT_NE(std::string(afm_error_detail()).find("label_property"), std::string::npos);
        afm_load_params_default(&p);
    }
}

TEST(Ply, BadLabelsAreRefusedNamingTheVertex) {
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                             "property float z\nproperty ";
    const struct {
        const char *type, *second;
        int rc;
    } cases[] = {{"int", "-1", AFM_EUNSUPPORTED}, // labels are unsigned
                 {"float", "2.5", AFM_EFORMAT},   // not an integer
                 {"double", "nan", AFM_EFORMAT},
                 {"int", "x", AFM_EFORMAT}};
    for (const auto &k : cases) {
        Cloud c;
        const std::string f = head + k.type + " label\nend_header\n0 0 0 1\n1 1 1 " + k.second + "\n";
        EXPECT_EQ(load(f, "bad.ply", c), k.rc) << k.type << " " << k.second;
        EXPECT_EQ(c, nullptr);
        const std::string msg = afm_error_detail();
        EXPECT_NE(msg.find("bad.ply"), std::string::npos) << msg;
    }
    Cloud c;
    ASSERT_EQ(load(head + "int label\nend_header\n0 0 0 1\n1 1 1 -1\n", "neg.ply", c), AFM_EUNSUPPORTED);
    EXPECT_NE(std::string(afm_error_detail()).find("vertex 1"), std::string::npos) << afm_error_detail();
}

// A labelled ASCII mesh of four faces side by side along x, so each sample's
// face is known from its x: (5,5,7) -> 5 by majority; (1,2,3) -> 1, the
// first vertex's; (3,4,4) -> 4 by majority; the quad (9,8,8,9), a tie, -> 9,
// the label met first. The face element comes first to show the faces'
// labels wait for the vertices.
std::string labelled_mesh_ply() {
    std::ostringstream o;
    o << "ply\nformat ascii 1.0\nelement face 4\nproperty list uchar int vertex_indices\n"
         "element vertex 13\nproperty float x\nproperty float y\nproperty float z\nproperty uchar label\n"
         "end_header\n3 0 1 2\n3 3 4 5\n3 6 7 8\n4 9 10 11 12\n";
    const int tri_labels[3][3] = {{5, 5, 7}, {1, 2, 3}, {3, 4, 4}};
    for (int t = 0; t < 3; ++t) {
        const double x0 = 2.0 * t;
        o << x0 << " 0 0 " << tri_labels[t][0] << '\n'
          << x0 + 1 << " 0 0 " << tri_labels[t][1] << '\n'
          << x0 << " 1 0 " << tri_labels[t][2] << '\n';
    }
    o << "6 0 0 9\n7 0 0 8\n7 1 0 8\n6 1 0 9\n";
    return o.str();
}

TEST(Ply, MeshSamplesTakeTheirFacesMajorityLabel) {
    afm_load_params_t p;
    afm_load_params_default(&p);
    p.mesh_sample_spacing = 0.05; // 200 samples per triangle, 400 on the quad
    Cloud c;
    ASSERT_EQ(load(labelled_mesh_ply(), "faces.ply", c, AFM_FORMAT_AUTO, &p), 0) << afm_error_detail();
    const size_t n = afm_cloud_size(c.get());
    ASSERT_GT(n, 900u);
    const std::vector<float> xyz = points(c.get());
    const std::vector<uint32_t> lab = labels(c.get());
    ASSERT_EQ(lab.size(), n);
    const uint32_t expect[4] = {5, 1, 4, 9};
    size_t seen[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < n; ++i) {
        const int face = std::min(3, static_cast<int>(xyz[3 * i] / 2));
        ASSERT_EQ(lab[i], expect[face]) << "sample " << i << " at x = " << xyz[3 * i];
        ++seen[face];
    }
    for (int f = 0; f < 4; ++f)
        EXPECT_GT(seen[f], 100u) << f;
    // The same mesh without labels gives the same points and no labels.
    std::string plain = labelled_mesh_ply();
    plain.replace(plain.find("property uchar label\n"), 21, "property uchar other\n");
    Cloud d;
    ASSERT_EQ(load(plain, "faces.ply", d, AFM_FORMAT_AUTO, &p), 0) << afm_error_detail();
    EXPECT_EQ(points(d.get()), xyz);
    EXPECT_EQ(afm_cloud_labels(d.get()), nullptr);
}

TEST(Pcd, LabelFieldsOfEveryKind) {
    // ASCII with an F label holding integers and a NaN point in between.
    const std::string a = "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                          "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3 7\nnan 0 0 8\n4 5 6 16777216\n";
    Cloud c;
    ASSERT_EQ(load(a, "f.pcd", c), 0) << afm_error_detail();
    EXPECT_EQ(labels(c.get()), (std::vector<uint32_t>{7, 16777216}));
    std::string half = a;
    half.replace(half.find(" 7\n"), 3, " 7.5\n");
    EXPECT_EQ(load(half, "half.pcd", c), AFM_EFORMAT);
    EXPECT_NE(std::string(afm_error_detail()).find("half.pcd: line 10: point 0"), std::string::npos)
        << afm_error_detail();

    // Binary: I 2 label before the coordinates; a negative one is refused.
    std::string b = "VERSION 0.7\nFIELDS label x y z\nSIZE 2 4 4 4\nTYPE I F F F\nCOUNT 1 1 1 1\nWIDTH 2\n"
                    "POINTS 2\nDATA binary\n";
    put<int16_t>(b, 5), put<float>(b, 1), put<float>(b, 2), put<float>(b, 3);
    put<int16_t>(b, 30000), put<float>(b, 4), put<float>(b, 5), put<float>(b, 6);
    ASSERT_EQ(load(b, "i.pcd", c), 0) << afm_error_detail();
    EXPECT_EQ(points(c.get()), (std::vector<float>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(labels(c.get()), (std::vector<uint32_t>{5, 30000}));
    b[b.find("DATA binary\n") + 12] = static_cast<char>(0xff), b[b.find("DATA binary\n") + 13] = static_cast<char>(0xff);
    EXPECT_EQ(load(b, "i.pcd", c), AFM_EUNSUPPORTED); // label -1

    // A counted "label" (a descriptor, not one label per point) is skipped.
    const std::string counted = "VERSION 0.7\nFIELDS x y z label\nCOUNT 1 1 1 2\nWIDTH 1\nPOINTS 1\nDATA ascii\n"
                                "1 2 3 4 5\n";
    ASSERT_EQ(load(counted, "counted.pcd", c), 0) << afm_error_detail();
    EXPECT_EQ(afm_cloud_labels(c.get()), nullptr);

    // binary_compressed with a U 4 label, as PCL writes PointXYZL.
    std::string soa;
    for (float x : {1.f, 4.f})
        put<float>(soa, x);
    for (float y : {2.f, 5.f})
        put<float>(soa, y);
    for (float z : {3.f, 6.f})
        put<float>(soa, z);
    for (uint32_t l : {4000000000u, 0u})
        put<uint32_t>(soa, l);
    std::vector<char> lz(soa.size() * 2 + 16);
    unsigned cs = lzf_compress(soa.data(), static_cast<unsigned>(soa.size()), lz.data(), static_cast<unsigned>(lz.size()));
    ASSERT_GT(cs, 0u);
    std::string z = "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\n"
                    "POINTS 2\nDATA binary_compressed\n";
    put<uint32_t>(z, cs), put<uint32_t>(z, static_cast<uint32_t>(soa.size()));
    z.append(lz.data(), cs);
    ASSERT_EQ(load(z, "z.pcd", c), 0) << afm_error_detail();
    EXPECT_EQ(labels(c.get()), (std::vector<uint32_t>{4000000000u, 0}));
}

// --- real data ------------------------------------------------------------

TEST(CloudIo, LoadsTheScanNetMesh) {
    const char *env = std::getenv("AFM_SHARED_DATA");
    std::string dir = env && *env ? env : "../shared/data";
    std::string path = dir + "/scannet-scene0470_00/scene0470_00_vh_clean_2.ply";
    if (access(path.c_str(), R_OK) != 0)
        GTEST_SKIP() << path << " is absent (set AFM_SHARED_DATA to the shared data directory)";
    afm_cloud_t *raw = nullptr;
    ASSERT_EQ(afm_cloud_load(path.c_str(), AFM_FORMAT_AUTO, nullptr, &raw), 0) << afm_error_detail();
    Cloud c(raw);
    const size_t n = afm_cloud_size(c.get());
    // The mesh's faces add up to 23.08 m^2 (summed independently), so
    // 57 700 +- a few hundred samples at the default 0.02 m.
    EXPECT_GT(n, 56500u);
    EXPECT_LT(n, 59000u);
    ASSERT_NE(afm_cloud_normals(c.get()), nullptr);
    std::vector<float> p = points(c.get());
    float lo[3] = {1e9f, 1e9f, 1e9f}, hi[3] = {-1e9f, -1e9f, -1e9f};
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k)
            lo[k] = std::min(lo[k], p[3 * i + k]), hi[k] = std::max(hi[k], p[3 * i + k]);
    for (int k = 0; k < 2; ++k) {
        EXPECT_GT(hi[k] - lo[k], 2.0f) << k;
        EXPECT_LT(hi[k] - lo[k], 15.0f) << k;
    }
    // z up, metres: the scan rises 1.37 m above the floor at z = 0.
    EXPECT_GT(hi[2] - lo[2], 1.0f);
    EXPECT_LT(hi[2] - lo[2], 4.0f);
    EXPECT_NEAR(lo[2], 0.0f, 0.1f);
}

// The NYU40 labels of the ScanNet mesh (1 wall, 2 floor, 5 chair, 7 table)
// reach the samples: floor samples lie at the floor, chair and table samples
// above it at furniture heights.
TEST(CloudIo, LoadsTheScanNetLabels) {
    const char *env = std::getenv("AFM_SHARED_DATA");
    std::string dir = env && *env ? env : "../shared/data";
    std::string path = dir + "/scannet-scene0470_00/scene0470_00_vh_clean_2.labels.ply";
    if (access(path.c_str(), R_OK) != 0)
        GTEST_SKIP() << path << " is absent (set AFM_SHARED_DATA to the shared data directory)";
    afm_cloud_t *raw = nullptr;
    ASSERT_EQ(afm_cloud_load(path.c_str(), AFM_FORMAT_AUTO, nullptr, &raw), 0) << afm_error_detail();
    Cloud c(raw);
    const size_t n = afm_cloud_size(c.get());
    EXPECT_GT(n, 56500u);
    const std::vector<uint32_t> lab = labels(c.get());
    ASSERT_EQ(lab.size(), n);
    const std::vector<float> p = points(c.get());
    std::map<uint32_t, size_t> count;
    std::map<uint32_t, double> zsum, zmax;
    for (size_t i = 0; i < n; ++i) {
        ++count[lab[i]];
        zsum[lab[i]] += p[3 * i + 2];
        zmax[lab[i]] = std::max(zmax[lab[i]], static_cast<double>(p[3 * i + 2]));
    }
    for (uint32_t l : {1u, 2u, 5u, 7u})
        ASSERT_GT(count[l], 500u) << "label " << l;
    EXPECT_NEAR(zsum[2] / count[2], 0.07, 0.05); // the floor, a few cm above z = 0
    EXPECT_LT(zmax[2], 0.25);
    EXPECT_GT(zsum[5] / count[5], 0.25);          // chairs: seats and backs
    EXPECT_LT(zmax[5], 1.3);
    EXPECT_GT(zsum[7] / count[7], 0.3);           // the table (top and legs)
    EXPECT_LT(zmax[7], 1.0);
    EXPECT_GT(zmax[1], 1.0);                      // walls rise above the furniture
}

} // namespace
