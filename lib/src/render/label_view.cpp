// Labels over a plan view (afm_render_labels_png): where a person was marked
// to sit or stand, and the ground-truth torso positions and headings that
// the marks expand to.
#include "afm/render.h"

#include "common/internal.h"
#include "render/canvas.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <tuple>
#include <vector>

using afm::fail;

namespace afm {
namespace render {

namespace {

std::vector<cv::Point> corners(const PlanTransform &t, const afm_region_t &r) {
    const double c = std::cos(r.yaw), s = std::sin(r.yaw);
    std::vector<cv::Point> pts;
    for (auto [u, v] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
        const double du = u * r.length / 2, dv = v * r.width / 2;
        cv::Point2d p = t.px(r.cx + c * du - s * dv, r.cy + s * du + c * dv);
        pts.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
    }
    return pts;
}

void dashed(cv::Mat &img, const std::vector<cv::Point> &poly, const cv::Scalar &c) {
    for (size_t i = 0; i < poly.size(); ++i) {
        cv::Point2d a = poly[i], b = poly[(i + 1) % poly.size()];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        for (double d = 0; d < len; d += 8) {
            const double e = std::min(d + 4, len);
            cv::line(img, a + (b - a) * (d / len), a + (b - a) * (e / len), c, 1, cv::LINE_AA);
        }
    }
}

} // namespace

void draw_labels(cv::Mat &img, const PlanTransform &t, const afm_labels_t *labels) {
    std::vector<std::string> names;
    auto index_of = [&](const std::string &n) {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == n)
                return i;
        names.push_back(n);
        return names.size() - 1;
    };
    for (size_t i = 0; i < afm_labels_region_count(labels); ++i) {
        afm_region_label_t l;
        afm_labels_region(labels, i, &l);
        const cv::Scalar c = affordance_colour(l.affordance, index_of(l.affordance));
        cv::polylines(img, std::vector<std::vector<cv::Point>>{corners(t, l.hips)}, true, c, 2, cv::LINE_AA);
        cv::polylines(img, std::vector<std::vector<cv::Point>>{corners(t, l.feet)}, true, c, 1, cv::LINE_AA);
        if (l.has_work_surface)
            dashed(img, corners(t, l.work_surface), c);
    }
    const double stroke = 0.15 * t.px_per_m(), radius = std::max(1.5, 0.03 * t.px_per_m());
    for (size_t a = 0; a < afm_labels_affordance_count(labels); ++a) {
        const std::string name = afm_labels_affordance(labels, a);
        const cv::Scalar c = affordance_colour(name, index_of(name));
        const afm_pose_t *p;
        size_t n;
        afm_labels_poses(labels, name.c_str(), &p, &n);
        std::set<std::tuple<long, long, long>> drawn; // (x, y, θ) once, whatever z
        for (size_t i = 0; i < n; ++i) {
            if (!drawn.insert({std::lround(p[i].x * 1000), std::lround(p[i].y * 1000), std::lround(p[i].theta * 1000)})
                     .second)
                continue;
            cv::Point2d q = t.px(p[i].x, p[i].y);
            cv::Point2d d(std::cos(p[i].theta) * stroke, -std::sin(p[i].theta) * stroke);
            cv::line(img, q, q + d, c, 1, cv::LINE_AA);
            cv::circle(img, q, static_cast<int>(std::lround(radius)), c, 1, cv::LINE_AA);
        }
    }
    // Legend of affordance colours, top right.
    int y = 44;
    for (size_t i = 0; i < names.size(); ++i, y += 16) {
        const cv::Scalar c = affordance_colour(names[i], i);
        cv::rectangle(img, cv::Rect(img.cols - 160, y - 9, 10, 10), c, cv::FILLED);
        cv::putText(img, names[i], cv::Point(img.cols - 145, y), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(40, 40, 40),
                    1, cv::LINE_AA);
    }
}

} // namespace render
} // namespace afm

extern "C" {

int afm_render_labels_png(const afm_scene_t *scene, const afm_labels_t *labels, const afm_render_params_t *params,
                          const char *path) {
    return afm::guard([&] {
        if (!scene || !labels || !path)
            fail(AFM_EINVAL, "afm_render_labels_png: NULL argument");
        afm_render_params_t p;
        afm_render_params_default(&p);
        if (params)
            p = *params;
        if (p.pixels_per_voxel < 1 || p.pixels_per_voxel > 64 || !(p.max_height > 0))
            fail(AFM_EINVAL, "render: pixels_per_voxel must be in [1, 64] and max_height > 0");
        afm::render::Legend legend{"labels: hips thick, feet thin, desk dashed", 0, 0, "", -1};
        cv::Mat img = afm::render::frame(afm::render::height_plan(*scene, p.max_height, -1), *scene,
                                         p.pixels_per_voxel, legend);
        afm::render::draw_labels(img, afm::render::plan_transform(*scene, p.pixels_per_voxel), labels);
        afm::render::write_png(img, path);
    });
}

} // extern "C"
