// insert_scan against its definitions: without hysteresis or margin, the
// tree OctoMap's own insertPointCloud (discretized, lazy) makes, byte for
// byte, on any number of threads and through pruned leaves; with them,
// every voxel's log-odds equal a per-voxel replay of the rules on OctoMap's
// own free and occupied sets. And what the surface margin is for, on
// afm-synth's office.
#include "octree_insert.h"
#include "synth_scans.h"

#include "afm/octomap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <tuple>
#include <vector>

namespace {

struct RandomScan {
    std::vector<float> xyz;
    double origin[3];
};

// Points on the walls, floor and a box of a 4 m x 3 m x 2.5 m room, seen
// from a random origin inside it, some far beyond max_range.
RandomScan random_scan(std::mt19937 &rng, int points) {
    std::uniform_real_distribution<float> u(0.f, 1.f);
    RandomScan s;
    s.origin[0] = 0.5 + 3.0 * u(rng), s.origin[1] = 0.5 + 2.0 * u(rng), s.origin[2] = 0.3 + 1.5 * u(rng);
    for (int i = 0; i < points; ++i) {
        float p[3];
        switch (rng() % 5) {
        case 0: p[0] = 4.f * u(rng), p[1] = 3.f * u(rng), p[2] = 0.f; break;             // floor
        case 1: p[0] = 0.f, p[1] = 3.f * u(rng), p[2] = 2.5f * u(rng); break;            // wall
        case 2: p[0] = 4.f * u(rng), p[1] = 3.f, p[2] = 2.5f * u(rng); break;            // wall
        case 3: p[0] = 1.f + u(rng), p[1] = 1.f + 0.5f * u(rng), p[2] = 0.7f; break;     // table top
        default: p[0] = 12.f * u(rng) - 4.f, p[1] = -6.f, p[2] = 3.f * u(rng); break;    // far away
        }
        for (int a = 0; a < 3; ++a)
            s.xyz.push_back(p[a] + 0.01f * (u(rng) - 0.5f));
    }
    return s;
}

std::string serialise(const octomap::OcTree &t) {
    std::ostringstream out;
    t.write(out);
    return out.str();
}

octomap::Pointcloud cloud_of(const RandomScan &s) {
    octomap::Pointcloud pc;
    for (size_t i = 0; i < s.xyz.size(); i += 3)
        pc.push_back(s.xyz[i], s.xyz[i + 1], s.xyz[i + 2]);
    return pc;
}

octomap::point3d origin_of(const RandomScan &s) {
    return octomap::point3d(static_cast<float>(s.origin[0]), static_cast<float>(s.origin[1]),
                            static_cast<float>(s.origin[2]));
}

// Follows the occupied set through a scan's reported changes and checks it
// against the tree's own.
void track(std::set<uint64_t> &occupied, const afmd::InsertStats &st, const octomap::OcTree &tree) {
    for (const auto &k : st.now_occupied)
        ASSERT_TRUE(occupied.insert(afm_octomap_key(k[0], k[1], k[2])).second) << "reported occupied twice";
    for (const auto &k : st.now_free)
        ASSERT_EQ(occupied.erase(afm_octomap_key(k[0], k[1], k[2])), 1u) << "reported free but was not occupied";
    // The tree's own occupied voxels, as afm reads them from its file.
    const std::string file = serialise(tree);
    uint64_t *keys = nullptr;
    size_t n = 0;
    ASSERT_EQ(afm_octomap_occupied_keys(file.data(), file.size(), "tree", 1u << 30, &keys, &n), AFM_OK)
        << afm_error_detail();
    const std::vector<uint64_t> got(keys, keys + n);
    std::free(keys);
    ASSERT_EQ(std::vector<uint64_t>(occupied.begin(), occupied.end()), got);
}

TEST(OctreeInsert, EqualsOctoMapsInsertPointCloudOnAnyNumberOfThreads) {
    for (int threads : {1, 2, 3}) {
        std::mt19937 rng(7);
        octomap::OcTree ours(0.05), theirs(0.05);
        std::set<uint64_t> occupied;
        for (int scan = 0; scan < 6; ++scan) {
            const RandomScan s = random_scan(rng, 3000);
            const double range = scan % 2 ? 3.0 : -1.0; // some rays cut at 3 m, their ends not marked
            afmd::InsertParams p;
            p.max_range = range;
            p.threads = threads;
            afmd::InsertStats st;
            afmd::insert_scan(ours, s.xyz, s.origin, p, &st);
            theirs.insertPointCloud(cloud_of(s), origin_of(s), range, true, true);
            ours.updateInnerOccupancy();
            theirs.updateInnerOccupancy();
            ASSERT_EQ(serialise(ours), serialise(theirs)) << "scan " << scan << ", " << threads << " threads";
            track(occupied, st, ours);
            EXPECT_GT(st.free, 0u);
            EXPECT_GT(st.occupied, 0u);
            if (scan == 2) { // the next updates go through pruned leaves, which OctoMap expands
                ours.prune();
                theirs.prune();
            }
        }
    }
}

// One voxel's log-odds under the rule of octree_insert.h.
float replay(float prev, bool known, float delta, float h, const octomap::OcTree &t) {
    float v = std::min(std::max(prev + delta, t.getClampingThresMinLog()), t.getClampingThresMaxLog());
    const float thres = t.getOccupancyThresLog();
    if (known && (prev >= thres) != (v >= thres)) {
        if (v >= thres)
            v = std::min(v + h, t.getClampingThresMaxLog());
        else
            v = std::max(v - h, t.getClampingThresMinLog());
    }
    return v;
}

// Replays insert_scan's rules voxel by voxel on OctoMap's own free and
// occupied sets (computeDiscreteUpdate) over ten random scans, the fourth
// with points 150 m off (a box too big for a bitmap: the hash-set path),
// and checks every voxel's log-odds, the flips and the reported changes.
void expect_replay_of_the_rules(float h, int margin, float scale) {
    std::mt19937 rng(11);
    octomap::OcTree tree(0.05), sets(0.05); // sets: only asked for OctoMap's free/occupied sets
    std::map<std::tuple<int, int, int>, float> oracle;
    size_t flips = 0, expected_flips = 0, in_margin = 0;
    std::set<uint64_t> occupied;
    for (int scan = 0; scan < 10; ++scan) {
        RandomScan s = random_scan(rng, 2000);
        if (scan == 3)
            s.xyz.insert(s.xyz.end(), {150.f, 160.f, 5.f, -140.f, 150.f, 2.f, 3.f, -150.f, 1.f});
        octomap::KeySet free_cells, occupied_cells;
        sets.computeDiscreteUpdate(cloud_of(s), origin_of(s), free_cells, occupied_cells, 3.5);
        // The margin: every voxel within Chebyshev distance `margin` of a hit.
        std::set<std::tuple<int, int, int>> near;
        for (const auto &k : occupied_cells)
            for (int dx = -margin; dx <= margin; ++dx)
                for (int dy = -margin; dy <= margin; ++dy)
                    for (int dz = -margin; dz <= margin; ++dz)
                        near.insert(std::make_tuple(k[0] + dx, k[1] + dy, k[2] + dz));
        auto apply = [&](const octomap::OcTreeKey &k, float delta) {
            const auto key = std::make_tuple(k[0], k[1], k[2]);
            auto it = oracle.find(key);
            const bool known = it != oracle.end();
            const float prev = known ? it->second : 0.f;
            const float v = replay(prev, known, delta, h, tree);
            expected_flips += known && (prev >= 0) != (v >= 0);
            oracle[key] = v;
        };
        size_t scan_margin = 0;
        for (const auto &k : free_cells) {
            if (near.count(std::make_tuple(k[0], k[1], k[2]))) {
                ++scan_margin;
                if (scale > 0)
                    apply(k, tree.getProbMissLog() * scale);
            } else {
                apply(k, tree.getProbMissLog());
            }
        }
        for (const auto &k : occupied_cells)
            apply(k, tree.getProbHitLog());
        afmd::InsertParams p;
        p.max_range = 3.5;
        p.hysteresis = h;
        p.surface_margin = margin;
        p.margin_miss_scale = scale;
        p.threads = 2;
        afmd::InsertStats st;
        afmd::insert_scan(tree, s.xyz, s.origin, p, &st);
        flips += st.flips;
        EXPECT_EQ(st.margin, scan_margin) << "scan " << scan;
        EXPECT_EQ(st.free, free_cells.size() - (scale > 0 ? 0 : scan_margin)) << "scan " << scan;
        in_margin += st.margin;
        track(occupied, st, tree);
        if (scan == 4)
            tree.prune(); // changes reported through pruned leaves too
    }
    tree.expand(); // one leaf per voxel, for the count below
    size_t leaves = 0;
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
        ++leaves;
    ASSERT_EQ(leaves, oracle.size());
    for (const auto &kv : oracle) {
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(std::get<0>(kv.first)),
                                   static_cast<octomap::key_type>(std::get<1>(kv.first)),
                                   static_cast<octomap::key_type>(std::get<2>(kv.first)));
        const octomap::OcTreeNode *n = tree.search(k);
        ASSERT_NE(n, nullptr);
        ASSERT_EQ(n->getLogOdds(), kv.second);
    }
    EXPECT_EQ(flips, expected_flips);
    EXPECT_GT(flips, 0u); // the scans do cross the threshold: the rule was exercised
    if (margin > 0) {
        EXPECT_GT(in_margin, 1000u); // and rays do cross the margin
    }
}

TEST(OctreeInsert, HysteresisEqualsAPerVoxelReplayOfTheRule) { expect_replay_of_the_rules(1.0f, 0, 0.f); }

TEST(OctreeInsert, SurfaceMarginEqualsAPerVoxelReplayOfTheRule) {
    for (const auto &[margin, scale] : {std::pair<int, float>{1, 0.f}, {1, 0.5f}, {2, 0.25f}}) {
        SCOPED_TRACE("margin " + std::to_string(margin) + ", scale " + std::to_string(scale));
        expect_replay_of_the_rules(1.0f, margin, scale);
    }
}

// A robot that stands at one stop of afm-synth's office and looks, once the
// walk mapped the room: under OctoMap's sensor model its rays erase
// thousands of the surfaces they graze (voxels the walk's other views hit,
// this view's scan does not); with a voxel of margin, a few.
TEST(OctreeInsert, SurfaceMarginStopsARobotThatStandsStillErasingWhatItSees) {
    afm_synth_params_t sp;
    afm_synth_params_default(&sp);
    sp.seed = 7;
    const std::vector<afmd::Scan> walk = afmd::synth_scans(sp);
    ASSERT_GT(walk.size(), 10u);
    size_t erased[2] = {0, 0};
    for (int margin : {0, 1}) {
        octomap::OcTree tree(0.05);
        afmd::InsertParams p;
        p.hysteresis = 2;
        p.surface_margin = margin;
        p.threads = 2;
        for (const afmd::Scan &s : walk) {
            p.max_range = s.max_range;
            afmd::insert_scan(tree, s.xyz, s.origin, p);
        }
        const afmd::Scan &stop = walk[walk.size() / 2];
        p.max_range = stop.max_range;
        for (int i = 0; i < 10; ++i) {
            afmd::InsertStats st;
            afmd::insert_scan(tree, stop.xyz, stop.origin, p, &st);
            erased[margin] += st.now_free.size();
        }
    }
    // Measured: 3 915 and 174 (experiments/afmd_guard_dynamic.cpp).
    EXPECT_GT(erased[0], 2000u);
    EXPECT_LT(erased[1] * 10, erased[0]);
}

TEST(OctreeInsert, HysteresisStopsAVoxelAtTheThresholdFromFlickering) {
    // One voxel hit once in every four scans and crossed by a ray in the
    // other three: log-odds 0.85, 0.44, 0.04, -0.37, 0.48, 0.07, -0.33,
    // -0.74, 0.11, -0.29 ... flip five times in twelve scans under OctoMap's
    // rule alone; pushed 1 past the threshold when it first goes free, the
    // voxel stays free.
    const double origin[3] = {0.025, 0.025, 0.025};
    const std::vector<float> hit = {1.025f, 0.025f, 0.025f}, beyond = {2.025f, 0.025f, 0.025f};
    for (float h : {0.f, 1.f}) {
        octomap::OcTree tree(0.05);
        afmd::InsertParams p;
        p.hysteresis = h;
        size_t flips = 0;
        for (int i = 0; i < 12; ++i) {
            afmd::InsertStats st;
            afmd::insert_scan(tree, i % 4 == 0 ? hit : beyond, origin, p, &st);
            flips += st.flips;
        }
        if (h == 0)
            EXPECT_EQ(flips, 5u);
        else
            EXPECT_EQ(flips, 1u);
    }
}

// fuzz_afmd_scan's finding: a max_range of 1.9e-37 m cuts a ray to a length
// whose square underflows in float, and OctoMap's ray stepping then ran past
// its KeyRay. Such a ray frees nothing and its end is not hit.
TEST(OctreeInsert, ARayCutShorterThanAMicrometreFreesNothing) {
    for (int threads : {1, 2}) {
        octomap::OcTree tree(0.05);
        const double o[3] = {-8.5e-43, 0, 0};
        const std::vector<float> pts = {0.01f, 0.01f, 0.01f, -0.02f, 0.01f, 0.0f};
        afmd::InsertParams p;
        p.max_range = 1.88e-37;
        p.threads = threads;
        afmd::InsertStats st;
        afmd::insert_scan(tree, pts, o, p, &st);
        EXPECT_EQ(tree.size(), 0u);
        EXPECT_EQ(st.free + st.occupied, 0u);
        // Just above the cut-off the ray is OctoMap's again.
        p.max_range = 1e-5;
        afmd::InsertStats again;
        afmd::insert_scan(tree, pts, o, p, &again);
        EXPECT_GT(again.free, 0u);
        EXPECT_EQ(again.occupied, 0u);
    }
}

TEST(OctreeInsert, RefusesAnOriginOutsideTheOctoMapAndLeavesTheTreeAlone) {
    octomap::OcTree tree(0.05);
    const double far[3] = {1e5, 0, 0};
    const std::vector<float> pts = {1, 1, 1};
    EXPECT_THROW(afmd::insert_scan(tree, pts, far, afmd::InsertParams()), std::runtime_error);
    EXPECT_EQ(tree.size(), 0u);
    afmd::InsertParams bad;
    bad.hysteresis = -1;
    const double o[3] = {0, 0, 0};
    EXPECT_THROW(afmd::insert_scan(tree, pts, o, bad), std::invalid_argument);
    bad.hysteresis = NAN;
    EXPECT_THROW(afmd::insert_scan(tree, pts, o, bad), std::invalid_argument);
    bad = afmd::InsertParams();
    bad.surface_margin = -1;
    EXPECT_THROW(afmd::insert_scan(tree, pts, o, bad), std::invalid_argument);
    bad.surface_margin = 9;
    EXPECT_THROW(afmd::insert_scan(tree, pts, o, bad), std::invalid_argument);
    bad.surface_margin = 1;
    bad.margin_miss_scale = NAN;
    EXPECT_THROW(afmd::insert_scan(tree, pts, o, bad), std::invalid_argument);
    bad.margin_miss_scale = 1.5f;
    EXPECT_THROW(afmd::insert_scan(tree, pts, o, bad), std::invalid_argument);
    EXPECT_EQ(tree.size(), 0u);
}

} // namespace
