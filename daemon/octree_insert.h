// Integrating one scan into afmd's OctoMap: OctoMap's own sensor model
// (insertPointCloud, discretized: one ray per end voxel) computed faster,
// on several threads, with optional hysteresis on each voxel's occupancy so
// that voxels near the threshold stop flickering, and an optional margin
// round the scan's own surfaces that its rays do not erase.
//
// Why not insertPointCloud itself: it collects every ray's voxels into
// std::unordered_sets (about 3 M insertions for a 50 k-point room scan),
// descends the tree twice per voxel (search, then update), runs on one
// core (Debian's liboctomap is built without OpenMP), and has no
// hysteresis. Here the voxels go into a bitmap over the scan's key box,
// each voxel is updated with one descent, both on all threads. With
// hysteresis 0 the tree's log-odds are those of insertPointCloud(scan,
// origin, max_range, lazy_eval = true, discretize = true), bit for bit
// (and without a surface margin).
//
// Hysteresis (a Schmitt trigger kept in the log-odds themselves): when an
// update takes a known voxel across OctoMap's occupancy threshold, it is
// pushed a further `hysteresis` past it (within the clamping bounds), so
// that crossing back takes that much more evidence. The state stays in the
// tree alone: a snapshot (.ot) holds all of it, and whoever reads the
// snapshot (afm-map) sees the occupancy afmd saw. Voxels seen for the first
// time (log-odds 0 before) are not pushed.
//
// Surface margin: a ray that crosses a voxel within `surface_margin` voxels
// (Chebyshev distance) of one of the same scan's hits gives that voxel only
// `margin_miss_scale` of a miss's log-odds (0: none). OctoMap's rule that a
// voxel both hit and crossed in one scan counts as hit protects the voxel a
// point fell in, not its neighbours: where a scan samples a surface more
// sparsely than its voxels (far off, or at a grazing angle) the rays cast to
// the centres of end voxels run through the surface's other voxels and
// erase them, until a scan that happens to hit them puts them back. Under
// OctoMap's model alone a robot standing at one stop of afm-synth's office
// erases 3 915 voxels of the room in ten scans, and each revisit of the
// walk flips 41–73 (hysteresis 2); with one voxel of margin and scale 0,
// 174 and 0.1–7 (experiments/afmd_guard_dynamic.cpp). The price: what an
// object taken off a surface leaves within the margin of that surface is
// not erased while the surface stays in view (a box taken off the floor
// leaves 15 of its 90 voxels); a scale between 0 and 1 erases it in a few
// visits, but only delays the erosion of a robot standing still.
#ifndef AFMD_OCTREE_INSERT_H
#define AFMD_OCTREE_INSERT_H

#include <octomap/OcTree.h>

#include <cstddef>
#include <vector>

namespace afmd {

struct InsertParams {
    double max_range = -1;  // metres; rays longer are cut there and their end not marked; < 0: no limit
    float hysteresis = 0;   // log-odds, >= 0
    int surface_margin = 0; // voxels, in [0, 8]; 0: OctoMap's sensor model
    float margin_miss_scale = 0; // in [0, 1]: the share of a miss a voxel in the margin gets
    int threads = 1;        // >= 1
};

struct InsertStats {
    size_t end_voxels = 0;  // distinct end voxels (rays cast)
    size_t free = 0;        // voxels updated as free (with a full or a scaled miss)
    size_t margin = 0;      // voxels crossed in the surface margin (a scaled miss, or none at scale 0)
    size_t occupied = 0;    // voxels updated as occupied
    size_t flips = 0;       // known voxels whose occupancy changed
    // The voxels whose occupancy the scan changed, voxels seen for the
    // first time and hit included: the occupied set before the scan, plus
    // now_occupied, minus now_free, is the occupied set after it.
    std::vector<octomap::OcTreeKey> now_occupied, now_free;
    double ms_rays = 0, ms_update = 0;
};

// Inserts the points xyz (3 floats each, map frame) seen from origin.
// Points outside the OctoMap's key range are skipped, as OctoMap does.
// The tree's inner nodes are not brought up to date (lazy evaluation):
// call tree.updateInnerOccupancy() after.
void insert_scan(octomap::OcTree &tree, const std::vector<float> &xyz, const double origin[3], const InsertParams &p,
                 InsertStats *stats = nullptr);

} // namespace afmd

#endif
