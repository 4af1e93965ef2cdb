// Shared drawing for plan views: colour maps, the frame around a plan with a
// scale bar and legend, and PNG output. Later pictures (affordance maps,
// paths) draw on the same frame so that every afm picture reads alike.
#ifndef AFM_SRC_RENDER_CANVAS_H
#define AFM_SRC_RENDER_CANVAS_H

#include "scene/scene_impl.h"

#include <opencv2/core.hpp>

#include <string>

namespace afm {
namespace render {

// A colour bar under the picture: title, range [lo, hi] in unit, OpenCV
// colour map id (or -1 for no bar, title only).
struct Legend {
    std::string title;
    double lo = 0, hi = 1;
    std::string unit;
    int cmap = -1;
};

// The colour of t ∈ [0, 1] (clamped) in an OpenCV colour map, BGR.
cv::Vec3b colormap(double t, int cmap);

// Image row of scene row j: plans are drawn with +y up.
inline int plan_row(const afm_scene &s, int j) { return s.info.ny - 1 - j; }

// Scales a one-pixel-per-voxel plan by ppv (nearest neighbour) and frames it:
// a title line, a 1 m scale bar, the axes' directions and the legend.
cv::Mat frame(const cv::Mat &plan, const afm_scene &s, int ppv, const Legend &legend);

// Encodes img as PNG and writes it atomically. Throws Error(AFM_EIO).
void write_png(const cv::Mat &img, const std::string &path);

} // namespace render
} // namespace afm

#endif
