// Floor height. The thesis searches torso positions "one grid level above and
// below" the torso height over the ground plane (§3.2.6), so the floor must be
// found reliably: it is the lowest large horizontal surface facing up. The
// lowest, not the largest: in a furnished office the desks together can hold
// more upward-facing points than the floor left visible between them.
#include "scene/scene_impl.h"

#include "common/internal.h"
#include "io/cloud_impl.h"

#include <algorithm>
#include <cmath>

namespace afm {
namespace scene {
namespace {

constexpr double kBin = 0.02;      // histogram bin, metres
constexpr double kMinUpZ = 0.85;   // cos of the largest tilt still 'horizontal' (≈32°)

} // namespace

double estimate_floor(const afm_cloud &cloud, const std::vector<FineCell> &cells, const afm_scene &s,
                      double min_share) {
    const double z0 = s.info.bounds_min[2];
    const int nbins = std::max(1, static_cast<int>(std::ceil((s.info.bounds_max[2] - z0) / kBin)) + 1);
    std::vector<double> hist(nbins, 0.0);
    for (const FineCell &c : cells) {
        double len = std::sqrt(c.nsum[0] * c.nsum[0] + c.nsum[1] * c.nsum[1] + c.nsum[2] * c.nsum[2]);
        if (len <= 0 || c.nsum[2] / len < kMinUpZ)
            continue;
        int b = static_cast<int>((c.sum[2] / c.count - z0) / kBin);
        hist[std::min(std::max(b, 0), nbins - 1)] += c.count;
    }
    std::vector<double> smooth(nbins, 0.0);
    for (int b = 0; b < nbins; ++b)
        for (int d = -1; d <= 1; ++d)
            if (b + d >= 0 && b + d < nbins)
                smooth[b] += hist[b + d];
    double top = *std::max_element(smooth.begin(), smooth.end());
    if (top <= 0) {
        // No upward-facing surface at all: fall back to the lowest points.
        std::vector<float> z;
        z.reserve(cloud.xyz.size() / 3);
        for (size_t i = 2; i < cloud.xyz.size(); i += 3)
            z.push_back(cloud.xyz[i]);
        size_t k = z.size() / 100;
        std::nth_element(z.begin(), z.begin() + k, z.end());
        log(AFM_LOG_WARN, "scene: no upward-facing surface found; floor taken at the 1st percentile of z (%.3f m)",
            z[k]);
        return z[k];
    }
    int pick = 0;
    while (smooth[pick] < min_share * top)
        ++pick;
    // Peak of that surface: the local maximum reached walking up from pick.
    while (pick + 1 < nbins && smooth[pick + 1] > smooth[pick])
        ++pick;
    // Refine to the weighted mean height of the cells near the peak.
    const double lo = z0 + (pick - 1) * kBin, hi = z0 + (pick + 2) * kBin;
    double wz = 0, w = 0;
    for (const FineCell &c : cells) {
        double len = std::sqrt(c.nsum[0] * c.nsum[0] + c.nsum[1] * c.nsum[1] + c.nsum[2] * c.nsum[2]);
        double z = c.sum[2] / c.count;
        if (len <= 0 || c.nsum[2] / len < kMinUpZ || z < lo || z >= hi)
            continue;
        wz += z * c.count;
        w += c.count;
    }
    return w > 0 ? wz / w : z0 + (pick + 0.5) * kBin;
}

} // namespace scene
} // namespace afm
