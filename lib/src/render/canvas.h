// Shared drawing for plan views: colour maps and the frame around a plan
// with a scale bar and legend. Later pictures (affordance maps, paths) draw
// on the same frame so that every afm picture reads alike. PNG output and
// the affordance colours come from image/, which the map's files use too.
#ifndef AFM_SRC_RENDER_CANVAS_H
#define AFM_SRC_RENDER_CANVAS_H

#include "afm/labels.h"
#include "image/image.h"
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

// Where map-frame points land in a picture made by frame(), for drawing
// overlays (regions, skeletons, paths) in metres.
struct PlanTransform {
    double ox, oy, res;
    int ppv, ny;
    cv::Point2d px(double x, double y) const {
        return {kFrameLeft + (x - ox) / res * ppv, kFrameTop + (ny - (y - oy) / res) * ppv};
    }
    double px_per_m() const { return ppv / res; }
    static constexpr int kFrameLeft = 12, kFrameTop = 28;
};
inline PlanTransform plan_transform(const afm_scene &s, int ppv) {
    return PlanTransform{s.info.origin[0], s.info.origin[1], s.info.resolution, ppv, s.info.ny};
}

// The colour of an affordance (BGR) and PNG output, for every picture.
using image::affordance_colour;
using image::write_png;

// Draws labels (regions, then ground-truth torsos with headings) and a
// legend of affordance colours onto a framed picture.
void draw_labels(cv::Mat &img, const PlanTransform &t, const afm_labels_t *labels);

// One pixel per voxel column: the height above the floor of the highest
// occupied voxel up to max_height, in colour map cmap, or in light greys
// when cmap < 0 (a quiet background for overlays); free columns white.
cv::Mat height_plan(const afm_scene &s, double max_height, int cmap);

} // namespace render
} // namespace afm

#endif
