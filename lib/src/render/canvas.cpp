// Colour maps and the picture frame shared by every plan view.
#include "render/canvas.h"

#include "common/internal.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace afm {
namespace render {
namespace {

constexpr int kLimit = 16384; // pixels a side; PNG and viewers cope up to here
const cv::Scalar kInk(40, 40, 40);

} // namespace

cv::Vec3b colormap(double t, int cmap) {
    if (!std::isfinite(t))
        t = 1;
    // OpenCV maps whole images; one 256-entry table per thread and colour
    // map makes a per-pixel lookup cheap.
    thread_local int cached = -1;
    thread_local cv::Mat lut;
    if (cached != cmap || lut.empty()) {
        cv::Mat ramp(1, 256, CV_8UC1);
        for (int i = 0; i < 256; ++i)
            ramp.at<uchar>(0, i) = static_cast<uchar>(i);
        cv::applyColorMap(ramp, lut, cmap);
        cached = cmap;
    }
    return lut.at<cv::Vec3b>(0, static_cast<int>(std::lround(std::min(std::max(t, 0.0), 1.0) * 255)));
}

cv::Mat height_plan(const afm_scene &s, double max_height, int cmap) {
    const int max_iz = std::min(s.cell_of(s.info.floor_z + max_height, 2), s.info.nz - 1);
    cv::Mat img(s.info.ny, s.info.nx, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int j = 0; j < s.info.ny; ++j)
        for (int i = 0; i < s.info.nx; ++i) {
            int k = max_iz;
            while (k >= 0 && !s.occupancy[s.index(i, j, k)])
                --k;
            if (k < 0)
                continue;
            const double t = (s.centre(k, 2) - s.info.floor_z) / max_height;
            if (cmap >= 0) {
                img.at<cv::Vec3b>(plan_row(s, j), i) = colormap(t, cmap);
            } else {
                const uint8_t g = static_cast<uint8_t>(235 - 110 * std::min(std::max(t, 0.0), 1.0));
                img.at<cv::Vec3b>(plan_row(s, j), i) = cv::Vec3b(g, g, g);
            }
        }
    return img;
}

cv::Mat frame(const cv::Mat &plan, const afm_scene &s, int ppv, const Legend &legend) {
    const int w = plan.cols * ppv, h = plan.rows * ppv;
    const int top = PlanTransform::kFrameTop, bottom = legend.cmap >= 0 ? 64 : 40, side = PlanTransform::kFrameLeft;
    if (w + 2 * side > kLimit || h + top + bottom > kLimit)
        fail(AFM_ERANGE, "render: a %d x %d picture exceeds %d pixels a side; lower pixels_per_voxel", w, h, kLimit);
    cv::Mat img(h + top + bottom, std::max(w + 2 * side, 360), CV_8UC3, cv::Scalar(255, 255, 255));
    cv::Mat scaled;
    cv::resize(plan, scaled, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
    scaled.copyTo(img(cv::Rect(side, top, w, h)));
    cv::rectangle(img, cv::Rect(side - 1, top - 1, w + 2, h + 2), kInk, 1);
    const int font = cv::FONT_HERSHEY_SIMPLEX;
    cv::putText(img, legend.title, cv::Point(side, 19), font, 0.5, kInk, 1, cv::LINE_AA);

    // Scale bar: 1 m, with the axes' directions beside it.
    const int px_per_m = static_cast<int>(std::lround(ppv / s.info.resolution));
    const int y0 = top + h + 16;
    cv::line(img, cv::Point(side, y0), cv::Point(side + px_per_m, y0), kInk, 2);
    cv::putText(img, "1 m", cv::Point(side + px_per_m + 6, y0 + 5), font, 0.45, kInk, 1, cv::LINE_AA);
    cv::putText(img, format("x right, y up; origin (%.2f, %.2f)", s.info.origin[0], s.info.origin[1]),
                cv::Point(side + px_per_m + 40, y0 + 5), font, 0.4, kInk, 1, cv::LINE_AA);

    if (legend.cmap >= 0) {
        const int bw = std::min(240, img.cols - 2 * side - 120), by = y0 + 14;
        for (int x = 0; x < bw; ++x)
            cv::line(img, cv::Point(side + x, by), cv::Point(side + x, by + 12),
                     cv::Scalar(colormap(static_cast<double>(x) / (bw - 1), legend.cmap)), 1);
        cv::putText(img, format("%g", legend.lo), cv::Point(side, by + 26), font, 0.4, kInk, 1, cv::LINE_AA);
        cv::putText(img, format("%g %s", legend.hi, legend.unit.c_str()), cv::Point(side + bw + 6, by + 11), font,
                    0.4, kInk, 1, cv::LINE_AA);
    }
    return img;
}

} // namespace render
} // namespace afm
