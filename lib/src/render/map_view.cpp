// Pictures of an affordance map (afm_render_map_png): the skeleton map as
// circles and headings, and one affordance's decision function or
// likelihood as a heat map with contours, over a quiet top view of the scan.
#include "afm/render.h"

#include "common/internal.h"
#include "map/map_access.h"
#include "render/canvas.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

using afm::fail;

namespace afm {
namespace render {

namespace {

// Pixel rectangle of the map's cells inside a framed picture.
cv::Rect map_rect(const PlanTransform &t, const afm_grid_t &g) {
    const cv::Point2d tl = t.px(g.origin_x, g.origin_y + g.ny * g.resolution);
    return cv::Rect(static_cast<int>(std::lround(tl.x)), static_cast<int>(std::lround(tl.y)), g.nx * t.ppv,
                    g.ny * t.ppv);
}

// The grid as an image (+y up), one pixel per cell.
cv::Mat grid_image(const afm_grid_t &g) {
    cv::Mat m(g.ny, g.nx, CV_32FC1);
    for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix)
            m.at<float>(g.ny - 1 - iy, ix) = g.cells[static_cast<size_t>(iy) * g.nx + ix];
    return m;
}

// Heat map of values in [lo, hi] blended over the picture inside the map's
// cells, and contours at the given levels (first one thick).
void draw_heat(cv::Mat &img, const PlanTransform &t, const afm_grid_t &g, double lo, double hi, int cmap,
               const std::vector<double> &levels) {
    const cv::Rect full = map_rect(t, g), r = full & cv::Rect(0, 0, img.cols, img.rows);
    const cv::Mat v = grid_image(g);
    cv::Mat colours(v.rows, v.cols, CV_8UC3);
    for (int cy = 0; cy < v.rows; ++cy)
        for (int cx = 0; cx < v.cols; ++cx)
            colours.at<cv::Vec3b>(cy, cx) = colormap((v.at<float>(cy, cx) - lo) / (hi - lo), cmap);
    for (int y = r.y; y < r.y + r.height; ++y)
        for (int x = r.x; x < r.x + r.width; ++x) {
            const cv::Vec3b c = colours.at<cv::Vec3b>((y - full.y) / t.ppv, (x - full.x) / t.ppv);
            cv::Vec3b &px = img.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; ++k)
                px[k] = static_cast<uchar>(0.35 * px[k] + 0.65 * c[k]);
        }
    // Contours on the bilinearly upsampled values, so they follow the field
    // between cell centres rather than the cells' staircase.
    cv::Mat up;
    cv::resize(v, up, cv::Size(g.nx * t.ppv, g.ny * t.ppv), 0, 0, cv::INTER_LINEAR);
    const cv::Point offset = map_rect(t, g).tl();
    for (size_t i = 0; i < levels.size(); ++i) {
        cv::Mat mask = up > levels[i];
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(mask, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE, offset);
        cv::drawContours(img, contours, -1, cv::Scalar(20, 20, 20), i == 0 ? 2 : 1, cv::LINE_AA);
    }
}

void draw_skeletons(cv::Mat &img, const PlanTransform &t, const afm_map_t &m, int only) {
    const double stroke = 0.25 * t.px_per_m(), radius = std::max(2.0, 0.08 * t.px_per_m());
    int y = 44;
    for (size_t a = 0; a < afm_map_count(&m); ++a) {
        if (only >= 0 && static_cast<size_t>(only) != a)
            continue;
        const char *name = afm_map_name(&m, a);
        const afm_map_skeleton_t *skeletons;
        size_t n;
        afm_map_skeletons(&m, a, &skeletons, &n);
        const cv::Scalar c = affordance_colour(name, a);
        for (size_t i = 0; i < n; ++i) {
            const afm_map_skeleton_t &s = skeletons[i];
            const cv::Point2d q = t.px(s.x, s.y);
            const cv::Point2d d(std::cos(s.theta) * stroke, -std::sin(s.theta) * stroke);
            const int r = static_cast<int>(std::lround(radius));
            if (s.probability >= 0.5)
                cv::circle(img, q, r, c, cv::FILLED, cv::LINE_AA);
            cv::circle(img, q, r, c, 2, cv::LINE_AA);
            cv::line(img, q, q + d, c, 2, cv::LINE_AA);
            if (s.collides) {
                cv::line(img, q + cv::Point2d(-r, -r), q + cv::Point2d(r, r), cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
                cv::line(img, q + cv::Point2d(-r, r), q + cv::Point2d(r, -r), cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
            }
        }
        cv::rectangle(img, cv::Rect(img.cols - 190, y - 9, 10, 10), c, cv::FILLED);
        cv::putText(img, format("%s (%zu)", name, n), cv::Point(img.cols - 175, y),
                    cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
        y += 16;
    }
}

} // namespace

} // namespace render
} // namespace afm

extern "C" int afm_render_map_png(const afm_scene_t *scene, const afm_map_t *map, int affordance, int view,
                                  const afm_render_params_t *params, const char *path) {
    return afm::guard([&] {
        using namespace afm::render;
        if (!scene || !map || !path)
            fail(AFM_EINVAL, "afm_render_map_png: NULL argument");
        afm_render_params_t p;
        afm_render_params_default(&p);
        if (params)
            p = *params;
        if (p.pixels_per_voxel < 1 || p.pixels_per_voxel > 64 || !(p.max_height > 0))
            fail(AFM_EINVAL, "render: pixels_per_voxel must be in [1, 64] and max_height > 0");
        const int n = static_cast<int>(afm_map_count(map));
        if (affordance < -1 || affordance >= n)
            fail(AFM_EINVAL, "render: affordance %d, the map has %d", affordance, n);
        if (view != AFM_MAP_VIEW_SKELETONS && view != AFM_MAP_VIEW_SCORE && view != AFM_MAP_VIEW_LIKELIHOOD)
            fail(AFM_EINVAL, "render: unknown map view %d", view);
        if (view != AFM_MAP_VIEW_SKELETONS && affordance < 0)
            fail(AFM_EINVAL, "render: the heat maps show one affordance; give its index");
        const afm_scene_info_t &g = scene->info, &mg = afm::map::scene_info(*map);
        if (g.nx != mg.nx || g.ny != mg.ny || g.resolution != mg.resolution || g.origin[0] != mg.origin[0] ||
            g.origin[1] != mg.origin[1])
            fail(AFM_EMISMATCH, "render: the map was not inferred on this scene's grid");
        const int ppv = p.pixels_per_voxel;
        const PlanTransform t = plan_transform(*scene, ppv);
        cv::Mat background = height_plan(*scene, p.max_height, -1);
        if (view == AFM_MAP_VIEW_SKELETONS) {
            Legend legend{"skeleton map: torso and heading; filled when P >= 0.5", 0, 0, "", -1};
            cv::Mat img = frame(background, *scene, ppv, legend);
            draw_skeletons(img, t, *map, affordance);
            write_png(img, path);
            return;
        }
        const char *name = afm_map_name(map, static_cast<size_t>(affordance));
        afm_grid_t grid;
        if (view == AFM_MAP_VIEW_SCORE) {
            afm_map_layer(map, static_cast<size_t>(affordance), AFM_MAP_SCORE, &grid);
            // Colours from the 1st percentile of the scores to the highest
            // score or the threshold, whichever is higher, so that a map
            // with no positive still shows where it came closest.
            const double thr = afm::map::threshold(*map, static_cast<size_t>(affordance));
            std::vector<float> sorted(grid.cells, grid.cells + static_cast<size_t>(grid.nx) * grid.ny);
            std::sort(sorted.begin(), sorted.end());
            const double lo = sorted[sorted.size() / 100];
            const double hi = std::max(static_cast<double>(sorted.back()), thr + 1e-3);
            const double span = hi - thr;
            Legend legend{afm::format("%s score; contour at %.2f", name, thr),
                          std::round(lo * 100) / 100, std::round(hi * 100) / 100, "", cv::COLORMAP_JET};
            cv::Mat img = frame(background, *scene, ppv, legend);
            draw_heat(img, t, grid, lo, hi, cv::COLORMAP_JET, {thr, thr + span / 3, thr + 2 * span / 3});
            write_png(img, path);
        } else {
            afm_map_layer(map, static_cast<size_t>(affordance), AFM_MAP_LIKELIHOOD, &grid);
            Legend legend{afm::format("%s P(a | pose); contour at 0.5", name), 0, 1,
                          "", cv::COLORMAP_INFERNO};
            cv::Mat img = frame(background, *scene, ppv, legend);
            draw_heat(img, t, grid, 0, 1, cv::COLORMAP_INFERNO, {0.5});
            write_png(img, path);
        }
    });
}
