// libFuzzer harness for afmd's scan receive path (issue #6, #21): arbitrary
// bytes through what afmd does with a buffer received on AFM_SCAN up to the
// OctoMap — afm_lcm_check, the generated C++ (and C) decoder,
// afmd::scan_from_message (daemon/convert.h) and afmd::insert_scan
// (daemon/octree_insert.h) with afmd's sensor model (hysteresis 2, surface
// margin 1, no miss in the margin). What a scan does to the scene, the map
// and the view afmd publishes is fuzz_afmd_world.cpp's: that harness runs
// the whole World and is a hundred times slower, so this one, which covers
// the parser and the insertion, stays fast enough to explore them (issue
// #21: >= 5 000 inputs a second).
//
// An input is up to kScans records (fuzz_afmd_common.h), each one scan_t
// buffer, inserted in order into one fresh OctoMap, so that later scans
// meet voxels earlier ones made known; every input reproduces alone. Scans
// over kMaxPoints points are refused as afmd refuses those over
// --max-scan-points, and points beyond kMaxRange of the sensor are bad
// points, as beyond afmd's --max-range.
//
// Invariants, beyond no crash, leak or UB: a buffer afm_lcm_check passes
// decodes (C++ and C) and re-encodes to itself; an accepted scan holds only
// finite points within range, and its points and bad points add up to
// npoints; an OctoMap voxel is occupied only where a point of some scan
// fell; and the changes insert_scan reports are exact: the occupied set
// before the scan, plus now_occupied, minus now_free, is the set after it.
//
//   AFM_FUZZ_WRITE_SEEDS=tests/fuzz/seeds/afmd_scan build/fuzz/fuzz_afmd_scan
// writes the seeds (afmd_fuzz::write_scan_seeds, at most kSeedPoints points
// within kMaxRange) and exits; AFM_FUZZ_VERBOSE=1 prints what became of
// each record.
#include "fuzz_afmd_common.h"

#include "convert.h"
#include "octree_insert.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

namespace {

using afmd_fuzz::die;

const char *const kFrame = "map";
constexpr size_t kScans = 4;
constexpr int64_t kMaxPoints = 32;    // per scan: insertion costs a ray a point
constexpr double kMaxRange = 0.3;     // metres: a ray crosses at most 6 voxels
constexpr size_t kSeedPoints = 24;
constexpr double kResolution = 0.05;   // afmd's OctoMap voxel

bool g_verbose = false;

// A finest voxel, packed (the occupied sets are sorted vectors of these:
// std::set's comparisons were a fifth of this harness's time).
using Key = uint64_t;

Key key_of(const octomap::OcTreeKey &k) { return (uint64_t(k[0]) << 32) | (uint64_t(k[1]) << 16) | k[2]; }

void sort_unique(std::vector<Key> &v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
}

// The finest voxels of every occupied leaf (a pruned leaf stands for all
// of them), sorted; dies if a leaf stands for more voxels than `most`.
std::vector<Key> occupied_voxels(const octomap::OcTree &tree, size_t most) {
    std::vector<Key> out;
    const unsigned depth = tree.getTreeDepth();
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
        if (!tree.isNodeOccupied(*it))
            continue;
        const unsigned side = 1u << (depth - it.getDepth());
        if (static_cast<uint64_t>(side) * side * side > most)
            die("an occupied OctoMap block holds more voxels than the scans had points");
        const octomap::OcTreeKey k0 = it.getIndexKey();
        for (unsigned dx = 0; dx < side; ++dx)
            for (unsigned dy = 0; dy < side; ++dy)
                for (unsigned dz = 0; dz < side; ++dz)
                    out.push_back(key_of(octomap::OcTreeKey(k0[0] + dx, k0[1] + dy, k0[2] + dz)));
    }
    sort_unique(out);
    return out;
}

// hit: the voxels of every point inserted so far; occupied: the occupied
// voxels before this scan (both sorted), brought up to date.
void insert(octomap::OcTree &tree, const afmd::Scan &scan, std::vector<Key> &hit, std::vector<Key> &occupied) {
    for (size_t i = 0; i + 2 < scan.xyz.size(); i += 3) {
        octomap::OcTreeKey k;
        if (tree.coordToKeyChecked(octomap::point3d(scan.xyz[i], scan.xyz[i + 1], scan.xyz[i + 2]), k))
            hit.push_back(key_of(k));
    }
    sort_unique(hit);
    afmd::InsertParams ip; // afmd's defaults (afmd --help)
    ip.max_range = scan.max_range;
    ip.hysteresis = 2.0f;
    ip.surface_margin = 1;
    ip.margin_miss_scale = 0.0f;
    afmd::InsertStats st;
    afmd::insert_scan(tree, scan.xyz, scan.origin, ip, &st);
    const std::vector<Key> after = occupied_voxels(tree, hit.size());
    if (!std::includes(hit.begin(), hit.end(), after.begin(), after.end()))
        die("an OctoMap voxel is occupied where no point of any scan fell");
    std::vector<Key> gained, lost, expect;
    for (const octomap::OcTreeKey &k : st.now_occupied)
        gained.push_back(key_of(k));
    for (const octomap::OcTreeKey &k : st.now_free)
        lost.push_back(key_of(k));
    sort_unique(gained);
    sort_unique(lost);
    std::vector<Key> both;
    std::set_union(occupied.begin(), occupied.end(), gained.begin(), gained.end(), std::back_inserter(both));
    std::set_difference(both.begin(), both.end(), lost.begin(), lost.end(), std::back_inserter(expect));
    if (expect != after)
        die("insert_scan's now_occupied and now_free do not turn the occupied set before into the one after",
            std::to_string(expect.size()) + " expected, " + std::to_string(after.size()) + " occupied");
    if (g_verbose)
        std::fprintf(stderr, "  inserted: %zu end voxels, %zu free, %zu occupied, %zu flips\n", st.end_voxels, st.free,
                     st.occupied, st.flips);
    occupied = after;
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    g_verbose = std::getenv("AFM_FUZZ_VERBOSE") != nullptr;
    if (const char *dir = std::getenv("AFM_FUZZ_WRITE_SEEDS")) {
        afmd_fuzz::write_scan_seeds(dir, kSeedPoints, kMaxRange, "fuzz_afmd_scan");
        std::exit(0);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    // One tree, emptied after every input: OcTree's constructor zero-fills
    // 1.2 MB of ray buffers, which was half of this harness's time. Emptied
    // before the input returns, so that what it allocated is freed within it:
    // libFuzzer runs an input whose mallocs outnumber its frees once more
    // under LeakSanitizer, which took 13 % of the time.
    static octomap::OcTree tree(kResolution);
    struct Empty {
        octomap::OcTree &t;
        ~Empty() { t.clear(); }
    } empty{tree};
    std::vector<Key> hit, occupied;
    afmd::ScanLimits lim;
    lim.frame = kFrame;
    lim.max_points = kMaxPoints;
    lim.max_range = kMaxRange;
    for (const afmd_fuzz::Record &rec : afmd_fuzz::split(data, size, kScans)) {
        afmd::Scan scan;
        if (!afmd_fuzz::receive_scan(rec, lim, scan, g_verbose))
            continue;
        insert(tree, scan, hit, occupied);
    }
    return 0;
}
