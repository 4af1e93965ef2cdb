// Plan views with overlays (afm_render_plan_png): the scene's top view in
// greys, cells a robot cannot use darker, a heat map (a social cost, a
// viewpoint likelihood), polylines (paths, a tour), a skeleton map,
// numbered viewpoints with their headings, start and goal markers, and a
// legend beside the plan — afm-plan's and afm-search's pictures (the
// thesis's Figs. 7.3–7.6 and 6.5–6.7).
#include "afm/render.h"

#include "common/internal.h"
#include "render/canvas.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using afm::fail;

namespace afm {
namespace render {
namespace {

const cv::Scalar kInk(40, 40, 40), kWhite(255, 255, 255);
const cv::Scalar kViewpoint(230, 110, 0); // BGR: blue
constexpr int kStrip = 240;               // legend strip right of the plan, pixels
constexpr double kBlockedShade = 0.8;     // blocked cells: grey × this
constexpr double kHeatAlpha = 0.8, kHeatFade = 0.15;

bool finite2(const double *p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

void check_overlay(const afm_render_overlay_t &o) {
    if (o.blocked && afm_grid_check(o.blocked) != AFM_OK)
        fail(AFM_EINVAL, "render: blocked grid: %s", afm_error_detail());
    if (o.heat) {
        if (afm_grid_check(o.heat) != AFM_OK)
            fail(AFM_EINVAL, "render: heat grid: %s", afm_error_detail());
        if (!std::isfinite(o.heat_lo) || !std::isfinite(o.heat_hi) || !(o.heat_lo < o.heat_hi))
            fail(AFM_EINVAL, "render: heat range [%g, %g], expected finite lo < hi", o.heat_lo, o.heat_hi);
    }
    if (o.n_lines && !o.lines)
        fail(AFM_EINVAL, "render: %zu lines but no array", o.n_lines);
    for (size_t i = 0; i < o.n_lines; ++i) {
        const afm_render_line_t &l = o.lines[i];
        if (l.n && !l.xy)
            fail(AFM_EINVAL, "render: line %zu has %zu points but no coordinates", i, l.n);
        if (l.width < 0 || l.width > 32)
            fail(AFM_EINVAL, "render: line %zu: width %d, expected 0 to 32 pixels", i, l.width);
        for (size_t k = 0; k < l.n; ++k)
            if (!finite2(l.xy + 2 * k))
                fail(AFM_EINVAL, "render: line %zu: point %zu is not finite", i, k);
    }
    if (o.n_skeletons && !o.skeletons)
        fail(AFM_EINVAL, "render: %zu skeletons but no array", o.n_skeletons);
    for (size_t i = 0; i < o.n_skeletons; ++i)
        if (!std::isfinite(o.skeletons[i].x) || !std::isfinite(o.skeletons[i].y) ||
            !std::isfinite(o.skeletons[i].theta))
            fail(AFM_EINVAL, "render: skeleton %zu has a pose that is not finite", i);
    if (o.n_viewpoints && !o.viewpoints)
        fail(AFM_EINVAL, "render: %zu viewpoints but no array", o.n_viewpoints);
    for (size_t i = 0; i < o.n_viewpoints; ++i)
        if (!std::isfinite(o.viewpoints[i].x) || !std::isfinite(o.viewpoints[i].y) ||
            !std::isfinite(o.viewpoints[i].theta))
            fail(AFM_EINVAL, "render: viewpoint %zu is not finite", i);
    if ((o.start && !finite2(o.start)) || (o.goal && !finite2(o.goal)))
        fail(AFM_EINVAL, "render: start or goal is not finite");
}

// The value of g at the map-frame point (x, y), or NaN outside it.
float sample(const afm_grid_t &g, double x, double y) {
    const double fx = std::floor((x - g.origin_x) / g.resolution), fy = std::floor((y - g.origin_y) / g.resolution);
    if (!(fx >= 0 && fy >= 0 && fx < g.nx && fy < g.ny))
        return NAN;
    return g.cells[static_cast<size_t>(fy) * static_cast<size_t>(g.nx) + static_cast<size_t>(fx)];
}

bool blocked_value(float v) { return !(std::isfinite(v) && v >= 0.0f && v < 0.5f); }

// Shades blocked cells and blends the heat map over the plan, pixel by
// pixel at the pixel's centre, so grids of any geometry line up.
void draw_cells(cv::Mat &img, const PlanTransform &t, int w, int h, const afm_render_overlay_t &o) {
    if (!o.blocked && !o.heat)
        return;
    const double m_per_px = t.res / t.ppv;
    for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
            const double x = t.ox + (px + 0.5) * m_per_px, y = t.oy + (t.ny * t.ppv - py - 0.5) * m_per_px;
            cv::Vec3b &c = img.at<cv::Vec3b>(PlanTransform::kFrameTop + py, PlanTransform::kFrameLeft + px);
            if (o.blocked) {
                const float v = sample(*o.blocked, x, y);
                if (!std::isnan(v) && blocked_value(v))
                    for (int k = 0; k < 3; ++k)
                        c[k] = static_cast<uchar>(c[k] * kBlockedShade);
            }
            if (o.heat) {
                const float v = sample(*o.heat, x, y);
                if (std::isfinite(v) && v > o.heat_lo) {
                    // Opaque from kHeatFade of the range up; fading out
                    // below, so that a field that is small nearly
                    // everywhere (a likelihood's tails) leaves the top
                    // view readable.
                    const double u = std::min(1.0, (v - o.heat_lo) / (o.heat_hi - o.heat_lo));
                    const double a = kHeatAlpha * std::min(1.0, u / kHeatFade);
                    const cv::Vec3b hc = colormap(u, cv::COLORMAP_INFERNO);
                    for (int k = 0; k < 3; ++k)
                        c[k] = static_cast<uchar>(std::lround((1 - a) * c[k] + a * hc[k]));
                }
            }
        }
}

cv::Scalar bgr(const unsigned char rgb[3]) { return cv::Scalar(rgb[2], rgb[1], rgb[0]); }

void draw_line(cv::Mat &img, const PlanTransform &t, const afm_render_line_t &l) {
    const int width = l.width ? l.width : 2;
    const cv::Scalar c = bgr(l.rgb);
    if (l.n == 1)
        cv::circle(img, t.px(l.xy[0], l.xy[1]), std::max(1, width), c, cv::FILLED, cv::LINE_AA);
    for (size_t k = 1; k < l.n; ++k)
        cv::line(img, t.px(l.xy[2 * k - 2], l.xy[2 * k - 1]), t.px(l.xy[2 * k], l.xy[2 * k + 1]), c, width,
                 cv::LINE_AA);
}

// A skeleton glyph: torso circle, heading stroke; filled when probable.
void skeleton_glyph(cv::Mat &img, cv::Point2d q, double theta, bool filled, double radius, double stroke,
                    const cv::Scalar &c) {
    const int r = static_cast<int>(std::lround(radius));
    if (filled)
        cv::circle(img, q, r, c, cv::FILLED, cv::LINE_AA);
    cv::circle(img, q, r, c, 2, cv::LINE_AA);
    cv::line(img, q, q + cv::Point2d(std::cos(theta) * stroke, -std::sin(theta) * stroke), c, 2, cv::LINE_AA);
}

// A viewpoint glyph: ring and heading arrow.
void viewpoint_glyph(cv::Mat &img, cv::Point2d q, double theta, double arrow) {
    const cv::Point2d d(std::cos(theta) * arrow, -std::sin(theta) * arrow);
    cv::circle(img, q, 5, kWhite, cv::FILLED, cv::LINE_AA);
    cv::circle(img, q, 5, kViewpoint, 2, cv::LINE_AA);
    cv::arrowedLine(img, q + d * (5.0 / arrow), q + d, kViewpoint, 2, cv::LINE_AA, 0, 0.35);
}

void marker(cv::Mat &img, cv::Point2d q, bool goal) {
    if (goal) {
        const cv::Point pts[4] = {cv::Point(q + cv::Point2d(0, -8)), cv::Point(q + cv::Point2d(8, 0)),
                                  cv::Point(q + cv::Point2d(0, 8)), cv::Point(q + cv::Point2d(-8, 0))};
        cv::fillConvexPoly(img, pts, 4, cv::Scalar(20, 20, 20), cv::LINE_AA);
        cv::polylines(img, std::vector<cv::Point>(pts, pts + 4), true, kWhite, 1, cv::LINE_AA);
    } else {
        cv::circle(img, q, 7, kWhite, cv::FILLED, cv::LINE_AA);
        cv::circle(img, q, 7, cv::Scalar(20, 20, 20), 2, cv::LINE_AA);
        cv::circle(img, q, 2, cv::Scalar(20, 20, 20), cv::FILLED, cv::LINE_AA);
    }
}

// Text with a white halo, readable over any colour.
void halo_text(cv::Mat &img, const std::string &s, cv::Point at, double scale) {
    cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kWhite, 3, cv::LINE_AA);
    cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

// The legend strip: one row per kind of thing drawn.
struct LegendRows {
    cv::Mat &img;
    int x0, y;
    void text(const std::string &s) {
        cv::putText(img, s, cv::Point(x0 + 30, y + 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
        y += 20;
    }
    cv::Point2d glyph_at() const { return cv::Point2d(x0 + 12, y); }
};

} // namespace
} // namespace render
} // namespace afm

extern "C" int afm_render_plan_png(const afm_scene_t *scene, const afm_render_overlay_t *overlay,
                                   const afm_render_params_t *params, const char *path) {
    return afm::guard([&] {
        using namespace afm::render;
        if (!scene || !overlay || !path)
            fail(AFM_EINVAL, "afm_render_plan_png: NULL argument");
        afm_render_params_t p;
        afm_render_params_default(&p);
        if (params)
            p = *params;
        if (p.pixels_per_voxel < 1 || p.pixels_per_voxel > 64 || !(p.max_height > 0) || !std::isfinite(p.max_height))
            fail(AFM_EINVAL, "render: pixels_per_voxel must be in [1, 64] and max_height > 0");
        const afm_render_overlay_t &o = *overlay;
        check_overlay(o);
        const int ppv = p.pixels_per_voxel;
        const PlanTransform t = plan_transform(*scene, ppv);
        const cv::Mat background = height_plan(*scene, p.max_height, -1);
        Legend legend{o.title ? o.title : "", 0, 0, "", -1};
        if (o.heat) {
            legend.lo = o.heat_lo;
            legend.hi = o.heat_hi;
            legend.unit = o.heat_label ? o.heat_label : "";
            legend.cmap = cv::COLORMAP_INFERNO;
        }
        cv::Mat framed = frame(background, *scene, ppv, legend);
        const int w = background.cols * ppv, h = background.rows * ppv;
        draw_cells(framed, t, w, h, o);

        // The legend's rows (lines without a label have none), the strip on
        // the right as wide as its longest row, and room below for them.
        std::vector<std::string> texts;
        if (o.heat)
            texts.push_back(o.heat_label && *o.heat_label ? o.heat_label : "heat map");
        if (o.blocked)
            texts.push_back(o.blocked_label && *o.blocked_label ? o.blocked_label : "blocked");
        for (size_t i = 0; i < o.n_lines; ++i)
            if (o.lines[i].label && *o.lines[i].label)
                texts.push_back(o.lines[i].label);
        const std::string skeletons =
            o.skeleton_label && *o.skeleton_label
                ? std::string(o.skeleton_label)
                : afm::format("%s skeletons (%zu)", o.skeleton_affordance ? o.skeleton_affordance : "", o.n_skeletons);
        if (o.n_skeletons)
            texts.push_back(skeletons);
        int strip = kStrip;
        for (const std::string &text : texts) {
            int base = 0;
            strip = std::max(strip, 40 + cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &base).width);
        }
        const int rows = static_cast<int>(texts.size()) + (o.n_viewpoints ? 1 : 0) + (o.start ? 1 : 0) + (o.goal ? 1 : 0);
        const int need = PlanTransform::kFrameTop + 16 + 20 * rows;
        if (framed.cols + strip > 16384)
            fail(AFM_ERANGE, "render: a picture %d pixels wide exceeds 16384; lower pixels_per_voxel",
                 framed.cols + strip);
        cv::Mat img;
        cv::copyMakeBorder(framed, img, 0, std::max(0, need - framed.rows), 0, strip, cv::BORDER_CONSTANT, kWhite);

        // Overlays, bottom up: lines, skeletons, viewpoints, markers.
        for (size_t i = 0; i < o.n_lines; ++i)
            draw_line(img, t, o.lines[i]);
        const cv::Scalar sc = afm::render::affordance_colour(o.skeleton_affordance ? o.skeleton_affordance : "", 0);
        const double stroke = 0.25 * t.px_per_m(), radius = std::max(2.0, 0.08 * t.px_per_m());
        for (size_t i = 0; i < o.n_skeletons; ++i) {
            const afm_map_skeleton_t &s = o.skeletons[i];
            skeleton_glyph(img, t.px(s.x, s.y), s.theta, s.probability >= 0.5f, radius, stroke, sc);
        }
        const double arrow = std::max(10.0, 0.4 * t.px_per_m());
        for (size_t i = 0; i < o.n_viewpoints; ++i) {
            const afm_viewpoint_t &v = o.viewpoints[i];
            viewpoint_glyph(img, t.px(v.x, v.y), v.theta, arrow);
        }
        // Numbers after every glyph, on the side away from the arrow.
        for (size_t i = 0; i < o.n_viewpoints; ++i) {
            const afm_viewpoint_t &v = o.viewpoints[i];
            const cv::Point2d q = t.px(v.x, v.y);
            const std::string label = std::to_string(i + 1);
            const cv::Point2d away(-std::cos(v.theta) * 13, std::sin(v.theta) * 13);
            const cv::Point2d at = q + away + cv::Point2d(-3.5 * static_cast<double>(label.size()), 4);
            halo_text(img, label, at, 0.4);
        }
        if (o.start)
            marker(img, t.px(o.start[0], o.start[1]), false);
        if (o.goal)
            marker(img, t.px(o.goal[0], o.goal[1]), true);

        // Legend rows.
        LegendRows L{img, framed.cols + 4, PlanTransform::kFrameTop + 10};
        if (o.heat) {
            for (int k = 0; k < 18; ++k)
                cv::line(img, cv::Point(L.x0 + 3 + k, L.y - 5), cv::Point(L.x0 + 3 + k, L.y + 5),
                         cv::Scalar(colormap(k / 17.0, cv::COLORMAP_INFERNO)), 1);
            L.text(o.heat_label && *o.heat_label ? o.heat_label : "heat map");
        }
        if (o.blocked) {
            const int g = static_cast<int>(235 * kBlockedShade);
            cv::rectangle(img, cv::Rect(L.x0 + 4, L.y - 6, 16, 12), cv::Scalar(g, g, g), cv::FILLED);
            cv::rectangle(img, cv::Rect(L.x0 + 4, L.y - 6, 16, 12), kInk, 1);
            L.text(o.blocked_label && *o.blocked_label ? o.blocked_label : "blocked");
        }
        for (size_t i = 0; i < o.n_lines; ++i) {
            const afm_render_line_t &l = o.lines[i];
            if (!l.label || !*l.label)
                continue;
            cv::line(img, cv::Point(L.x0 + 2, L.y), cv::Point(L.x0 + 22, L.y), bgr(l.rgb), l.width ? l.width : 2,
                     cv::LINE_AA);
            L.text(l.label);
        }
        if (o.n_skeletons) {
            skeleton_glyph(img, L.glyph_at(), 0, true, 5, 12, sc);
            L.text(skeletons);
        }
        if (o.n_viewpoints) {
            viewpoint_glyph(img, L.glyph_at() + cv::Point2d(-4, 0), 0, 14);
            L.text(afm::format("viewpoints 1-%zu, heading", o.n_viewpoints));
        }
        if (o.start) {
            marker(img, L.glyph_at(), false);
            L.text("start");
        }
        if (o.goal) {
            marker(img, L.glyph_at(), true);
            L.text("goal");
        }
        write_png(img, path);
    });
}
