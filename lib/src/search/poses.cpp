// The poses eq. 6.4 sums over, from an affordance map: its skeleton map, its
// positives, or every cell of its likelihood layer at the cell's best pose.
#include "afm/search.h"

#include "common/internal.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

extern "C" int afm_search_poses_from_map(const afm_map_t *map, size_t a, int source, double min_probability,
                                         afm_map_skeleton_t **out, size_t *n) {
    return afm::guard([&] {
        if (!map || !out || !n)
            afm::fail(AFM_EINVAL, "afm_search_poses_from_map: NULL argument");
        if (a >= afm_map_count(map))
            afm::fail(AFM_EINVAL, "afm_search_poses_from_map: affordance %zu, the map has %zu", a,
                      afm_map_count(map));
        if (!(min_probability >= 0 && min_probability <= 1))
            afm::fail(AFM_EINVAL, "afm_search_poses_from_map: min_probability = %g, expected a value in [0, 1]",
                      min_probability);
        std::vector<afm_map_skeleton_t> poses;
        const afm_map_skeleton_t *src = nullptr;
        size_t ns = 0;
        switch (source) {
        case AFM_SEARCH_POSES_SKELETONS:
        case AFM_SEARCH_POSES_POSITIVES: {
            const int rc = source == AFM_SEARCH_POSES_SKELETONS ? afm_map_skeletons(map, a, &src, &ns)
                                                                : afm_map_positives(map, a, &src, &ns);
            if (rc != AFM_OK)
                afm::fail(rc, "%s", afm_error_detail());
            poses.assign(src, src + ns);
            break;
        }
        case AFM_SEARCH_POSES_LIKELIHOOD: {
            afm_grid_t P{}, T{}, Z{}, S{};
            if (afm_map_layer(map, a, AFM_MAP_LIKELIHOOD, &P) != AFM_OK ||
                afm_map_layer(map, a, AFM_MAP_THETA, &T) != AFM_OK || afm_map_layer(map, a, AFM_MAP_Z, &Z) != AFM_OK ||
                afm_map_layer(map, a, AFM_MAP_SCORE, &S) != AFM_OK)
                afm::fail(AFM_EINTERNAL, "afm_search_poses_from_map: %s", afm_error_detail());
            for (int iy = 0; iy < P.ny; ++iy)
                for (int ix = 0; ix < P.nx; ++ix) {
                    const size_t i = size_t(iy) * size_t(P.nx) + size_t(ix);
                    const float p = P.cells[i];
                    if (!(std::isfinite(p) && p > 0 && double(p) >= min_probability) || !std::isfinite(T.cells[i]))
                        continue;
                    afm_map_skeleton_t k{};
                    k.x = float(P.origin_x + (ix + 0.5) * P.resolution);
                    k.y = float(P.origin_y + (iy + 0.5) * P.resolution);
                    k.z = Z.cells[i];
                    k.theta = T.cells[i];
                    k.score = S.cells[i];
                    k.probability = p;
                    poses.push_back(k);
                }
            break;
        }
        default:
            afm::fail(AFM_EINVAL,
                      "afm_search_poses_from_map: source %d, expected AFM_SEARCH_POSES_SKELETONS (0), _POSITIVES (1) "
                      "or _LIKELIHOOD (2)",
                      source);
        }
        afm_map_skeleton_t *copy = nullptr;
        if (!poses.empty()) {
            copy = static_cast<afm_map_skeleton_t *>(std::malloc(poses.size() * sizeof(afm_map_skeleton_t)));
            if (!copy)
                throw std::bad_alloc();
            std::memcpy(copy, poses.data(), poses.size() * sizeof(afm_map_skeleton_t));
        }
        *out = copy;
        *n = poses.size();
    });
}
