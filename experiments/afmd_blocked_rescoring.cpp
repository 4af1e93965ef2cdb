// afmd_blocked_rescoring: an experiment, not part of afm. How much of a
// revisit's rescoring would be left if a pose's score were summed in
// blocks (the joint features, then one block per z-layer of the normal
// cube), each block's partial sum kept with the map, so that a change
// recomputes only the blocks that read it? And how much if, instead, the
// map kept the canonical chains' accumulators at some layer boundaries
// (checkpoints), so that rescoring resumes at the first changed layer?
//
// afmd's World maps afm-synth's office seed 7 (the walk of bench_afmd), then
// takes the walk again; for each scan of the second walk it compares the
// scenes before and after, and for every (x, y, z, θ) of every affordance of
// the default model marks which blocks read a voxel that changed (a normal,
// for the cube; a distance or occupancy, for the joints). Work is counted
// in multiply-adds as the features define them (no free-air skipping).
//
//   make experiments
//   build/experiments/afmd_blocked_rescoring      (from the repository root)
//
// Prints, per scan, the changes and the work of rescoring every marked pose
// whole (what afm_map_update_scene does) against blocked rescoring; then the
// totals, the same in vector blocks (16 poses along x in 4 rows, which
// compute the union of their poses' blocks), and the checkpoint variants.
#include "synth_scans.h"
#include "world.h"

#include "afm/afm.h"
#include "features/pose_iter_impl.h"
#include "scene/scene_impl.h"

#include <cstdio>
#include <algorithm>
#include <cstring>
#include <vector>

namespace {

constexpr uint16_t kJoints = 0x8000; // the joint block's bit; bit l: cube layer l

} // namespace

int main() {
    afm_model_t *model = nullptr;
    if (afm_model_load("data/models/default.afm", &model) != AFM_OK) {
        std::fprintf(stderr, "model: %s (run from the repository's root)\n", afm_error_detail());
        return 2;
    }
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.seed = 7; // bench_afmd's walk
    const std::vector<afmd::Scan> scans = afmd::synth_scans(p);
    afmd::World w(model, afmd::WorldParams());
    for (const afmd::Scan &s : scans)
        w.integrate(s);
    const std::vector<std::vector<int>> checkpoint_sets = {{5}, {3, 6}, {2, 4, 6, 8}, {1, 2, 3, 4, 5, 6, 7, 8, 9}};
    double whole = 0, blocked = 0, map_work = 0, vector_whole = 0, vector_blocked = 0;
    std::vector<double> resumed(checkpoint_sets.size(), 0.0);
    for (size_t i = 1; i < scans.size(); ++i) {
        const afm_scene &a = *w.scene();
        const std::vector<uint8_t> occ = a.occupancy;
        const std::vector<float> nrm = a.normals, dt = a.distance;
        w.integrate(scans[i]);
        const afm_scene &b = *w.scene();
        if (b.occupancy.size() != occ.size()) {
            std::printf("scan %zu: the grid changed (a full inference)\n", i);
            continue;
        }
        std::vector<size_t> normals, voxels; // voxels whose normal, or distance or occupancy, changed
        for (size_t v = 0; v < occ.size(); ++v) {
            if (std::memcmp(&nrm[3 * v], &b.normals[3 * v], 3 * sizeof(float)) != 0)
                normals.push_back(v);
            if (occ[v] != b.occupancy[v] || dt[v] != b.distance[v])
                voxels.push_back(v);
        }
        double scan_whole = 0, scan_blocked = 0;
        for (size_t k = 0; k < afm_model_count(model); ++k) {
            afm_model_affordance_t m;
            afm_model_get(model, k, &m);
            afm_pose_grid_t g;
            afm_pose_grid_default(&g);
            g.theta_steps = m.theta_steps;
            g.z_levels = m.z_levels;
            afm_pose_iter_t *it = afm_pose_iter_create(w.scene(), &m.skeleton, &m.layout, &g);
            const int NX = it->dims[0], NY = it->dims[1], NZ = it->dims[2], NT = it->dims[3];
            const int F = m.layout.squares ? 6 : 3, NJ = (m.layout.squares ? 3 : 2) * AFM_JOINT_COUNT;
            const int cells = static_cast<int>(it->kernels[0].cells.size());
            const int per_layer = m.layout.cube_cells * m.layout.cube_cells, layers = cells / per_layer;
            std::vector<uint16_t> mark(static_cast<size_t>(NX) * NY * NZ * NT, 0);
            const auto pose = [&](size_t v, const std::array<int, 3> &o) -> uint16_t * {
                const int x = static_cast<int>(v % b.info.nx), y = static_cast<int>((v / b.info.nx) % b.info.ny);
                const int z = static_cast<int>(v / (static_cast<size_t>(b.info.nx) * b.info.ny));
                const int px = x - o[0] - it->first[0], py = y - o[1] - it->first[1], pz = z - o[2] - it->first[2];
                if (px < 0 || py < 0 || pz < 0 || px >= NX || py >= NY || pz >= NZ)
                    return nullptr;
                return &mark[((static_cast<size_t>(py) * NX + px) * NZ + pz) * NT];
            };
            for (int t = 0; t < NT; ++t) {
                const auto &ker = it->kernels[t];
                for (size_t v : normals)
                    for (int c = 0; c < cells; ++c)
                        if (uint16_t *q = pose(v, ker.cells[c]))
                            q[t] |= static_cast<uint16_t>(1u << (c / per_layer));
                for (size_t v : voxels)
                    for (const auto &o : ker.joints)
                        if (uint16_t *q = pose(v, o))
                            q[t] |= kJoints;
            }
            const double full = NJ + static_cast<double>(F) * cells, layer = static_cast<double>(F) * per_layer;
            for (uint16_t q : mark) {
                if (!q)
                    continue;
                scan_whole += full;
                // The marked blocks, and adding the block sums up again.
                scan_blocked += ((q & kJoints) ? NJ : 0) + __builtin_popcount(q & 0x7fff) * layer + layers;
                const int first = (q & kJoints) ? -1 : __builtin_ctz(q & 0x7fff);
                std::printf("in vector blocks of 16 x 4 poses: blocked %.3f of whole\n", vector_blocked / vector_whole);
    for (size_t s = 0; s < checkpoint_sets.size(); ++s) {
                    int from = 0;
                    for (int c : checkpoint_sets[s])
                        if (c <= first)
                            from = c;
                    resumed[s] += from == 0 ? full : (layers - from) * layer;
                }
            }
            // As the vector engines would: 16 poses along x in 4 rows share
            // their loads, so a block of them computes the union of its
            // poses' blocks (whole poses: every block) once any is marked.
            for (int t = 0; t < NT; ++t)
                for (int pz = 0; pz < NZ; ++pz)
                    for (int py = 0; py < NY; py += 4)
                        for (int px = 0; px < NX; px += 16) {
                            uint16_t u = 0;
                            int lanes = 0;
                            for (int y = py; y < std::min(NY, py + 4); ++y)
                                for (int x = px; x < std::min(NX, px + 16); ++x, ++lanes)
                                    u |= mark[((static_cast<size_t>(y) * NX + x) * NZ + pz) * NT + t];
                            if (!u)
                                continue;
                            vector_whole += lanes * full;
                            vector_blocked += lanes * (((u & kJoints) ? NJ : 0) + __builtin_popcount(u & 0x7fff) * layer);
                        }
            map_work += static_cast<double>(mark.size()) * full;
            afm_pose_iter_destroy(it);
        }
        whole += scan_whole;
        blocked += scan_blocked;
        std::printf("scan %zu: %zu normals and %zu distances changed; whole poses %.3g, blocks %.3g multiply-adds (%.2f)\n",
                    i, normals.size(), voxels.size(), scan_whole, scan_blocked, scan_blocked / scan_whole);
    }
    std::printf("marked poses: %.3f of the map's work\n", whole / map_work);
    std::printf("blocked rescoring: %.3f of rescoring the marked poses whole\n", blocked / whole);
    std::printf("in vector blocks of 16 x 4 poses: blocked %.3f of whole\n", vector_blocked / vector_whole);
    for (size_t s = 0; s < checkpoint_sets.size(); ++s)
        std::printf("checkpoints at %zu layer boundaries: %.3f\n", checkpoint_sets[s].size(), resumed[s] / whole);
    afm_model_destroy(model);
    return 0;
}
