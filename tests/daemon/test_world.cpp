// afmd's World against its own definition: after any sequence of scans
// the map it keeps up to date in place (rescored round changed columns,
// left alone when no occupied voxel appeared or went) equals, bit for bit,
// the map a fresh World infers from a snapshot of the same OctoMap.
#include "synth_scans.h"
#include "world.h"

#include "afm/afm.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <cstring>
#include <string>
#include <vector>

namespace {

const char kModel[] = "data/models/default.afm";

struct ModelDeleter {
    void operator()(afm_model_t *m) const { afm_model_destroy(m); }
};

afm_model_t *model() {
    static std::unique_ptr<afm_model_t, ModelDeleter> m = [] {
        afm_model_t *mm = nullptr;
        EXPECT_EQ(afm_model_load(kModel, &mm), AFM_OK) << afm_error_detail();
        return std::unique_ptr<afm_model_t, ModelDeleter>(mm);
    }();
    return m.get();
}

// The first four stop scans of a small synthetic office.
std::vector<afmd::Scan> scans() {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.kind = AFM_ROOM_OFFICE;
    p.seed = 5;
    p.room_min = p.room_max = 4.0;
    p.voxel = 0.05;
    return afmd::synth_scans(p, 4, 4.5);
}

void expect_same_map(const afm_map_t *a, const afm_map_t *b, const std::string &when) {
    ASSERT_EQ(afm_map_count(a), afm_map_count(b)) << when;
    for (size_t k = 0; k < afm_map_count(a); ++k) {
        int da[3], db[3];
        const float *va = afm_map_volume(a, k, da), *vb = afm_map_volume(b, k, db);
        ASSERT_EQ(std::memcmp(da, db, sizeof da), 0) << when;
        EXPECT_EQ(std::memcmp(va, vb, sizeof(float) * size_t(da[0]) * da[1] * da[2]), 0)
            << when << ": volume of " << afm_map_name(a, k);
        const afm_map_skeleton_t *sa, *sb;
        size_t na, nb;
        afm_map_skeletons(a, k, &sa, &na);
        afm_map_skeletons(b, k, &sb, &nb);
        ASSERT_EQ(na, nb) << when;
        if (na > 0) { // memcmp must not see NULL, even for 0 bytes
            EXPECT_EQ(std::memcmp(sa, sb, na * sizeof *sa), 0) << when;
        }
    }
}

// A fresh World from a snapshot of w's OctoMap: everything inferred anew.
void expect_same_as_fresh(afmd::World &w, const std::string &when) {
    char dir[] = "/tmp/afm-world-XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    const std::string path = std::string(dir) + "/map.ot";
    w.save(path);
    afmd::World fresh(model(), afmd::WorldParams());
    ASSERT_TRUE(fresh.load(path));
    std::remove(path.c_str());
    rmdir(dir);
    ASSERT_TRUE(w.has_map() && fresh.has_map()) << when;
    expect_same_map(w.map(), fresh.map(), when);
}

TEST(World, MapKeptInPlaceEqualsAFreshInference) {
    const std::vector<afmd::Scan> walk = scans();
    ASSERT_GE(walk.size(), 3u);
    afmd::World w(model(), afmd::WorldParams());
    int in_place = 0;
    for (size_t i = 0; i < walk.size(); ++i) {
        const afmd::Update u = w.integrate(walk[i]);
        in_place += u.changed && !u.full;
        expect_same_as_fresh(w, "after scan " + std::to_string(i));
    }
    // The walk again: the room is known, the map is updated in place.
    for (size_t i = 0; i < walk.size(); ++i) {
        const afmd::Update u = w.integrate(walk[i]);
        in_place += u.changed && !u.full;
    }
    expect_same_as_fresh(w, "after the walk twice");
    EXPECT_GT(in_place, 0) << "some scan should have updated the map in place";
}

// One view seen again and again settles: no occupied voxel appears or goes,
// and the scene and map are left alone (no scene built, the map untouched)
// — yet they are still the OctoMap's.
TEST(World, ASettledViewChangesNothingAndTheMapStillHolds) {
    const std::vector<afmd::Scan> walk = scans();
    ASSERT_GE(walk.size(), 2u);
    afmd::World w(model(), afmd::WorldParams());
    for (const afmd::Scan &s : walk)
        w.integrate(s);
    int unchanged = 0;
    for (int i = 0; i < 12; ++i) {
        const afmd::Update u = w.integrate(walk[1]);
        if (!u.changed) {
            ++unchanged;
            EXPECT_EQ(u.ms_map, 0.0) << "the map should not be touched when nothing changed";
        }
    }
    EXPECT_GT(unchanged, 0) << "the same view, twelve times, should settle";
    expect_same_as_fresh(w, "after the settled view");
    // A new view still changes the map.
    const afmd::Update u = w.integrate(walk[0]);
    (void)u;
    expect_same_as_fresh(w, "after a view again");
}

// OctoMap's invariant for inner nodes: each holds the largest log-odds of
// its children. Returns the number of inner nodes that break it.
size_t stale_inner_nodes(const octomap::OcTree &t, const octomap::OcTreeNode *n) {
    if (!t.nodeHasChildren(n))
        return 0;
    size_t bad = 0;
    float most = -1e30f;
    for (unsigned i = 0; i < 8; ++i)
        if (t.nodeChildExists(n, i)) {
            const octomap::OcTreeNode *c = t.getNodeChild(n, i);
            most = std::max(most, c->getLogOdds());
            bad += stale_inner_nodes(t, c);
        }
    return bad + (n->getLogOdds() != most);
}

// Scans update the OctoMap's leaves only; what reads the tree (its
// snapshot, octree()) sees every inner node brought up to date.
TEST(World, SnapshotsAndReadersSeeInnerNodesUpToDate) {
    const std::vector<afmd::Scan> walk = scans();
    afmd::World w(model(), afmd::WorldParams());
    for (const afmd::Scan &s : walk)
        w.integrate(s);
    char dir[] = "/tmp/afm-world-XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    const std::string path = std::string(dir) + "/map.ot";
    w.save(path);
    std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(path));
    std::remove(path.c_str());
    rmdir(dir);
    const auto *tree = dynamic_cast<const octomap::OcTree *>(read.get());
    ASSERT_NE(tree, nullptr);
    ASSERT_NE(tree->getRoot(), nullptr);
    EXPECT_EQ(stale_inner_nodes(*tree, tree->getRoot()), 0u);
    w.integrate(walk[0]);
    const octomap::OcTree &live = w.octree();
    EXPECT_EQ(stale_inner_nodes(live, live.getRoot()), 0u);
}

} // namespace
