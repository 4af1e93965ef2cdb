// afmd_guard_dynamic: an experiment, not part of afm. What the surface
// margin of afmd's OctoMap insertion (daemon/octree_insert.h) costs and
// saves, on bench_afmd's walk through afm-synth's office seed 7, with
// afmd's hysteresis:
//  - a 40 cm box stands on the floor for one walk (its faces seen from each
//    stop, what it hides left out), then is taken away for five more: how
//    many of its voxels stay occupied after each, and the flips per scan of
//    those walks (a revisit's, once the box is gone);
//  - then a robot stands at one stop and looks, 80 scans: the flips per
//    ten, and how many of them erased a voxel.
//
//   make experiments
//   build/experiments/afmd_guard_dynamic [DX DY [MARGIN [SCALE]]]
//
// DX, DY move the box from the middle of the scans' points (metres);
// MARGIN, SCALE are InsertParams' surface_margin (default 1) and
// margin_miss_scale (default 0). OctoMap's model: MARGIN 0.
#include "config.h"
#include "daemon.h"
#include "octree_insert.h"
#include "synth_scans.h"

#include "afm/afm.h"
#include "synth/raycast.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>


int main(int argc, char **argv) {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.seed = 7;
    const std::vector<afmd::Scan> scans = afmd::synth_scans(p);
    double cx = 0, cy = 0, zmin = 1e9;
    size_t n = 0;
    for (const auto &s : scans)
        for (size_t i = 0; i < s.xyz.size(); i += 3) {
            cx += s.xyz[i], cy += s.xyz[i + 1], ++n;
            zmin = std::min<double>(zmin, s.xyz[i + 2]);
        }
    cx /= n, cy /= n;
    const double ox = argc > 1 ? atof(argv[1]) : 0, oy = argc > 2 ? atof(argv[2]) : 0;
    const double lo[3] = {cx + ox - 0.2, cy + oy - 0.2, zmin}, hi[3] = {cx + ox + 0.2, cy + oy + 0.2, zmin + 0.4};
    std::printf("box [%.2f %.2f %.2f] - [%.2f %.2f %.2f]\n", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    // What the box hides from each stop is left out of its scan.
    afm_synth_prim_t box{};
    box.type = AFM_PRIM_BOX;
    for (int a = 0; a < 3; ++a)
        box.center[a] = (lo[a] + hi[a]) / 2, box.size[a] = hi[a] - lo[a];
    box.item = -1;
    const std::vector<afm_synth_prim_t> prims = {box};
    const afm::synth::Bvh bvh(prims);
    std::vector<afmd::Scan> with_box = scans;
    for (afmd::Scan &s : with_box) {
        std::vector<float> xyz;
        for (size_t i = 0; i < s.xyz.size(); i += 3) {
            const double d[3] = {s.xyz[i] - s.origin[0], s.xyz[i + 1] - s.origin[1], s.xyz[i + 2] - s.origin[2]};
            afm::synth::Hit hit;
            if (!bvh.cast(s.origin, d, 0.0, 0.999, hit))
                xyz.insert(xyz.end(), &s.xyz[i], &s.xyz[i] + 3);
        }
        // The box's faces that face the sensor, every centimetre.
        for (int a = 0; a < 3; ++a)
            for (int side = 0; side < 2; ++side) {
                const double plane = side ? hi[a] : lo[a];
                if (a == 2 && side == 0)
                    continue; // the bottom stands on the floor
                if ((side ? s.origin[a] - plane : plane - s.origin[a]) <= 0)
                    continue;
                const int b = (a + 1) % 3, c = (a + 2) % 3;
                for (double u = lo[b]; u <= hi[b]; u += 0.01)
                    for (double v = lo[c]; v <= hi[c]; v += 0.01) {
                        float q[3];
                        q[a] = static_cast<float>(plane), q[b] = static_cast<float>(u), q[c] = static_cast<float>(v);
                        const double d = std::sqrt(std::pow(q[0] - s.origin[0], 2) + std::pow(q[1] - s.origin[1], 2) +
                                                   std::pow(q[2] - s.origin[2], 2));
                        if (d < 4.5)
                            xyz.insert(xyz.end(), q, q + 3);
                    }
            }
        s.xyz.swap(xyz);
    }
    const int margin = argc > 3 ? atoi(argv[3]) : 1;
    const float scale = argc > 4 ? static_cast<float>(atof(argv[4])) : 0.0f;
    const afmd::WorldParams wp = afmd::world_params(afmd::Config());
    afmd::InsertParams ip;
    ip.hysteresis = wp.occupancy_hysteresis;
    ip.surface_margin = margin;
    ip.margin_miss_scale = scale;
    ip.threads = 2;
    octomap::OcTree t(wp.octree_resolution);
    size_t erased = 0; // known occupied voxels the scans made free
    const auto insert = [&](const afmd::Scan &s) {
        ip.max_range = s.max_range;
        afmd::InsertStats st;
        afmd::insert_scan(t, s.xyz, s.origin, ip, &st);
        erased += st.now_free.size();
        return st.flips;
    };
    const auto count = [&] {
        t.updateInnerOccupancy();
        size_t occ = 0;
        const double r = t.getResolution();
        for (auto it = t.begin_leafs_bbx(octomap::point3d(lo[0] + r / 2, lo[1] + r / 2, lo[2] + 2.5 * r),
                                         octomap::point3d(hi[0] - r / 2, hi[1] - r / 2, hi[2] - r / 2));
             it != t.end_leafs_bbx(); ++it)
            if (t.isNodeOccupied(*it))
                occ += size_t{1} << (3 * (16 - it.getDepth()));
        return occ;
    };
    std::printf("surface margin %d, miss scale %.2f, hysteresis %.1f\n", margin, scale, ip.hysteresis);
    for (const auto &s : with_box)
        insert(s);
    std::printf("with the box: %zu voxels occupied in it\n", count());
    for (int walk = 1; walk <= 5; ++walk) {
        size_t flips = 0;
        for (const auto &s : scans)
            flips += insert(s);
        std::printf("after walk %d without it: %zu still occupied; %.1f flips per scan\n", walk, count(),
                    static_cast<double>(flips) / scans.size());
    }
    // A robot that stops and looks: one stop's scan again and again.
    const afmd::Scan &stop = scans[scans.size() / 2];
    for (int block = 0; block < 8; ++block) {
        size_t flips = 0;
        erased = 0;
        for (int i = 0; i < 10; ++i)
            flips += insert(stop);
        std::printf("same view, repeats %d-%d: %zu flips, %zu of them erased\n", 10 * block + 1, 10 * block + 10,
                    flips, erased);
    }
    return 0;
}
