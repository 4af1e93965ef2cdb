// afmd's world: the OctoMap that scans are integrated into, the scene built
// from its occupied voxels, and the affordance map of that scene, updated
// where the scene changed. Knows nothing of LCM: the bus hands it scans.
//
// Thread contract: one thread at a time (afmd's worker). What other threads
// read is published as an immutable View (view.h).
#ifndef AFMD_WORLD_H
#define AFMD_WORLD_H

#include "afm/map.h"
#include "afm/model.h"
#include "afm/scene.h"

#include <octomap/OcTree.h>

#include <memory>
#include <string>
#include <vector>

namespace afmd {

// One scan, validated (finite points, in the map frame).
struct Scan {
    int64_t utime = 0;
    double origin[3] = {0, 0, 0}; // sensor position, map frame, metres
    std::vector<float> xyz;       // 3 per point, map frame, metres
    double max_range = -1;        // metres; <= 0: no limit
};

struct WorldParams {
    double octree_resolution = 0.05; // metres: half a scene voxel, so normals see surface detail
    double max_range = 8.0;          // metres, default for scans that give none
    // Log-odds a voxel is pushed past OctoMap's occupancy threshold when a
    // scan takes it across (octree_insert.h): voxels at the edge of what
    // the views see stop flickering, and with them the scene and map.
    float occupancy_hysteresis = 2.0f;
    // A ray crossing a voxel within this many voxels of one of its scan's
    // hits gives it margin_miss_scale of a miss (octree_insert.h): rays
    // that graze a surface no longer erase the voxels of it that scan did
    // not happen to hit, so a revisit or a robot standing still changes
    // almost nothing.
    int surface_margin = 1;
    float margin_miss_scale = 0.0f;
    uint64_t max_points = 20000000;  // occupied finest voxels the map may hold
    afm_scene_params_t scene;        // voxels, floor (afm_scene_params_default)
    afm_map_params_t map;            // threads, suppression (afm_map_params_default)
    WorldParams();
};

// What integrating one scan did.
struct Update {
    bool changed = false;   // the scene and so maybe the map changed (else nothing to publish)
    bool full = false;      // recomputed everywhere (first scan, grid grew, floor moved)
    // When !full: the box round the (x, y) columns that changed (map frame),
    // and the share of the map's (x, y, θ) rescored (those whose poses read
    // a voxel that changed: afm_map_update_scene). It may be 0: voxels
    // above every pose's reach change the scene (and the planning view
    // built from it) but no score.
    double region_min[2] = {0, 0}, region_max[2] = {0, 0};
    double rescored_fraction = 0;
    size_t flips = 0;       // OctoMap voxels whose occupancy the scan changed
    double pca_reused = 0;  // share of the new scene's PCA normals kept from the last (afm_scene_builder_t)
    double ms_octree = 0, ms_scene = 0, ms_map = 0;
};

class World {
  public:
    // The model must outlive the world.
    World(const afm_model_t *model, const WorldParams &p);
    ~World();
    World(const World &) = delete;
    World &operator=(const World &) = delete;

    // Inserts the scan into the OctoMap (rays from its origin, so that free
    // space clears) and brings the scene and map up to date. Throws
    // std::runtime_error on failure. The scene and map are then the last
    // good ones, never half updated (a map whose update ran out of memory
    // is dropped and inferred anew); the OctoMap keeps the scan, since
    // OctoMap cannot take an insertion back, and the next scan's rebuild
    // starts from the whole OctoMap, so nothing is lost or counted twice.
    Update integrate(const Scan &scan);

    bool has_map() const { return map_ != nullptr; }
    const afm_map_t *map() const { return map_.get(); }
    const afm_scene_t *scene() const { return scene_.get(); }
    // The OctoMap, its inner nodes brought up to date first (integrate
    // updates leaves only: refreshing the whole tree's inner nodes costs
    // 8 ms a scan, and only a reader of the tree needs them).
    const octomap::OcTree &octree();
    uint64_t scans() const { return scans_; }

    // Writes the OctoMap (.ot, every log-odds kept, inner nodes brought up
    // to date) to path atomically: temporary file, fsync, rename, fsync of
    // the directory. A crash at any point leaves either the old file or the
    // new one. Throws on failure.
    void save(const std::string &path);
    // Replaces the OctoMap by the one in path and rebuilds scene and map.
    // Returns false when path does not exist; throws when it cannot be used
    // (the world is unchanged then).
    bool load(const std::string &path);

  private:
    void rebuild(Update &u);
    void refresh_inner_nodes();
    void apply_changes(const std::vector<octomap::OcTreeKey> &occupied, const std::vector<octomap::OcTreeKey> &freed);

    const afm_model_t *model_;
    WorldParams p_;
    std::unique_ptr<octomap::OcTree> tree_;
    struct SceneDeleter {
        void operator()(afm_scene_t *s) const { afm_scene_destroy(s); }
    };
    struct MapDeleter {
        void operator()(afm_map_t *m) const { afm_map_destroy(m); }
    };
    struct BuilderDeleter {
        void operator()(afm_scene_builder_t *b) const { afm_scene_builder_destroy(b); }
    };
    // Builds each scene as afm_scene_create would, computing again only the
    // normals near voxels that changed.
    std::unique_ptr<afm_scene_builder_t, BuilderDeleter> builder_;
    std::unique_ptr<afm_scene_t, SceneDeleter> scene_;
    std::unique_ptr<afm_map_t, MapDeleter> map_;
    uint64_t scans_ = 0;
    // The OctoMap's occupied finest voxels, packed and sorted (afm/octomap.h),
    // kept up to date from each insertion's changes rather than found by
    // walking every leaf of the tree; and whether they changed since the
    // scene in hand was built.
    std::vector<uint64_t> occupied_;
    bool stale_ = false;
    bool inner_stale_ = false; // the OctoMap's inner nodes lag its leaves
};

} // namespace afmd

#endif
