// afmctl's pictures (picture.h), drawn with OpenCV.
#include "picture.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace afmctl {

namespace {

constexpr int kPx = 6;      // pixels per cell
constexpr int kHeader = 44; // pixels above the grid: two lines of text

struct Canvas {
    cv::Mat img;
    const afm::affordance_grid_t &g;
    cv::Point2d px(double x, double y) const {
        return {(x - g.origin_x) / g.resolution * kPx, (g.ny - (y - g.origin_y) / g.resolution) * kPx};
    }
};

const cv::Vec3b kBlocked(170, 170, 170); // BGR: walls and furniture

// Paints the blocked cells of o that fall on grid g's cells (both on the
// scene's voxel columns: afm.obstacle_grid_t) into colour, g's rows upside
// down as the picture's, except where level (the colour index) is at least
// a tenth of the scale: people sit where the robot cannot drive, on chairs
// and sofas, and those cells must stay visible.
void paint_obstacles(cv::Mat &colour, const cv::Mat &level, const afm::affordance_grid_t &g,
                     const afm::obstacle_grid_t &o) {
    if (!(o.resolution > 0) || std::abs(o.resolution - g.resolution) > 1e-9 * g.resolution)
        return; // not on the same cells: drawing them would mislead
    for (int oy = 0; oy < o.ny; ++oy)
        for (int ox = 0; ox < o.nx; ++ox) {
            if (o.cells[static_cast<size_t>(oy)][static_cast<size_t>(ox)] != afm::obstacle_grid_t::BLOCKED)
                continue;
            const long x = std::lround((o.origin_x - g.origin_x) / g.resolution) + ox;
            const long y = std::lround((o.origin_y - g.origin_y) / g.resolution) + oy;
            const int row = static_cast<int>(g.ny - 1 - y), col = static_cast<int>(x);
            if (x >= 0 && x < g.nx && y >= 0 && y < g.ny && level.at<uint8_t>(row, col) < 26)
                colour.at<cv::Vec3b>(row, col) = kBlocked;
        }
}

// The largest likelihood of g, scaled (0 when no cell has one).
int max_likelihood(const afm::affordance_grid_t &g) {
    int m = 0;
    for (const auto &row : g.likelihood)
        for (int16_t v : row)
            m = std::max(m, static_cast<int>(v));
    return m;
}

// Colours run from black at P = 0 to yellow at the grid's largest P (named
// in the title), so that a room whose best place has P = 0.05 still shows
// where it is.
Canvas canvas(const afm::affordance_grid_t &g, const afm::obstacle_grid_t *obstacles, const std::string &title) {
    const int top = max_likelihood(g);
    cv::Mat grey(g.ny, g.nx, CV_8UC1);
    for (int y = 0; y < g.ny; ++y)
        for (int x = 0; x < g.nx; ++x) {
            const int v = g.likelihood[static_cast<size_t>(y)][static_cast<size_t>(x)];
            grey.at<uint8_t>(g.ny - 1 - y, x) = v <= 0 || top <= 0 ? 0 : static_cast<uint8_t>(std::lround(255.0 * v / top));
        }
    cv::Mat colour, big;
    cv::applyColorMap(grey, colour, cv::COLORMAP_INFERNO);
    if (obstacles)
        paint_obstacles(colour, grey, g, *obstacles);
    cv::resize(colour, big, cv::Size(g.nx * kPx, g.ny * kPx), 0, 0, cv::INTER_NEAREST);
    cv::Mat img(big.rows + kHeader, std::max(big.cols, 480), CV_8UC3, cv::Scalar(255, 255, 255));
    big.copyTo(img(cv::Rect(0, kHeader, big.cols, big.rows)));
    char scale[80];
    std::snprintf(scale, sizeof scale, "black: P 0, yellow: P %.3g; grey: obstacles",
                  static_cast<double>(top) / afm::affordance_grid_t::LIKELIHOOD_SCALE);
    cv::putText(img, title, cv::Point(4, 17), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
    cv::putText(img, scale, cv::Point(4, 36), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
    Canvas c{img, g};
    return c;
}

cv::Point2d shift(cv::Point2d p) { return p + cv::Point2d(0, kHeader); }

bool write(const cv::Mat &img, const std::string &png) {
    if (!cv::imwrite(png, img)) {
        std::fprintf(stderr, "afmctl: %s: cannot write the picture\n", png.c_str());
        return false;
    }
    return true;
}

void marker(cv::Mat &img, cv::Point2d p, const cv::Scalar &c, const char *label) {
    cv::circle(img, p, 6, c, cv::FILLED, cv::LINE_AA);
    cv::putText(img, label, p + cv::Point2d(8, -6), cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
}

} // namespace

bool draw_plan(const afm::affordance_grid_t &g, const afm::obstacle_grid_t *obstacles, const afm::plan_reply_t &r,
               const double start[2], const double goal[2], const std::string &png) {
    char title[200];
    std::snprintf(title, sizeof title, "%s likelihood; path %.2f m (shortest %.2f, GPMD %.2f)", g.affordance.c_str(),
                  r.length, r.shortest_length, r.min_distraction_length);
    Canvas c = canvas(g, obstacles, title);
    for (int i = 1; i < r.npoints; ++i)
        cv::line(c.img, shift(c.px(r.path_x[static_cast<size_t>(i - 1)], r.path_y[static_cast<size_t>(i - 1)])),
                 shift(c.px(r.path_x[static_cast<size_t>(i)], r.path_y[static_cast<size_t>(i)])),
                 cv::Scalar(255, 220, 0), 2, cv::LINE_AA);
    marker(c.img, shift(c.px(start[0], start[1])), cv::Scalar(80, 220, 80), "start");
    marker(c.img, shift(c.px(goal[0], goal[1])), cv::Scalar(80, 80, 255), "goal");
    return write(c.img, png);
}

bool draw_search(const afm::affordance_grid_t &g, const afm::obstacle_grid_t *obstacles,
                 const afm::search_reply_t &r, const double start[2], const std::string &png) {
    char title[200];
    std::snprintf(title, sizeof title, "%s likelihood; %d viewpoints, tour %.2f m", g.affordance.c_str(), r.ntour,
                  r.tour_cost);
    Canvas c = canvas(g, obstacles, title);
    cv::Point2d prev = shift(c.px(start[0], start[1]));
    for (int i = 0; i < r.ntour; ++i) {
        const size_t k = static_cast<size_t>(r.tour[static_cast<size_t>(i)]);
        const cv::Point2d p = shift(c.px(r.x[k], r.y[k]));
        cv::line(c.img, prev, p, cv::Scalar(255, 220, 0), 1, cv::LINE_AA);
        prev = p;
    }
    for (int k = 0; k < r.nviewpoints; ++k) {
        const size_t i = static_cast<size_t>(k);
        const cv::Point2d p = shift(c.px(r.x[i], r.y[i]));
        const cv::Point2d d(std::cos(r.heading[i]) * 14, -std::sin(r.heading[i]) * 14);
        cv::circle(c.img, p, 5, cv::Scalar(60, 255, 60), 2, cv::LINE_AA);
        cv::arrowedLine(c.img, p, p + d, cv::Scalar(60, 255, 60), 2, cv::LINE_AA, 0, 0.4);
    }
    marker(c.img, shift(c.px(start[0], start[1])), cv::Scalar(80, 220, 80), "start");
    return write(c.img, png);
}

} // namespace afmctl
