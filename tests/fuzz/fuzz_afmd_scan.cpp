// libFuzzer harness for afmd's scan handler (issue #6): arbitrary bytes
// through exactly what afmd does with a buffer received on AFM_SCAN —
// afm_lcm_check, the generated C++ decoder, afmd::scan_from_message
// (daemon/convert.h), and, when the scan passes, afmd::World::integrate
// (daemon/world.h) followed by what afmd publishes after a change: every
// affordance's grid, the skeleton map and a new View (daemon/view.h).
//
// An input is up to kScans records (fuzz_afmd_common.h), each one scan_t
// buffer, integrated in order into one fresh World: the second scan onwards
// takes the update-in-place path (afm_scene_changed_columns, afm_map_update_columns) and every
// input reproduces alone. To keep a scan to tens of milliseconds the world is
// small, not afmd's: scans over kMaxPoints points are refused as afmd
// refuses those over --max-scan-points, rays end at kMaxRange (a scan's
// max_range above it, or none, is cut to it), one thread, and a scene of
// at most kMaxVoxels voxels (a bigger one is refused as afmd refuses one
// over max_voxels), and the model is data/models/default.afm (read
// relative to the repository root, where tests/fuzz/run runs this) on a
// coarser pose grid: kThetaSteps headings and one torso height instead of
// 63 and three, the same weights, features and code, 47 times fewer poses.
//
// Invariants, beyond no crash, leak or UB: a buffer afm_lcm_check passes
// decodes (C++ and C) and re-encodes to itself; an accepted scan holds only
// finite points, no more than the message had; integrate throws nothing
// but std::exception (afmd catches those and counts the scan rejected); an
// OctoMap voxel is occupied only where a point of the input fell; a
// changed map has a map, an update in place a rectangle; and the grid and
// skeleton messages afmd would publish pass afm_lcm_check.
//
//   AFM_FUZZ_WRITE_SEEDS=tests/fuzz/seeds/afmd_scan build/fuzz/fuzz_afmd_scan
// writes the seeds (scans of a synthetic office encoded with the generated
// C++ type, thinned to kSeedPoints) and exits; AFM_FUZZ_VERBOSE=1 prints
// what became of each record.
#include "fuzz_afmd_common.h"

#include "convert.h"
#include "view.h"
#include "world.h"

#include "afm/afm.h"

#include <cmath>
#include <exception>
#include <memory>

namespace {

using afmd_fuzz::die;

const char *const kModel = "data/models/default.afm";
const char *const kFrame = "map";
constexpr size_t kScans = 4;
constexpr int64_t kMaxPoints = 2000;
constexpr double kMaxRange = 1.0;          // metres
constexpr int kThetaSteps = 4;             // the model's pose grid: 4 headings, one torso height
constexpr uint64_t kMaxVoxels = 1000000;   // scene voxels (0.10 m): 1000 m³
constexpr uint64_t kMaxOccupied = 200000;  // OctoMap voxels the scene may take
constexpr double kRobotRadius = 0.3;
constexpr size_t kSeedPoints = 800;        // seeds stay small

const afm_model_t *g_model = nullptr;

afmd::WorldParams world_params() {
    afmd::WorldParams p;
    p.max_range = kMaxRange;
    p.max_points = kMaxOccupied;
    p.scene.max_voxels = kMaxVoxels;
    p.scene.nthreads = 1;
    p.scene.bounds_quantum = 1.0; // afmd's --bounds-quantum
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
    if (!u.full && !(u.rescored_fraction > 0 && u.rescored_fraction <= 1))
        die("an update in place rescored a share of the map outside (0, 1]", std::to_string(u.rescored_fraction));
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

// ---- seeds -------------------------------------------------------------------

void write_seeds(const char *dir) {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.kind = AFM_ROOM_OFFICE;
    p.seed = 3;
    p.room_min = p.room_max = 3.0;
    p.keep_stop_scans = 1;
    p.voxel = 0.05;
    afm_synth_room_t *room = afm_synth_room_create(&p);
    if (!room) {
        std::fprintf(stderr, "fuzz_afmd_scan: synth: %s\n", afm_error_detail());
        std::exit(1);
    }
    size_t stops = 0;
    afm_synth_room_camera_path(room, &stops);
    std::vector<std::vector<uint8_t>> scans;
    afm::scan_t first{};
    for (size_t i = 0; i < stops && scans.size() < 3; ++i) {
        afm_cloud_t *c = nullptr;
        if (afm_synth_room_stop_scan(room, i, &c) != AFM_OK)
            continue;
        afm::scan_t m{};
        m.utime = static_cast<int64_t>(i + 1) * 1000000;
        m.frame = kFrame;
        double o[3];
        afm_cloud_sensor_origin(c, o);
        for (int k = 0; k < 3; ++k)
            m.sensor_position[k] = o[k];
        m.sensor_orientation[0] = 1;
        m.max_range = static_cast<float>(kMaxRange);
        const size_t n = afm_cloud_size(c);
        const float *xyz = afm_cloud_points(c);
        const size_t step = (n + kSeedPoints - 1) / kSeedPoints; // at most kSeedPoints
        for (size_t k = 0; k < n; k += step) {
            m.x.push_back(xyz[3 * k]);
            m.y.push_back(xyz[3 * k + 1]);
            m.z.push_back(xyz[3 * k + 2]);
        }
        m.npoints = static_cast<int32_t>(m.x.size());
        if (scans.size() == 1) { // one with normals
            m.nnormals = m.npoints;
            m.normal_x.assign(m.x.size(), 0.0f);
            m.normal_y.assign(m.x.size(), 0.0f);
            m.normal_z.assign(m.x.size(), 1.0f);
        }
        afm_cloud_destroy(c);
        if (scans.empty())
            first = m;
        scans.push_back(afmd_fuzz::encode(m));
    }
    afm_synth_room_destroy(room);
    if (scans.size() < 3) {
        std::fprintf(stderr, "fuzz_afmd_scan: the synthetic office gave %zu scans, not 3\n", scans.size());
        std::exit(1);
    }
    afmd_fuzz::write_seed(dir, "office_stop", scans[0]);
    std::vector<uint8_t> two;
    afmd_fuzz::append(two, scans[1]);
    afmd_fuzz::append(two, scans[2]);
    afmd_fuzz::write_seed(dir, "office_two_stops", two);
    // The first stop again, something moved: the map is updated in place.
    std::vector<uint8_t> again;
    afmd_fuzz::append(again, scans[0]);
    afm::scan_t moved = first;
    moved.utime += 1;
    for (size_t k = 0; k < moved.x.size(); k += 7)
        moved.z[k] += 0.1f;
    afmd_fuzz::append(again, afmd_fuzz::encode(moved));
    afmd_fuzz::write_seed(dir, "office_stop_moved", again);
    // A few points, some not finite, the rest near the sensor.
    afm::scan_t m{};
    m.utime = 1;
    m.frame = kFrame;
    m.sensor_position[2] = 1.0;
    m.sensor_orientation[0] = 1;
    m.max_range = -1;
    m.x = {0.5f, NAN, 1.0f, -0.5f, 1e6f, 0.2f};
    m.y = {0.0f, 0.0f, INFINITY, 0.5f, 0.0f, 0.3f};
    m.z = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.5f};
    m.npoints = 6;
    afmd_fuzz::write_seed(dir, "few_points", afmd_fuzz::encode(m));
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    g_verbose = std::getenv("AFM_FUZZ_VERBOSE") != nullptr;
    if (const char *dir = std::getenv("AFM_FUZZ_WRITE_SEEDS")) {
        write_seeds(dir);
        std::exit(0);
    }
    afm_model_t *m = nullptr;
    if (afm_model_load(kModel, &m) != AFM_OK) {
        std::fprintf(stderr, "fuzz_afmd_scan: %s (run from the repository root)\n", afm_error_detail());
        std::exit(1);
    }
    // The same affordances, weights and features on a coarser pose grid.
    afm_model_t *small = afm_model_create();
    for (size_t i = 0; small && i < afm_model_count(m); ++i) {
        afm_model_affordance_t a;
        if (afm_model_get(m, i, &a) != AFM_OK)
            break;
        a.theta_steps = kThetaSteps;
        a.z_levels = 0;
        if (afm_model_add(small, &a) != AFM_OK) {
            std::fprintf(stderr, "fuzz_afmd_scan: the small model: %s\n", afm_error_detail());
            std::exit(1);
        }
    }
    if (!small || afm_model_count(small) != afm_model_count(m)) {
        std::fprintf(stderr, "fuzz_afmd_scan: the small model: %s\n", afm_error_detail());
        std::exit(1);
    }
    afm_model_destroy(m);
    g_model = small;
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    std::unique_ptr<afmd::World> world;
    KeySet keys;
    afmd::ScanLimits lim;
    lim.frame = kFrame;
    lim.max_points = kMaxPoints;
    for (const afmd_fuzz::Record &rec : afmd_fuzz::split(data, size, kScans)) {
        afm::scan_t m;
        const bool received = afmd_fuzz::receive("afm.scan_t", rec.data, rec.size, m);
        if (g_verbose)
            std::fprintf(stderr, "record of %zu bytes: %s\n", rec.size, received ? "a scan_t" : "refused by afm_lcm_check");
        if (!received)
            continue;
        afmd::Scan scan;
        int64_t bad = -1;
        const std::string why = afmd::scan_from_message(m, lim, scan, &bad);
        if (!why.empty()) {
            if (g_verbose)
                std::fprintf(stderr, "  rejected: %s\n", why.c_str());
            continue; // afmd: "rejected a scan", counted
        }
        if (bad < 0 || scan.xyz.empty() || scan.xyz.size() % 3 != 0 ||
            scan.xyz.size() / 3 + static_cast<size_t>(bad) != static_cast<size_t>(m.npoints))
            die("an accepted scan's points and bad points do not add up to npoints");
        for (float v : scan.xyz)
            if (!std::isfinite(v))
                die("an accepted scan holds a point that is not finite");
        if (!(scan.max_range > 0) || scan.max_range > kMaxRange)
            scan.max_range = kMaxRange; // the harness's bound, not afmd's
        if (!world)
            world = std::make_unique<afmd::World>(g_model, world_params());
        integrate(*world, scan, keys);
    }
    return 0;
}
