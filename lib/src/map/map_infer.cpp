// afm_map_infer and afm_map_update: every pose of every affordance scored in
// one batch (one normal rotation per heading for all affordances), then
// reduced into the map; and the map's accessors.
#include "map/map_impl.h"
#include "map/map_access.h"

#include "common/internal.h"
#include "features/pose_iter_impl.h"
#include "features/unseen_poses.h"
#include "scene/scene_impl.h"
#include "score/score_impl.h"

#include <algorithm>
#include <array>
#include <cmath>

using afm::fail;
using afm::map::Layer;

namespace {

void check_params(const afm_map_params_t &p) {
    if (!(p.nms_radius >= 0 && p.nms_radius <= 10))
        fail(AFM_EINVAL, "map: nms_radius %g m is outside [0, 10]", p.nms_radius);
    if (!(p.limb_radius >= 0 && p.limb_radius <= 0.5))
        fail(AFM_EINVAL, "map: limb_radius %g m is outside [0, 0.5]", p.limb_radius);
    if (p.seat_levels != 0 && p.seat_levels != 1)
        fail(AFM_EINVAL, "map: seat_levels %d is neither 0 nor 1", p.seat_levels);
}

// region_min/max both NULL (whole scan) or both set and finite.
void check_region(const double *lo, const double *hi, const char *fn) {
    if (!lo && !hi)
        return;
    if (!lo || !hi)
        fail(AFM_EINVAL, "%s: give both region corners or neither", fn);
    for (int a = 0; a < 2; ++a)
        if (!std::isfinite(lo[a]) || !std::isfinite(hi[a]) || lo[a] > hi[a])
            fail(AFM_EINVAL, "%s: bad region [%g, %g] x [%g, %g]", fn, lo[0], hi[0], lo[1], hi[1]);
}

// The poses of layer L on scene, in the region lo, hi (NULL: the whole
// scene); reuse (may be NULL): an iterator whose kernels to copy if they fit.
afm::map::IterPtr make_iter(const afm_map_params_t &p, const Layer &L, const afm_scene_t *scene, const double *lo,
                            const double *hi, const afm_pose_iter *reuse = nullptr) {
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    g.theta_steps = L.model.theta_steps;
    g.z_levels = L.model.z_levels;
    g.seat_levels = p.seat_levels;
    if (lo)
        for (int a = 0; a < 2; ++a) {
            g.region_min[a] = lo[a];
            g.region_max[a] = hi[a];
        }
    try {
        return afm::map::IterPtr(afm::features::create_iter(scene, &L.model.skeleton, &L.model.layout, &g, reuse));
    } catch (const afm::Error &e) {
        fail(e.code(), "map: %s: %s", L.model.skeleton.name, e.what());
    }
}

// Distance from the torso voxel's centre to the farthest voxel centre any
// feature reads, over every heading, plus half a voxel's diagonal.
double reach_of(const afm_pose_iter &it, double res) {
    int r = 0;
    for (const auto &k : it.kernels)
        for (int a = 0; a < 2; ++a)
            r = std::max({r, -k.lo[a], k.hi[a]});
    return (r + 1) * res;
}

// One block of poses to score: the iterator and the layer it reduces into,
// and which of its (x, y, θ) (score::Job's mask; NULL: all).
struct Block {
    size_t layer;
    const afm_pose_iter_t *it;
    const uint8_t *mask = nullptr;
};

// Scores the blocks' poses in one batch and reduces each into its layer;
// then refreshes the positives, skeletons and collisions of every layer.
void score_and_reduce(afm_map &m, const afm_scene_t *scene, const std::vector<Block> &blocks) {
    std::vector<std::vector<float>> scores(blocks.size());
    std::vector<afm::score::Job> jobs;
    for (size_t k = 0; k < blocks.size(); ++k) {
        const Layer &L = m.layers[blocks[k].layer];
        scores[k].resize(blocks[k].it->count);
        jobs.push_back({blocks[k].it, L.model.weights, L.model.bias, scores[k].data(), blocks[k].mask});
    }
    afm::score::score_jobs(*scene, jobs, m.params.nthreads);
    for (size_t k = 0; k < blocks.size(); ++k)
        afm::features::drop_unseen(*blocks[k].it, scores[k].data(), blocks[k].mask);
    for (size_t k = 0; k < blocks.size(); ++k)
        afm::map::reduce(m.layers[blocks[k].layer], blocks[k].it, scores[k], m.scene, blocks[k].mask);
    for (Layer &L : m.layers) {
        afm::map::extract(L, m.params, m.scene);
        afm::map::check_collisions(L, m.params, scene);
    }
}

bool same_grid(const afm_scene_info_t &a, const afm_scene_info_t &b) {
    return a.nx == b.nx && a.ny == b.ny && a.nz == b.nz && a.resolution == b.resolution &&
           a.origin[0] == b.origin[0] && a.origin[1] == b.origin[1] && a.origin[2] == b.origin[2];
}

// The tile edge, in columns, of afm_map_update_columns' rectangles: small
// enough to follow scattered changes, large enough that each rectangle's
// iterators and rows are worth setting up (0.8 m at 0.1 m voxels).
constexpr int kUpdateTile = 8;

// The checks every update makes before touching the map: the scene's grid
// must be the map's. Returns the scene's facts.
afm_scene_info_t check_update(const afm_map &map, const afm_scene_t *scene, const char *fn) {
    afm_scene_info_t g;
    if (afm_scene_info(scene, &g) != AFM_OK)
        fail(AFM_EINVAL, "%s: %s", fn, afm_error_detail());
    if (!same_grid(g, map.scene))
        fail(AFM_EMISMATCH, "%s: the scene's grid (%d x %d x %d) is not the map's (%d x %d x %d)", fn, g.nx, g.ny,
             g.nz, map.scene.nx, map.scene.ny, map.scene.nz);
    // A map of the whole scene covers the poses over the scene's extent,
    // the bounding box of its points, which can move by less than a voxel
    // on the same grid: then the map would keep the old extent where a
    // fresh inference takes the new one.
    if (map.whole) {
        const Layer &L0 = map.layers.front();
        const afm::map::IterPtr it = make_iter(map.params, L0, scene, nullptr, nullptr);
        for (int a = 0; a < 2; ++a)
            if (it->first[a] != L0.first[a] || it->dims[a] != L0.dims[a])
                fail(AFM_EMISMATCH, "%s: the scene's extent moved (poses from column %d, %d of them along %c; the map "
                                    "has %d from %d)",
                     fn, it->first[a], it->dims[a], "xy"[a], L0.dims[a], L0.first[a]);
    }
    return g;
}

// The map's region as the iterator takes it: the centres of its first and
// last columns, with half a voxel of slack (the iterator takes the centres
// inside [lo, hi], and the centres computed here may round just inside them).
void map_region(const Layer &L0, const afm_scene_info_t &g, double lo[2], double hi[2]) {
    for (int a = 0; a < 2; ++a) {
        const double c0 = g.origin[a] + (L0.first[a] + 0.5) * g.resolution;
        const double c1 = c0 + (L0.dims[a] - 1) * g.resolution;
        lo[a] = c0 - 0.49 * g.resolution;
        hi[a] = c1 + 0.49 * g.resolution;
    }
}

// Rescores every pose whose centre lies in one of the rectangles {xmin,
// ymin, xmax, ymax} (metres; clipped to the map's region) on the new scene.
// Returns the number of (x, y) cells rescored. Everything that can fail on
// bad input is checked before any layer is touched; a failure after that is
// out of memory.
size_t update_rects(afm_map &map, const afm_scene_t *scene, const std::vector<std::array<double, 4>> &rects) {
    afm_scene_info_t g;
    afm_scene_info(scene, &g);
    const Layer &L0 = map.layers.front();
    std::vector<afm::map::IterPtr> owned;
    std::vector<Block> blocks;
    size_t cells = 0;
    double region_lo[2], region_hi[2];
    map_region(L0, g, region_lo, region_hi);
    for (const auto &r : rects) {
        // Clip the rectangle to the map's own region, so that the new
        // iterator's poses are a block of the map's.
        double lo[2], hi[2];
        bool empty = false;
        for (int a = 0; a < 2; ++a) {
            lo[a] = std::max(r[a], region_lo[a]);
            hi[a] = std::min(r[2 + a], region_hi[a]);
            empty = empty || lo[a] > hi[a];
        }
        if (empty)
            continue; // nothing of the map inside
        for (size_t a = 0; a < map.layers.size(); ++a) {
            const Layer &L = map.layers[a];
            owned.push_back(make_iter(map.params, L, scene, lo, hi));
            const afm_pose_iter &it = *owned.back();
            if (it.z_cells != L.z_cells)
                fail(AFM_EMISMATCH, "map update: the torso levels moved (the floor or a raised seat changed: %d "
                                    "levels from voxel %d, were %d from %d)",
                     it.dims[2], it.first[2], L.dims[2], L.first[2]);
            if (it.count == 0)
                continue;
            blocks.push_back({a, &it});
            if (a == 0)
                cells += static_cast<size_t>(it.dims[0]) * static_cast<size_t>(it.dims[1]);
        }
    }
    if (blocks.empty())
        return 0;
    score_and_reduce(map, scene, blocks);
    map.scene.floor_z = g.floor_z;
    return cells;
}

// afm_map_update_scene: rescores the (x, y, θ) some of whose features
// differ between the scenes. Returns how many, over every affordance.
size_t update_scene(afm_map &map, const afm_scene_t *before, const afm_scene_t *after) {
    const afm_scene_info_t g = check_update(map, after, "afm_map_update_scene");
    afm_scene_info_t gb;
    if (afm_scene_info(before, &gb) != AFM_OK || !same_grid(g, gb))
        fail(AFM_EMISMATCH, "afm_map_update_scene: the scene before is not on the map's grid");
    const afm::map::SceneChanges changes = afm::map::scene_changes(*before, *after);
    double lo[2], hi[2];
    map_region(map.layers.front(), g, lo, hi);
    std::vector<afm::map::IterPtr> iters;
    std::vector<std::vector<uint8_t>> masks(map.layers.size());
    std::vector<Block> blocks;
    size_t poses = 0;
    for (size_t a = 0; a < map.layers.size(); ++a) {
        const Layer &L = map.layers[a];
        iters.push_back(map.whole ? make_iter(map.params, L, after, nullptr, nullptr, L.it.get())
                                  : make_iter(map.params, L, after, lo, hi, L.it.get()));
        const afm_pose_iter &it = *iters.back();
        if (!std::equal(it.dims, it.dims + 4, L.dims) || !std::equal(it.first, it.first + 3, L.first) ||
            it.z_cells != L.z_cells)
            fail(AFM_EMISMATCH, "afm_map_update_scene: the poses moved (the floor, a raised seat or the extent changed)");
        const size_t marked = afm::map::mark_changed_poses(it, L.it->kernels, changes, masks[a], map.params.nthreads);
        if (marked == 0)
            continue;
        poses += marked;
        blocks.push_back({a, &it, masks[a].data()});
    }
    if (!blocks.empty())
        score_and_reduce(map, after, blocks);
    for (size_t a = 0; a < map.layers.size(); ++a)
        map.layers[a].it = std::move(iters[a]); // the offsets the scores now come from
    map.scene.floor_z = g.floor_z;
    return poses;
}

} // namespace

extern "C" {

void afm_map_params_default(afm_map_params_t *p) {
    if (!p)
        return;
    p->nthreads = 0;
    p->nms_radius = 0.5;
    p->check_collisions = 0;
    p->drop_collisions = 0;
    p->limb_radius = 0.03;
    p->seat_levels = 1;
}

int afm_map_infer(const afm_model_t *model, const afm_scene_t *scene, const double region_min[2],
                  const double region_max[2], const afm_map_params_t *params, afm_map_t **out) {
    return afm::guard([&] {
        if (!model || !scene || !out)
            fail(AFM_EINVAL, "afm_map_infer: NULL argument");
        check_region(region_min, region_max, "afm_map_infer");
        auto m = std::make_unique<afm_map>();
        if (params)
            m->params = *params;
        else
            afm_map_params_default(&m->params);
        check_params(m->params);
        m->whole = region_min == nullptr;
        if (afm_scene_info(scene, &m->scene) != AFM_OK)
            fail(AFM_EINVAL, "afm_map_infer: %s", afm_error_detail());
        const size_t n = afm_model_count(model);
        if (n == 0)
            fail(AFM_EINVAL, "afm_map_infer: the model has no affordance");
        m->layers.resize(n);
        std::vector<Block> blocks;
        for (size_t a = 0; a < n; ++a) {
            Layer &L = m->layers[a];
            if (afm_model_get(model, a, &L.model) != AFM_OK)
                fail(AFM_EINVAL, "afm_map_infer: %s", afm_error_detail());
            afm::features::check_layout(L.model.layout);
            L.weights.assign(L.model.weights, L.model.weights + L.model.layout.n_features);
            L.model.weights = L.weights.data();
            L.it = make_iter(m->params, L, scene, region_min, region_max);
            if (L.it->count == 0)
                fail(AFM_EEMPTY, "afm_map_infer: the region holds no pose");
            std::copy(L.it->dims, L.it->dims + 4, L.dims);
            std::copy(L.it->first, L.it->first + 3, L.first);
            L.z_cells = L.it->z_cells;
            const size_t cells = static_cast<size_t>(L.dims[0]) * L.dims[1];
            L.volume.assign(cells * L.dims[3], 0.0f);
            L.best_z.assign(cells * L.dims[3], 0);
            for (auto &layer : L.layers)
                layer.assign(cells, 0.0f);
            L.reach = reach_of(*L.it, m->scene.resolution);
            blocks.push_back({a, L.it.get()});
        }
        score_and_reduce(*m, scene, blocks);
        *out = m.release();
    });
}

int afm_map_update(afm_map_t *map, const afm_scene_t *scene, const double region_min[2],
                   const double region_max[2]) {
    return afm::guard([&] {
        if (!map || !scene || !region_min || !region_max)
            fail(AFM_EINVAL, "afm_map_update: NULL argument");
        check_region(region_min, region_max, "afm_map_update");
        check_update(*map, scene, "afm_map_update");
        update_rects(*map, scene, {{region_min[0], region_min[1], region_max[0], region_max[1]}});
    });
}

int afm_map_update_columns(afm_map_t *map, const afm_scene_t *scene, const uint8_t *changed, size_t *rescored) {
    return afm::guard([&] {
        if (!map || !scene || !changed)
            fail(AFM_EINVAL, "afm_map_update_columns: NULL argument");
        const afm_scene_info_t g = check_update(*map, scene, "afm_map_update_columns");
        double reach = 0;
        for (const Layer &L : map->layers)
            reach = std::max(reach, L.reach);
        // Columns within reach of a change, to the voxel (reach is measured
        // between voxel centres, so whole voxels).
        const int r = static_cast<int>(std::ceil(reach / g.resolution - 1e-9));
        std::vector<std::array<double, 4>> rects;
        for (const afm::map::ColumnRect &c : afm::map::dirty_rects(changed, g.nx, g.ny, r, kUpdateTile)) {
            // The centres of the rectangle's columns, with a quarter voxel to spare.
            const double q = 0.25 * g.resolution;
            rects.push_back({g.origin[0] + (c.x0 + 0.5) * g.resolution - q, g.origin[1] + (c.y0 + 0.5) * g.resolution - q,
                             g.origin[0] + (c.x1 + 0.5) * g.resolution + q, g.origin[1] + (c.y1 + 0.5) * g.resolution + q});
        }
        const size_t cells = update_rects(*map, scene, rects);
        if (rescored)
            *rescored = cells;
    });
}

int afm_map_update_scene(afm_map_t *map, const afm_scene_t *before, const afm_scene_t *after, size_t *rescored) {
    return afm::guard([&] {
        if (!map || !before || !after)
            fail(AFM_EINVAL, "afm_map_update_scene: NULL argument");
        const size_t poses = update_scene(*map, before, after);
        if (rescored)
            *rescored = poses;
    });
}

void afm_map_destroy(afm_map_t *map) { delete map; }

size_t afm_map_count(const afm_map_t *map) { return map ? map->layers.size() : 0; }

const char *afm_map_name(const afm_map_t *map, size_t a) {
    return map && a < map->layers.size() ? map->layers[a].model.skeleton.name : nullptr;
}

int afm_map_layer(const afm_map_t *map, size_t a, int layer, afm_grid_t *out) {
    if (!map || a >= map->layers.size() || layer < 0 || layer >= AFM_MAP_LAYER_COUNT || !out)
        return AFM_EINVAL;
    const Layer &L = map->layers[a];
    const afm_scene_info_t &g = map->scene;
    out->nx = L.dims[0];
    out->ny = L.dims[1];
    out->resolution = g.resolution;
    // The scene's origin is a whole number of voxels; counting in voxels
    // keeps the corner free of rounding noise (-0.1, not -0.10000000000000009).
    out->origin_x = (std::round(g.origin[0] / g.resolution) + L.first[0]) * g.resolution;
    out->origin_y = (std::round(g.origin[1] / g.resolution) + L.first[1]) * g.resolution;
    out->cells = const_cast<float *>(L.layers[layer].data());
    return AFM_OK;
}

const float *afm_map_volume(const afm_map_t *map, size_t a, int dims[3]) {
    if (!map || a >= map->layers.size())
        return nullptr;
    const Layer &L = map->layers[a];
    if (dims) {
        dims[0] = L.dims[0];
        dims[1] = L.dims[1];
        dims[2] = L.dims[3];
    }
    return L.volume.data();
}

int afm_map_positives(const afm_map_t *map, size_t a, const afm_map_skeleton_t **out, size_t *n) {
    if (!map || a >= map->layers.size() || !out || !n)
        return AFM_EINVAL;
    *out = map->layers[a].positives.data();
    *n = map->layers[a].positives.size();
    return AFM_OK;
}

int afm_map_skeletons(const afm_map_t *map, size_t a, const afm_map_skeleton_t **out, size_t *n) {
    if (!map || a >= map->layers.size() || !out || !n)
        return AFM_EINVAL;
    *out = map->layers[a].skeletons.data();
    *n = map->layers[a].skeletons.size();
    return AFM_OK;
}

int afm_map_dirty_region(const afm_map_t *map, const double changed_min[2], const double changed_max[2],
                         double region_min[2], double region_max[2]) {
    return afm::guard([&] {
        if (!map || !region_min || !region_max)
            fail(AFM_EINVAL, "afm_map_dirty_region: NULL argument");
        check_region(changed_min, changed_max, "afm_map_dirty_region");
        double reach = 0;
        for (const Layer &L : map->layers)
            reach = std::max(reach, L.reach);
        for (int a = 0; a < 2; ++a) {
            region_min[a] = changed_min[a] - reach;
            region_max[a] = changed_max[a] + reach;
        }
    });
}

} // extern "C"

const afm_scene_info_t &afm::map::scene_info(const afm_map_t &m) { return m.scene; }

double afm::map::threshold(const afm_map_t &m, size_t a) { return m.layers.at(a).model.threshold; }
