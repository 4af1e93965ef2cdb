// The plan view of a synthetic room (afm_synth_render_png): furniture
// footprints by kind, walls, doors, the walked camera path, the labelled
// hips / feet / work-surface regions and the expanded positive torso poses,
// drawn like the thesis's labelled plans (Fig. 3.8b, 5.2b).
#include "afm/synth.h"

#include "common/internal.h"
#include "render/canvas.h"
#include "synth/room_impl.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

using afm::fail;

namespace afm {
namespace render {
namespace {

constexpr double kPad = 0.3; // metres drawn around the interior
const cv::Scalar kInk(40, 40, 40);

// Fill colours by item kind (BGR), muted so label outlines stand out.
cv::Scalar kind_colour(int kind) {
    static const cv::Scalar c[AFM_ITEM_KIND_COUNT] = {
        {150, 170, 230}, {120, 150, 215}, {120, 180, 200}, {150, 150, 150}, {110, 160, 190}, {180, 200, 160},
        {90, 120, 170},  {170, 170, 190}, {170, 210, 170}, {100, 140, 190}, {110, 170, 140}, {200, 190, 160},
        {70, 100, 150},  {160, 160, 120}, {60, 60, 60},    {110, 110, 110}, {200, 150, 200}, {140, 200, 220},
        {160, 200, 200}};
    return kind >= 0 && kind < AFM_ITEM_KIND_COUNT ? c[kind] : cv::Scalar(200, 200, 200);
}

// The same colour per affordance as every other afm picture (canvas.h).
cv::Scalar affordance_colour(const char *name) { return afm::render::affordance_colour(name, 0); }

struct View {
    double ppm, sy;
    cv::Point px(double x, double y) const {
        return cv::Point(static_cast<int>(std::lround((x + kPad) * ppm)), static_cast<int>(std::lround((sy + kPad - y) * ppm)));
    }
    cv::Point2f pxf(double x, double y) const {
        return cv::Point2f(static_cast<float>((x + kPad) * ppm), static_cast<float>((sy + kPad - y) * ppm));
    }
};

void fill_prim(cv::Mat &img, const View &v, const afm_synth_prim_t &p, const cv::Scalar &fill) {
    if (p.type == AFM_PRIM_CYLINDER) {
        const int r = std::max(1, static_cast<int>(std::lround(p.size[0] * v.ppm)));
        cv::circle(img, v.px(p.center[0], p.center[1]), r, fill, cv::FILLED, cv::LINE_AA);
        cv::circle(img, v.px(p.center[0], p.center[1]), r, fill * 0.6, 1, cv::LINE_AA);
        return;
    }
    double c[4][2];
    synth::prim_corners(p, c);
    std::vector<cv::Point> poly;
    for (auto &q : c)
        poly.push_back(v.px(q[0], q[1]));
    cv::fillConvexPoly(img, poly, fill, cv::LINE_AA);
    cv::polylines(img, poly, true, fill * 0.6, 1, cv::LINE_AA);
}

// The outline of a region; dashed for feet, dotted for work surfaces.
void outline(cv::Mat &img, const View &v, const afm_region_t &r, const cv::Scalar &col, int style) {
    const double c = std::cos(r.yaw), s = std::sin(r.yaw), hl = r.length / 2, hw = r.width / 2;
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    cv::Point2f q[4];
    for (int i = 0; i < 4; ++i)
        q[i] = v.pxf(r.cx + c * sx[i] * hl - s * sy[i] * hw, r.cy + s * sx[i] * hl + c * sy[i] * hw);
    for (int i = 0; i < 4; ++i) {
        const cv::Point2f a = q[i], b = q[(i + 1) % 4];
        if (style == 0) {
            cv::line(img, a, b, col, 2, cv::LINE_AA);
            continue;
        }
        const float len = static_cast<float>(cv::norm(b - a)), on = style == 1 ? 6.f : 2.f, period = style == 1 ? 10.f : 5.f;
        for (float t = 0; t < len; t += period) {
            const float t1 = std::min(len, t + on);
            cv::line(img, a + (b - a) * (t / len), a + (b - a) * (t1 / len), col, 1, cv::LINE_AA);
        }
    }
}

void legend_panel(cv::Mat &panel, const std::vector<int> &kinds) {
    const int font = cv::FONT_HERSHEY_SIMPLEX;
    int y = 16;
    cv::putText(panel, "furniture", cv::Point(8, y), font, 0.45, kInk, 1, cv::LINE_AA);
    for (int k : kinds) {
        y += 17;
        cv::rectangle(panel, cv::Rect(8, y - 10, 14, 12), kind_colour(k), cv::FILLED);
        cv::putText(panel, afm_synth_item_kind_name(k), cv::Point(28, y), font, 0.4, kInk, 1, cv::LINE_AA);
    }
    y += 26;
    cv::putText(panel, "labels", cv::Point(8, y), font, 0.45, kInk, 1, cv::LINE_AA);
    const char *aff[3] = {"sitting-relaxing", "sitting-working", "standing-working"};
    for (auto a : aff) {
        y += 17;
        cv::line(panel, cv::Point(8, y - 4), cv::Point(22, y - 4), affordance_colour(a), 2, cv::LINE_AA);
        cv::putText(panel, a, cv::Point(28, y), font, 0.4, kInk, 1, cv::LINE_AA);
    }
    const char *styles[3] = {"thick: hips", "dashed: feet", "dotted: work surface"};
    for (auto s : styles) {
        y += 17;
        cv::putText(panel, s, cv::Point(8, y), font, 0.4, kInk, 1, cv::LINE_AA);
    }
    y += 17;
    cv::circle(panel, cv::Point(14, y - 4), 3, cv::Scalar(40, 160, 40), 1, cv::LINE_AA);
    cv::line(panel, cv::Point(14, y - 4), cv::Point(22, y - 4), cv::Scalar(40, 160, 40), 1, cv::LINE_AA);
    cv::putText(panel, "positive torso, heading", cv::Point(28, y), font, 0.4, kInk, 1, cv::LINE_AA);
    y += 17;
    cv::circle(panel, cv::Point(14, y - 4), 3, cv::Scalar(200, 120, 0), cv::FILLED, cv::LINE_AA);
    cv::putText(panel, "camera path", cv::Point(28, y), font, 0.4, kInk, 1, cv::LINE_AA);
    y += 17;
    cv::line(panel, cv::Point(8, y - 4), cv::Point(22, y - 4), cv::Scalar(0, 140, 255), 3);
    cv::putText(panel, "door", cv::Point(28, y), font, 0.4, kInk, 1, cv::LINE_AA);
}

cv::Mat draw(const afm_synth_room &r, const afm_labels_t *labels, double ppm) {
    const View v{ppm, r.info.size_y};
    const int w = static_cast<int>(std::ceil((r.info.size_x + 2 * kPad) * ppm));
    const int h = static_cast<int>(std::ceil((r.info.size_y + 2 * kPad) * ppm));
    cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
    // Furniture low to high, so that what stands on a table shows on it.
    std::vector<size_t> order(r.prims.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return r.prims[a].center[2] + r.prims[a].size[2] / 2 < r.prims[b].center[2] + r.prims[b].size[2] / 2;
    });
    std::set<int> kinds;
    for (size_t i : order) {
        const afm_synth_prim_t &p = r.prims[i];
        if (p.item < 0) {
            if (p.center[2] - p.size[2] / 2 < 0.5 && p.center[2] > 0) // walls; the floor and lintels are not drawn
                fill_prim(img, v, p, cv::Scalar(70, 70, 70));
            continue;
        }
        const int kind = r.items[static_cast<size_t>(p.item)].pub.kind;
        kinds.insert(kind);
        fill_prim(img, v, p, p.glossy ? cv::Scalar(30, 30, 30) : kind_colour(kind));
    }
    for (const auto &d : r.doors)
        cv::line(img, v.px(d[0], d[1]), v.px(d[2], d[3]), cv::Scalar(0, 140, 255), 3);
    for (size_t i = 0; i + 1 < r.path.size() / 3; ++i)
        cv::line(img, v.px(r.path[3 * i], r.path[3 * i + 1]), v.px(r.path[3 * i + 3], r.path[3 * i + 4]),
                 cv::Scalar(200, 120, 0), 1, cv::LINE_AA);
    for (size_t i = 0; i < r.path.size() / 3; ++i)
        cv::circle(img, v.px(r.path[3 * i], r.path[3 * i + 1]), 3, cv::Scalar(200, 120, 0), cv::FILLED, cv::LINE_AA);
    if (labels) {
        for (size_t i = 0; i < afm_labels_region_count(labels); ++i) {
            afm_region_label_t l;
            if (afm_labels_region(labels, i, &l) != AFM_OK)
                continue;
            const cv::Scalar col = affordance_colour(l.affordance);
            outline(img, v, l.hips, col, 0);
            outline(img, v, l.feet, col, 1);
            if (l.has_work_surface)
                outline(img, v, l.work_surface, col, 2);
        }
        // Torsos: one mark per positive (x, y, θ), whatever its z.
        for (size_t a = 0; a < afm_labels_affordance_count(labels); ++a) {
            const char *name = afm_labels_affordance(labels, a);
            const afm_pose_t *poses;
            size_t n = 0;
            if (!name || afm_labels_poses(labels, name, &poses, &n) != AFM_OK)
                continue;
            std::set<std::tuple<long, long, long>> seen;
            const cv::Scalar col = affordance_colour(name);
            for (size_t i = 0; i < n; ++i) {
                const auto key = std::make_tuple(std::lround(poses[i].x * 1000), std::lround(poses[i].y * 1000),
                                                 std::lround(poses[i].theta * 1000));
                if (!seen.insert(key).second)
                    continue;
                const double x = poses[i].x, y = poses[i].y, t = poses[i].theta, len = 0.12;
                cv::circle(img, v.px(x, y), 2, col, 1, cv::LINE_AA);
                cv::line(img, v.px(x, y), v.px(x + len * std::cos(t), y + len * std::sin(t)), col, 1, cv::LINE_AA);
            }
        }
    }
    cv::Mat panel(std::max(h, 430), 210, CV_8UC3, cv::Scalar(255, 255, 255));
    legend_panel(panel, std::vector<int>(kinds.begin(), kinds.end()));
    cv::Mat plan(std::max(h, panel.rows), w + panel.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    img.copyTo(plan(cv::Rect(0, 0, w, h)));
    panel.copyTo(plan(cv::Rect(w, 0, panel.cols, panel.rows)));
    return plan;
}

} // namespace
} // namespace render
} // namespace afm

extern "C" int afm_synth_render_png(const afm_synth_room_t *room, const afm_labels_t *labels, int pixels_per_metre,
                                    const char *path) {
    return afm::guard([&] {
        if (!room || !path)
            fail(AFM_EINVAL, "afm_synth_render_png: NULL argument");
        const int ppm = pixels_per_metre == 0 ? 80 : pixels_per_metre;
        if (ppm < 10 || ppm > 400)
            fail(AFM_EINVAL, "afm_synth_render_png: pixels_per_metre = %d is outside [10, 400]", ppm);
        const cv::Mat plan = afm::render::draw(*room, labels, ppm);
        // frame() draws the title, the 1 m scale bar and the axes; it takes
        // the picture's geometry as a scene of one pixel per "voxel".
        afm_scene s;
        s.info.nx = plan.cols;
        s.info.ny = plan.rows;
        s.info.resolution = 1.0 / ppm;
        s.info.origin[0] = -afm::render::kPad;
        s.info.origin[1] = -afm::render::kPad;
        afm_synth_info_t info = room->info;
        afm::render::Legend legend;
        legend.title = afm::format("synthetic %s, seed %llu: %.1f x %.1f m, %zu items, %zu points",
                                   afm_room_kind_name(info.kind), static_cast<unsigned long long>(info.seed),
                                   info.size_x, info.size_y, info.n_items, info.n_points);
        afm::render::write_png(afm::render::frame(plan, s, 1, legend), path);
    });
}
