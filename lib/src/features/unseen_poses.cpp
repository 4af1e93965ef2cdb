// Poses that stand in unseen space (afm_scene_unseen): one with a joint in a
// voxel no ray of the view crossed would be placed against space the
// camera never saw as if it were empty. The map and afm-test score them
// AFM_POSE_UNSEEN_SCORE, below any threshold; the scorer itself keeps
// computing b + w·x for every pose (afm_score_poses' contract).
#include "features/unseen_poses.h"

#include "afm/score.h"
#include "common/internal.h"
#include "features/pose_iter_impl.h"

namespace afm {
namespace features {
namespace {

bool joints_seen(const afm_scene &s, const afm_pose_iter &it, int x, int y, int z, int t) {
    for (const auto &o : it.kernels[t].joints) {
        const int jx = x + o[0], jy = y + o[1], jz = z + o[2];
        // Outside the grid is beyond the margin round every point: nothing
        // there was seen either.
        if (!s.inside(jx, jy, jz) || s.unseen[s.index(jx, jy, jz)])
            return false;
    }
    return true;
}

} // namespace

bool pose_seen(const afm_pose_iter &it, uint64_t index) {
    const afm_scene &s = *it.scene;
    if (s.unseen.empty())
        return true;
    const uint64_t NX = it.dims[0], NZ = it.dims[2], NT = it.dims[3];
    const int t = static_cast<int>(index % NT), iz = static_cast<int>(index / NT % NZ);
    const uint64_t at = index / (NT * NZ);
    return joints_seen(s, it, it.first[0] + static_cast<int>(at % NX), it.first[1] + static_cast<int>(at / NX),
                       it.z_cells[static_cast<size_t>(iz)], t);
}

size_t drop_unseen(const afm_pose_iter &it, float *scores, const uint8_t *mask) {
    const afm_scene &s = *it.scene;
    if (s.unseen.empty())
        return 0;
    const int NX = it.dims[0], NY = it.dims[1], NZ = it.dims[2], NT = it.dims[3];
    const size_t plane = static_cast<size_t>(NX) * NY;
    size_t dropped = 0;
    for (int iy = 0; iy < NY; ++iy)
        for (int ix = 0; ix < NX; ++ix) {
            const size_t at = static_cast<size_t>(iy) * NX + ix;
            for (int iz = 0; iz < NZ; ++iz)
                for (int t = 0; t < NT; ++t) {
                    if (mask && !mask[plane * t + at])
                        continue;
                    if (!joints_seen(s, it, it.first[0] + ix, it.first[1] + iy, it.z_cells[iz], t)) {
                        scores[(at * NZ + iz) * NT + t] = AFM_POSE_UNSEEN_SCORE;
                        ++dropped;
                    }
                }
        }
    return dropped;
}

} // namespace features
} // namespace afm

extern "C" int afm_score_drop_unseen(const afm_pose_iter_t *it, float *scores, size_t *dropped) {
    return afm::guard([&] {
        if (!it || (!scores && it->count > 0))
            afm::fail(AFM_EINVAL, "afm_score_drop_unseen: NULL argument");
        const size_t n = afm::features::drop_unseen(*it, scores);
        if (dropped)
            *dropped = n;
    });
}
