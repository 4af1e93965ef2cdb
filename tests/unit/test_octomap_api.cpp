// afm/octomap.h: a program's own OcTree as afm reads it — the occupied keys
// and their cloud equal what afm_cloud_load reads from the tree's file, and
// afm_octomap_check says exactly which bytes OctoMap's readers may take.
#include "afm/cloud.h"
#include "afm/octomap.h"

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

// Three scattered occupied voxels, a free one and a 2x2x2 block that
// prunes into one leaf at depth 15; the packed keys of the occupied ones.
std::set<uint64_t> fill(octomap::OcTree &t) {
    std::set<uint64_t> want;
    const double r = t.getResolution();
    auto occ = [&](double x, double y, double z) {
        const octomap::point3d p(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
        t.updateNode(p, true);
        const octomap::OcTreeKey k = t.coordToKey(p);
        want.insert(afm_octomap_key(k[0], k[1], k[2]));
    };
    occ(0.05, 0.05, 0.05);
    occ(1.23, -0.4, 2.0);
    occ(-3, 4, -1);
    t.updateNode(octomap::point3d(2, 2, 2), false);
    for (int i = 0; i < 8; ++i)
        occ(0.8 + r * 0.5 + (i & 1) * r, 0.8 + r * 0.5 + (i & 2 ? r : 0), 0.8 + r * 0.5 + (i & 4 ? r : 0));
    t.updateInnerOccupancy();
    t.prune();
    return want;
}

std::vector<uint64_t> keys_of(const std::string &file, int *rc) {
    uint64_t *k = nullptr;
    size_t n = 0;
    *rc = afm_octomap_occupied_keys(file.data(), file.size(), "tree", 1000, &k, &n);
    std::vector<uint64_t> out(k, k + n);
    std::free(k);
    return out;
}

struct Files {
    std::string bt, ot;
};

Files files_of(const octomap::OcTree &t) {
    std::stringstream bt, ot;
    t.writeBinaryConst(bt);
    t.write(ot);
    return {bt.str(), ot.str()};
}

} // namespace

TEST(OctomapApi, KeysAndTheirCloudAreWhatTheReaderReads) {
    octomap::OcTree tree(0.1);
    const std::set<uint64_t> want = fill(tree);
    const Files f = files_of(tree);
    for (const std::string &file : {f.bt, f.ot}) {
        int rc = 0;
        const std::vector<uint64_t> keys = keys_of(file, &rc);
        ASSERT_EQ(rc, AFM_OK) << afm_error_detail();
        EXPECT_EQ(keys, std::vector<uint64_t>(want.begin(), want.end())); // ascending, each once
        afm_cloud_t *read = nullptr;
        ASSERT_EQ(afm_cloud_load_buffer(file.data(), file.size(), "tree", AFM_FORMAT_AUTO, nullptr, &read), AFM_OK);
        afm_cloud_t *made = afm_cloud_from_octomap_keys(keys.data(), keys.size(), 0.1);
        ASSERT_NE(made, nullptr) << afm_error_detail();
        ASSERT_EQ(afm_cloud_size(made), afm_cloud_size(read));
        EXPECT_EQ(std::memcmp(afm_cloud_points(made), afm_cloud_points(read), 3 * sizeof(float) * keys.size()), 0)
            << "the cloud of the keys is not, bit for bit and in order, the cloud read from the file";
        afm_cloud_destroy(made);
        afm_cloud_destroy(read);
    }
    uint64_t *k = nullptr;
    size_t n = 0;
    EXPECT_EQ(afm_octomap_occupied_keys(f.bt.data(), f.bt.size(), "tree", want.size() - 1, &k, &n), AFM_ERANGE);
    EXPECT_EQ(k, nullptr);
}

TEST(OctomapApi, CheckSaysWhichBytesOctoMapMayRead) {
    octomap::OcTree tree(0.1);
    fill(tree);
    const Files f = files_of(tree);
    for (const bool binary : {true, false}) {
        const std::string &file = binary ? f.bt : f.ot;
        afm_octomap_info_t info;
        ASSERT_EQ(afm_octomap_check(file.data(), file.size(), "tree", &info), AFM_OK) << afm_error_detail();
        EXPECT_EQ(info.binary, binary ? 1 : 0);
        EXPECT_STREQ(info.type, "OcTree");
        EXPECT_EQ(info.nodes, tree.size());
        EXPECT_EQ(info.resolution, 0.1);
        EXPECT_EQ(info.data_offset + info.data_size, file.size());
        octomap::OcTree back(info.resolution);
        std::istringstream in(file.substr(info.data_offset, info.data_size));
        if (binary)
            back.readBinaryData(in);
        else
            back.readData(in);
        ASSERT_TRUE(in);
        EXPECT_EQ(back.size(), tree.size());
        std::stringstream a, b;
        tree.writeBinaryConst(a);
        back.writeBinaryConst(b);
        EXPECT_EQ(a.str(), b.str());
        // Every cut of the file is refused, and *info stays untouched.
        for (size_t len = 0; len < file.size(); ++len) {
            afm_octomap_info_t keep = info;
            ASSERT_EQ(afm_octomap_check(file.data(), len, "cut", &keep), AFM_EFORMAT) << len;
            ASSERT_EQ(keep.nodes, info.nodes);
        }
    }
    const std::string unknown = "# Octomap OcTree file\nid SemanticOcTree\nsize 1\nres 0.1\ndata\nxxxxx";
    afm_octomap_info_t info;
    EXPECT_EQ(afm_octomap_check(unknown.data(), unknown.size(), "sem.ot", &info), AFM_EUNSUPPORTED);
    // A tree without nodes checks, and has no occupied voxel.
    const std::string empty = "# Octomap OcTree binary file\nid OcTree\nsize 0\nres 0.05\ndata\n";
    ASSERT_EQ(afm_octomap_check(empty.data(), empty.size(), "empty.bt", &info), AFM_OK) << afm_error_detail();
    EXPECT_EQ(info.nodes, 0u);
    EXPECT_EQ(info.data_size, 0u);
    int rc = 0;
    EXPECT_TRUE(keys_of(empty, &rc).empty());
    EXPECT_EQ(rc, AFM_EEMPTY);
}

TEST(OctomapApi, BadArguments) {
    afm_octomap_info_t info;
    EXPECT_EQ(afm_octomap_check(nullptr, 0, nullptr, &info), AFM_EINVAL);
    size_t n = 0;
    EXPECT_EQ(afm_octomap_occupied_keys("x", 1, nullptr, 10, nullptr, &n), AFM_EINVAL);
    const uint64_t keys[2] = {afm_octomap_key(1, 2, 3), uint64_t(1) << 48};
    EXPECT_EQ(afm_cloud_from_octomap_keys(keys, 0, 0.1), nullptr);
    EXPECT_EQ(afm_cloud_from_octomap_keys(keys, 1, 0.0), nullptr);
    EXPECT_EQ(afm_cloud_from_octomap_keys(keys, 1, NAN), nullptr);
    EXPECT_EQ(afm_cloud_from_octomap_keys(keys, 2, 0.1), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("key 1"), std::string::npos) << afm_error_detail();
    afm_cloud_t *c = afm_cloud_from_octomap_keys(keys, 1, 0.1);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(afm_cloud_size(c), 1u);
    afm_cloud_destroy(c);
}
