// afmd's world (world.h): OctoMap → scene → affordance map.
#include "world.h"

#include "octree_insert.h"

#include "afm/octomap.h"
#include "afm_support/file_io.h"
#include "afm_support/parallel.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <new>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace afmd {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

[[noreturn]] void fail(const std::string &what) { throw std::runtime_error(what + ": " + afm_error_detail()); }

bool same_grid(const afm_scene_info_t &a, const afm_scene_info_t &b) {
    return a.nx == b.nx && a.ny == b.ny && a.nz == b.nz && a.resolution == b.resolution &&
           a.origin[0] == b.origin[0] && a.origin[1] == b.origin[1] && a.origin[2] == b.origin[2];
}

// The box, map frame, of the centres of the columns marked in mask.
// The (x, y, θ) cells of every affordance's volume.
size_t map_cells(const afm_map_t *map) {
    size_t n = 0;
    for (size_t a = 0; a < afm_map_count(map); ++a) {
        int d[3];
        if (afm_map_volume(map, a, d))
            n += static_cast<size_t>(d[0]) * static_cast<size_t>(d[1]) * static_cast<size_t>(d[2]);
    }
    return n;
}

struct CloudDeleter {
    void operator()(afm_cloud_t *c) const { afm_cloud_destroy(c); }
};

// The OcTree of a .ot or .bt file's bytes. afm checks the file first
// (afm/octomap.h): OctoMap's readers trust their input, and only the
// checked node bytes reach them (its readBinary and AbstractOcTree::read
// would also print progress to stderr).
std::unique_ptr<octomap::OcTree> read_tree(const std::string &bytes, const std::string &path) {
    afm_octomap_info_t info;
    if (afm_octomap_check(bytes.data(), bytes.size(), path.c_str(), &info) != AFM_OK)
        throw std::runtime_error(afm_error_detail());
    // A .bt holds occupancy bits alone, which any occupancy tree reads.
    if (!info.binary && std::strcmp(info.type, "OcTree") != 0)
        throw std::runtime_error(path + ": OcTree type '" + info.type + "', expected OcTree");
    auto tree = std::make_unique<octomap::OcTree>(info.resolution);
    if (info.nodes == 0)
        return tree;
    std::istringstream in(bytes.substr(info.data_offset, info.data_size));
    try {
        if (info.binary)
            tree->readBinaryData(in);
        else
            tree->readData(in);
    } catch (const std::exception &e) {
        throw std::runtime_error(path + ": OctoMap failed: " + e.what());
    }
    if (!in || tree->size() != info.nodes)
        throw std::runtime_error(path + ": OctoMap could not read the tree");
    return tree;
}

void changed_extent(const afm_scene_info_t &g, const std::vector<uint8_t> &mask, double lo[2], double hi[2]) {
    int x0 = g.nx, x1 = -1, y0 = g.ny, y1 = -1;
    for (int y = 0; y < g.ny; ++y)
        for (int x = 0; x < g.nx; ++x)
            if (mask[static_cast<size_t>(y) * static_cast<size_t>(g.nx) + static_cast<size_t>(x)]) {
                x0 = std::min(x0, x), x1 = std::max(x1, x);
                y0 = std::min(y0, y), y1 = std::max(y1, y);
            }
    lo[0] = g.origin[0] + (x0 + 0.5) * g.resolution;
    hi[0] = g.origin[0] + (x1 + 0.5) * g.resolution;
    lo[1] = g.origin[1] + (y0 + 0.5) * g.resolution;
    hi[1] = g.origin[1] + (y1 + 0.5) * g.resolution;
}

} // namespace

WorldParams::WorldParams() {
    afm_scene_params_default(&scene);
    afm_map_params_default(&map);
}

World::World(const afm_model_t *model, const WorldParams &p)
    : model_(model), p_(p), tree_(std::make_unique<octomap::OcTree>(p.octree_resolution)),
      builder_(afm_scene_builder_create(&p.scene)) {
    if (!builder_)
        throw std::bad_alloc();
}

World::~World() = default;

Update World::integrate(const Scan &scan) {
    Update u;
    auto t0 = std::chrono::steady_clock::now();
    // Rays from the sensor: end voxels hit, the voxels crossed free (a
    // chair that leaves is erased), as OctoMap's insertPointCloud, with
    // hysteresis on each voxel's occupancy and a margin round the scan's
    // surfaces (octree_insert.h).
    InsertParams ip;
    ip.max_range = scan.max_range > 0 ? scan.max_range : p_.max_range;
    ip.hysteresis = p_.occupancy_hysteresis;
    ip.surface_margin = p_.surface_margin;
    ip.margin_miss_scale = p_.margin_miss_scale;
    ip.threads = afm_support::thread_count(p_.map.nthreads);
    InsertStats st;
    insert_scan(*tree_, scan.xyz, scan.origin, ip, &st);
    u.flips = st.flips;
    if (!st.now_occupied.empty() || !st.now_free.empty()) {
        apply_changes(st.now_occupied, st.now_free);
        stale_ = true;
    }
    inner_stale_ = true; // leaves only, as OctoMap's lazy evaluation: see octree()
    ++scans_;
    u.ms_octree = ms_since(t0);
    rebuild(u);
    return u;
}

void World::apply_changes(const std::vector<octomap::OcTreeKey> &occupied, const std::vector<octomap::OcTreeKey> &freed) {
    const auto packed = [](const std::vector<octomap::OcTreeKey> &keys) {
        std::vector<uint64_t> v;
        v.reserve(keys.size());
        for (const auto &k : keys)
            v.push_back(afm_octomap_key(k[0], k[1], k[2]));
        std::sort(v.begin(), v.end());
        return v;
    };
    const std::vector<uint64_t> add = packed(occupied), del = packed(freed);
    std::vector<uint64_t> kept, next;
    kept.reserve(occupied_.size());
    std::set_difference(occupied_.begin(), occupied_.end(), del.begin(), del.end(), std::back_inserter(kept));
    next.reserve(kept.size() + add.size());
    std::merge(kept.begin(), kept.end(), add.begin(), add.end(), std::back_inserter(next));
    occupied_.swap(next);
}

void World::rebuild(Update &u) {
    auto t0 = std::chrono::steady_clock::now();
    if (occupied_.empty())
        return; // nothing seen yet (or all of it gone): no map, or the last one
    // The scene is a function of the occupied voxels alone: when none
    // appeared or went since the scene in hand was built, scene and map
    // stand (a robot that keeps looking at what it has seen pays for the
    // insertion only). stale_ is cleared by a successful rebuild alone, so
    // a failed one is never mistaken for current.
    if (scene_ && map_ && !stale_) {
        u.ms_scene = ms_since(t0);
        return;
    }
    if (occupied_.size() > p_.max_points)
        throw std::runtime_error("octree: the occupied voxels (" + std::to_string(occupied_.size()) +
                                 ") are more than max_points = " + std::to_string(p_.max_points));
    // The cloud lists the voxels in key order, as afm-map reading a
    // snapshot does (afm/octomap.h), so both build the same scene.
    std::unique_ptr<afm_cloud_t, CloudDeleter> cloud(
        afm_cloud_from_octomap_keys(occupied_.data(), occupied_.size(), tree_->getResolution()));
    if (!cloud)
        fail("cloud");
    std::unique_ptr<afm_scene_t, SceneDeleter> scene(afm_scene_builder_build(builder_.get(), cloud.get()));
    if (!scene)
        fail("scene");
    size_t computed = 0, reused = 0;
    afm_scene_builder_counts(builder_.get(), &computed, &reused);
    u.pca_reused = computed + reused ? static_cast<double>(reused) / static_cast<double>(computed + reused) : 0;
    u.ms_scene = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    afm_scene_info_t gn, go;
    afm_scene_info(scene.get(), &gn);
    bool done = false;
    if (map_ && scene_) {
        afm_scene_info(scene_.get(), &go);
        if (same_grid(gn, go)) {
            // Rescore only the poses that read a voxel that changed: a scan
            // changes voxels here and there over the room, and every pose
            // within reach of them would be most of the map.
            std::vector<uint8_t> mask(static_cast<size_t>(gn.nx) * static_cast<size_t>(gn.ny));
            size_t changed = 0;
            if (afm_scene_changed_columns(scene_.get(), scene.get(), mask.data(), &changed) != AFM_OK)
                fail("scene comparison");
            if (changed == 0) {
                scene_.swap(scene); // same features everywhere: the map stands
                stale_ = false;
                u.ms_map = ms_since(t0);
                return;
            }
            size_t rescored = 0;
            const int rc = afm_map_update_scene(map_.get(), scene_.get(), scene.get(), &rescored);
            if (rc == AFM_OK) {
                changed_extent(gn, mask, u.region_min, u.region_max);
                u.rescored_fraction = static_cast<double>(rescored) / static_cast<double>(map_cells(map_.get()));
                done = true;
            } else if (rc != AFM_EMISMATCH) {
                map_.reset(); // ENOMEM may leave it half updated: infer anew below, or have none
                fail("map update");
            }
        }
    }
    if (!done) {
        afm_map_t *m = nullptr;
        if (afm_map_infer(model_, scene.get(), nullptr, nullptr, &p_.map, &m) != AFM_OK)
            fail("map");
        map_.reset(m);
        u.full = true;
    }
    scene_.swap(scene);
    stale_ = false;
    u.changed = true;
    u.ms_map = ms_since(t0);
}

void World::refresh_inner_nodes() {
    if (inner_stale_)
        tree_->updateInnerOccupancy();
    inner_stale_ = false;
}

const octomap::OcTree &World::octree() {
    refresh_inner_nodes();
    return *tree_;
}

void World::save(const std::string &path) {
    refresh_inner_nodes();
    std::ostringstream out;
    if (!tree_->write(out))
        throw std::runtime_error(path + ": OctoMap could not serialise the map");
    afm_support::write_file_atomic(path, out.str());
}

bool World::load(const std::string &path) {
    if (access(path.c_str(), F_OK) != 0)
        return false;
    std::string bytes;
    try {
        bytes = afm_support::read_file(path);
    } catch (const std::exception &e) {
        throw std::runtime_error(e.what());
    }
    std::unique_ptr<octomap::OcTree> tree = read_tree(bytes, path);
    if (tree->getResolution() != p_.octree_resolution)
        throw std::runtime_error(path + ": resolution " + std::to_string(tree->getResolution()) + " m, afmd runs at " +
                                 std::to_string(p_.octree_resolution) + " m");
    // Build everything from the loaded tree before replacing the current one.
    std::unique_ptr<octomap::OcTree> old = std::move(tree_);
    tree_ = std::move(tree);
    auto old_scene = std::move(scene_);
    auto old_map = std::move(map_);
    std::vector<uint64_t> old_occupied = std::move(occupied_);
    const bool old_stale = stale_, old_inner_stale = inner_stale_;
    inner_stale_ = false; // as read
    try {
        uint64_t *keys = nullptr;
        size_t n = 0;
        const int rc = afm_octomap_occupied_keys(bytes.data(), bytes.size(), path.c_str(), p_.max_points, &keys, &n);
        if (rc != AFM_OK && rc != AFM_EEMPTY)
            throw std::runtime_error(std::string("octree: ") + afm_error_detail());
        occupied_.assign(keys, keys + n); // none when empty
        std::free(keys);
        stale_ = true;
        Update u;
        rebuild(u);
    } catch (...) {
        tree_ = std::move(old);
        scene_ = std::move(old_scene);
        map_ = std::move(old_map);
        occupied_ = std::move(old_occupied);
        stale_ = old_stale;
        inner_stale_ = old_inner_stale;
        throw;
    }
    return true;
}

} // namespace afmd
