// libFuzzer harness for afmd's World (issue #6, #21): arbitrary bytes
// through all that afmd does with a buffer received on AFM_SCAN —
// afm_lcm_check, the generated C++ decoder, afmd::scan_from_message
// (daemon/convert.h), and, when the scan passes, afmd::World::integrate
// (daemon/world.h), with afmd's check of the scan's own floor
// (daemon/floor_check.h) before it, followed by what afmd publishes after a change: every
// affordance's grid, the skeleton map and a new View (daemon/view.h).
// fuzz_afmd_scan.cpp fuzzes the same receive path up to the OctoMap alone,
// a hundred times faster; this one is slow because every input builds a
// scene, its distance transform and a map.
//
// An input is up to kScans records (fuzz_afmd_common.h), each one scan_t
// buffer, integrated in order into one fresh World: the second scan onwards
// takes the update-in-place path (afm_scene_changed_columns, afm_map_update_columns) and every
// input reproduces alone. To keep a scan to about 10 ms (under the
// sanitizers) the world is tiny, not afmd's: scans over kMaxPoints points are refused as afmd
// refuses those over --max-scan-points, points farther than kMaxRange
// from the sensor are bad points (afmd's --max-range), bounds grown to
// kBoundsQuantum (afmd: 1 m), one thread, a scene of
// at most kMaxVoxels voxels (a bigger one is refused as afmd refuses one
// over max_voxels), and the model is data/models/default.afm (read
// relative to the repository root, where tests/fuzz/run runs this) on a
// coarser pose grid: kThetaSteps headings and one torso height instead of
// 63 and three, the same weights, features and code, 94 times fewer poses.
//
// Invariants, beyond no crash, leak or UB: a buffer afm_lcm_check passes
// decodes (C++ and C) and re-encodes to itself; an accepted scan holds only
// finite points, no more than the message had; integrate throws nothing
// but std::exception (afmd catches those and counts the scan rejected); an
// OctoMap voxel is occupied only where a point of the input fell; a
// changed map has a map, an update in place a rectangle and a rescored
// share in [0, 1]; and the grid and
// skeleton messages afmd would publish pass afm_lcm_check.
//
//   AFM_FUZZ_WRITE_SEEDS=tests/fuzz/seeds/afmd_world build/fuzz/fuzz_afmd_world
// writes the seeds (what a sensor close to the furniture of a synthetic
// office sees, encoded with the generated C++ type, at most kSeedPoints
// points; copy them to tests/fuzz/seeds/afmd_scan/ too) and exits;
// AFM_FUZZ_VERBOSE=1 prints what became of each record.
#include "fuzz_afmd_common.h"

#include "convert.h"
#include "floor_check.h"
#include "view.h"
#include "world.h"

#include "afm/afm.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>

namespace {

using afmd_fuzz::die;

const char *const kModel = "data/models/default.afm";
const char *const kFrame = "map";
constexpr size_t kScans = 4;
constexpr int64_t kMaxPoints = 256;
constexpr double kMaxRange = 0.6;          // metres
constexpr int kThetaSteps = 2;             // the model's pose grid: 2 headings, one torso height
constexpr double kBoundsQuantum = 0.5;     // metres (afmd's --bounds-quantum: 1)
constexpr uint64_t kMaxVoxels = 1000000;   // scene voxels (0.10 m): 1000 m³
constexpr uint64_t kMaxOccupied = 200000;  // OctoMap voxels the scene may take
constexpr double kRobotRadius = 0.3;
constexpr size_t kSeedPoints = 200;        // seeds stay small

const afm_model_t *g_model = nullptr;

afmd::WorldParams world_params() {
    afmd::WorldParams p;
    p.max_range = kMaxRange;
    p.max_points = kMaxOccupied;
    p.scene.max_voxels = kMaxVoxels;
    p.scene.nthreads = 1;
    p.scene.bounds_quantum = kBoundsQuantum;
    p.map.nthreads = 1;
    return p;
}

// The finest OctoMap voxels of the points of every scan integrated so far
// (those inside the OctoMap's range): a voxel only turns occupied when a
// point falls in it.
using KeySet = octomap::KeySet;

void add_keys(const octomap::OcTree &tree, const afmd::Scan &scan, KeySet &keys) {
    for (size_t i = 0; i + 2 < scan.xyz.size(); i += 3) {
        octomap::OcTreeKey k;
        if (tree.coordToKeyChecked(octomap::point3d(scan.xyz[i], scan.xyz[i + 1], scan.xyz[i + 2]), k))
            keys.insert(k);
    }
}

// Every occupied voxel of the OctoMap is the voxel of a point of a scan
// integrated into it (so no point lands anywhere else, e.g. wrapped around
// the OctoMap's key range). A pruned leaf stands for all its finest voxels.
void check_occupied(const octomap::OcTree &tree, const KeySet &keys) {
    const unsigned depth = tree.getTreeDepth();
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
        if (!tree.isNodeOccupied(*it))
            continue;
        const unsigned side = 1u << (depth - it.getDepth());
        if (static_cast<uint64_t>(side) * side * side > keys.size())
            die("an occupied OctoMap block holds more voxels than the scans had points");
        const octomap::OcTreeKey k0 = it.getIndexKey();
        for (unsigned dx = 0; dx < side; ++dx)
            for (unsigned dy = 0; dy < side; ++dy)
                for (unsigned dz = 0; dz < side; ++dz) {
                    const octomap::OcTreeKey k(k0[0] + dx, k0[1] + dy, k0[2] + dz);
                    if (!keys.count(k)) {
                        const octomap::point3d c = tree.keyToCoord(k);
                        char at[120];
                        std::snprintf(at, sizeof at, "(%.3f, %.3f, %.3f)", c.x(), c.y(), c.z());
                        die("an OctoMap voxel is occupied where no point of any scan fell", at);
                    }
                }
    }
}

// AFM_FUZZ_VERBOSE=1: what became of each record, on stderr.
bool g_verbose = false;

void integrate(afmd::World &world, const afmd::Scan &scan, KeySet &keys) {
    // Daemon::check_scan_floor: the scan's own floor against the map's.
    double map_floor = NAN;
    afm_scene_info_t info;
    if (world.scene() && afm_scene_info(world.scene(), &info) == AFM_OK)
        map_floor = info.floor_z;
    const afmd::FloorVerdict fv = afmd::check_floor(scan, map_floor, afmd::FloorCheckParams{});
    if (fv.disagrees && fv.why.empty())
        die("a scan's floor disagrees with no reason given");
    afmd::Update u;
    add_keys(world.octree(), scan, keys);
    try {
        u = world.integrate(scan);
    } catch (const std::exception &e) {
        if (g_verbose)
            std::fprintf(stderr, "  not integrated: %s\n", e.what());
        return; // afmd: "scan not integrated", counted rejected
    }
    check_occupied(world.octree(), keys);
    if (g_verbose)
        std::fprintf(stderr, "  integrated: %zu points, changed %d, full %d, map %d (%.1f + %.1f + %.1f ms)\n",
                     scan.xyz.size() / 3, u.changed, u.full, world.has_map(), u.ms_octree, u.ms_scene, u.ms_map);
    if (!u.changed)
        return;
    if (!world.has_map())
        die("integrate says the map changed, but there is no map");
    if (!u.full && !(u.region_min[0] <= u.region_max[0] && u.region_min[1] <= u.region_max[1]))
        die("an update in place with an empty rectangle");
    // 0 is a share too: voxels that changed where no pose reads them (above
    // every torso's reach) change the scene, not a score (crash-0d78db89).
    if (!u.full && !(u.rescored_fraction >= 0 && u.rescored_fraction <= 1))
        die("an update in place rescored a share of the map outside [0, 1]", std::to_string(u.rescored_fraction));
    // Daemon::publish_map.
    const afm_map_t *map = world.map();
    for (size_t a = 0; a < afm_map_count(map); ++a)
        afmd_fuzz::check_outgoing("afm.affordance_grid_t", afmd::grid_message(map, a, scan.utime, kFrame));
    afmd_fuzz::check_outgoing("afm.skeleton_map_t", afmd::skeleton_message(map, scan.utime, kFrame));
    try {
        afmd::make_view(map, world.scene(), kRobotRadius, scan.utime);
    } catch (const std::exception &) {
        // afmd: note_error, the old view stays
    }
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    g_verbose = std::getenv("AFM_FUZZ_VERBOSE") != nullptr;
    if (const char *dir = std::getenv("AFM_FUZZ_WRITE_SEEDS")) {
        afmd_fuzz::write_scan_seeds(dir, kSeedPoints, kMaxRange, "fuzz_afmd_world");
        std::exit(0);
    }
    g_model = afmd_fuzz::coarse_model(kModel, kThetaSteps, "fuzz_afmd_world");
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    std::unique_ptr<afmd::World> world;
    KeySet keys;
    afmd::ScanLimits lim;
    lim.frame = kFrame;
    lim.max_points = kMaxPoints;
    lim.max_range = kMaxRange;
    for (const afmd_fuzz::Record &rec : afmd_fuzz::split(data, size, kScans)) {
        afmd::Scan scan;
        if (!afmd_fuzz::receive_scan(rec, lim, scan, g_verbose))
            continue;
        if (!world)
            world = std::make_unique<afmd::World>(g_model, world_params());
        integrate(*world, scan, keys);
    }
    return 0;
}
