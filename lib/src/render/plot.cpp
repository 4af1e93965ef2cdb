// Line plots (plot.h).
#include "render/plot.h"

#include "common/internal.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace afm {
namespace render {
namespace {

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.42, kLabelScale = 0.5, kTitleScale = 0.55;
// Margins around the plotting area: room for tick labels, axis labels, title.
constexpr int kLeft = 74, kRight = 18, kTop = 34, kBottom = 52;

cv::Size text_size(const std::string &s, double scale, int *baseline = nullptr) {
    int b = 0;
    cv::Size z = cv::getTextSize(s, kFont, scale, 1, &b);
    if (baseline)
        *baseline = b;
    return z;
}

void text(cv::Mat &img, const std::string &s, cv::Point org, double scale, const cv::Scalar &c = kInk) {
    cv::putText(img, s, org, kFont, scale, c, 1, cv::LINE_AA);
}

std::string tick_label(double v, double step) {
    if (std::fabs(v) < 1e-12 * std::max(1.0, std::fabs(step)))
        v = 0;
    // As many decimals as the step has (0.2: one, 0.05: two), so that every
    // tick is printed exactly.
    int decimals = 0;
    while (decimals < 6 && step > 0) {
        const double scaled = step * std::pow(10.0, decimals);
        if (std::fabs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled))
            break;
        ++decimals;
    }
    char buf[32];
    if (std::fabs(v) >= 1e6 || (v != 0 && std::fabs(v) < 1e-4))
        std::snprintf(buf, sizeof buf, "%.2g", v);
    else
        std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::string log_tick_label(int e) {
    char buf[32];
    if (e >= -3 && e <= 4)
        std::snprintf(buf, sizeof buf, "%g", std::pow(10.0, e));
    else
        std::snprintf(buf, sizeof buf, "1e%d", e);
    return buf;
}

bool usable(double x, double y, bool log_y) { return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0); }

struct Axes {
    PlotFrame f;
    std::vector<double> xt, yt; // ticks, in axis units (log10 for a log y axis)
    double xstep = 1, ystep = 1;
};

Axes layout(const PlotSpec &spec) {
    if (spec.width < 160 || spec.height < 120)
        fail(AFM_EINVAL, "plot: a %d x %d image is too small (at least 160 x 120)", spec.width, spec.height);
    for (const PlotSeries &s : spec.series)
        if (s.x.size() != s.y.size())
            fail(AFM_EINVAL, "plot: series '%s' has %zu x and %zu y values", s.name.c_str(), s.x.size(), s.y.size());
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (const PlotSeries &s : spec.series)
        for (size_t i = 0; i < s.x.size(); ++i) {
            if (!usable(s.x[i], s.y[i], spec.log_y))
                continue;
            const double y = spec.log_y ? std::log10(s.y[i]) : s.y[i];
            xlo = std::min(xlo, s.x[i]);
            xhi = std::max(xhi, s.x[i]);
            ylo = std::min(ylo, y);
            yhi = std::max(yhi, y);
        }
    if (!(xlo <= xhi))
        xlo = 0, xhi = 1;
    if (!(ylo <= yhi))
        ylo = 0, yhi = 1;
    const bool fx0 = std::isfinite(spec.xmin), fx1 = std::isfinite(spec.xmax);
    const bool fy0 = std::isfinite(spec.ymin), fy1 = std::isfinite(spec.ymax);
    if (fx0)
        xlo = spec.xmin;
    if (fx1)
        xhi = spec.xmax;
    if (fy0)
        ylo = spec.log_y ? std::log10(spec.ymin) : spec.ymin;
    if (fy1)
        yhi = spec.log_y ? std::log10(spec.ymax) : spec.ymax;
    auto widen = [](double &lo, double &hi) {
        if (hi > lo)
            return;
        const double d = lo == 0 ? 1.0 : 0.1 * std::fabs(lo);
        lo -= d;
        hi += d;
    };
    widen(xlo, xhi);
    widen(ylo, yhi);

    Axes a;
    a.f.log_y = spec.log_y;
    const double xl0 = xlo, xl1 = xhi;
    a.xt = nice_ticks(&xlo, &xhi, 8, !(fx0 || fx1));
    if (fx0)
        xlo = xl0;
    if (fx1)
        xhi = xl1;
    a.xstep = a.xt.size() > 1 ? a.xt[1] - a.xt[0] : 1;
    if (spec.log_y) {
        if (!fy0)
            ylo = std::floor(ylo + 1e-9);
        if (!fy1)
            yhi = std::ceil(yhi - 1e-9);
        if (yhi <= ylo)
            yhi = ylo + 1;
        const int every = std::max(1, static_cast<int>(std::ceil((yhi - ylo) / 8)));
        for (int e = static_cast<int>(std::ceil(ylo - 1e-9)); e <= yhi + 1e-9; e += every)
            a.yt.push_back(e);
        a.ystep = every;
    } else {
        const double yl0 = ylo, yl1 = yhi;
        a.yt = nice_ticks(&ylo, &yhi, 6, !(fy0 || fy1));
        if (fy0)
            ylo = yl0;
        if (fy1)
            yhi = yl1;
        a.ystep = a.yt.size() > 1 ? a.yt[1] - a.yt[0] : 1;
    }
    a.f.x0 = xlo;
    a.f.x1 = xhi;
    a.f.y0 = ylo;
    a.f.y1 = yhi;
    a.f.area = cv::Rect(kLeft, kTop, spec.width - kLeft - kRight, spec.height - kTop - kBottom);
    return a;
}

} // namespace

cv::Point2d PlotFrame::px(double x, double y) const {
    const double v = log_y ? std::log10(y) : y;
    return {area.x + (x - x0) / (x1 - x0) * (area.width - 1),
            area.y + (area.height - 1) - (v - y0) / (y1 - y0) * (area.height - 1)};
}

std::vector<double> nice_ticks(double *lo, double *hi, int target, bool extend) {
    std::vector<double> t;
    double a = *lo, b = *hi;
    if (!(b > a) || !std::isfinite(a) || !std::isfinite(b))
        return t;
    const double raw = (b - a) / std::max(1, target);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * mag >= raw * 0.999) {
            step = m * mag;
            break;
        }
    if (extend) {
        a = std::floor(a / step + 1e-9) * step;
        b = std::ceil(b / step - 1e-9) * step;
        *lo = a;
        *hi = b;
    }
    const long k0 = static_cast<long>(std::ceil(a / step - 1e-9)), k1 = static_cast<long>(std::floor(b / step + 1e-9));
    for (long k = k0; k <= k1; ++k) {
        double v = static_cast<double>(k) * step;
        if (std::fabs(v) < 1e-12 * step)
            v = 0;
        t.push_back(v);
    }
    return t;
}

cv::Scalar plot_colour(size_t i) {
    // Tableau 10 (matplotlib's default cycle), as BGR.
    static const cv::Scalar p[10] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},   {189, 103, 148},
                                     {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
    return p[i % 10];
}

PlotFrame plot_frame(const PlotSpec &spec) { return layout(spec).f; }

cv::Mat render_plot(const PlotSpec &spec) {
    const Axes ax = layout(spec);
    const PlotFrame &f = ax.f;
    const cv::Rect &r = f.area;
    cv::Mat img(spec.height, spec.width, CV_8UC3, kWhite);

    // Grid lines at the ticks, then the frame just outside the area.
    auto xpix = [&](double x) { return static_cast<int>(std::lround(f.px(x, f.log_y ? 1.0 : 0.0).x)); };
    auto ypix = [&](double yaxis) { // yaxis in axis units
        return static_cast<int>(std::lround(r.y + (r.height - 1) - (yaxis - f.y0) / (f.y1 - f.y0) * (r.height - 1)));
    };
    for (double x : ax.xt)
        if (x >= f.x0 - 1e-9 && x <= f.x1 + 1e-9)
            cv::line(img, {xpix(x), r.y}, {xpix(x), r.y + r.height - 1}, kGrid, 1);
    for (double y : ax.yt)
        if (y >= f.y0 - 1e-9 && y <= f.y1 + 1e-9)
            cv::line(img, {r.x, ypix(y)}, {r.x + r.width - 1, ypix(y)}, kGrid, 1);
    cv::rectangle(img, cv::Point(r.x - 1, r.y - 1), cv::Point(r.x + r.width, r.y + r.height), kInk, 1);

    // Ticks and their labels.
    for (double x : ax.xt) {
        if (x < f.x0 - 1e-9 || x > f.x1 + 1e-9)
            continue;
        const int px = xpix(x);
        cv::line(img, {px, r.y + r.height}, {px, r.y + r.height + 4}, kInk, 1);
        const std::string s = tick_label(x, ax.xstep);
        const cv::Size z = text_size(s, kTickScale);
        text(img, s, {px - z.width / 2, r.y + r.height + 8 + z.height}, kTickScale);
    }
    for (double y : ax.yt) {
        if (y < f.y0 - 1e-9 || y > f.y1 + 1e-9)
            continue;
        const int py = ypix(y);
        cv::line(img, {r.x - 5, py}, {r.x - 1, py}, kInk, 1);
        const std::string s = f.log_y ? log_tick_label(static_cast<int>(std::lround(y))) : tick_label(y, ax.ystep);
        const cv::Size z = text_size(s, kTickScale);
        text(img, s, {r.x - 8 - z.width, py + z.height / 2}, kTickScale);
    }

    // Title, x label, y label (rotated a quarter turn counter-clockwise).
    if (!spec.title.empty()) {
        const cv::Size z = text_size(spec.title, kTitleScale);
        text(img, spec.title, {std::max(2, r.x + (r.width - z.width) / 2), 22}, kTitleScale);
    }
    if (!spec.xlabel.empty()) {
        const cv::Size z = text_size(spec.xlabel, kLabelScale);
        text(img, spec.xlabel, {std::max(2, r.x + (r.width - z.width) / 2), spec.height - 10}, kLabelScale);
    }
    if (!spec.ylabel.empty()) {
        int base = 0;
        const cv::Size z = text_size(spec.ylabel, kLabelScale, &base);
        cv::Mat t(z.height + base + 4, z.width + 4, CV_8UC3, kWhite);
        text(t, spec.ylabel, {2, z.height + 2}, kLabelScale);
        cv::Mat rot;
        cv::rotate(t, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
        const int h = std::min(rot.rows, spec.height), top = std::max(0, r.y + (r.height - h) / 2);
        const int w = std::min(rot.cols, kLeft);
        if (top + h <= img.rows)
            rot(cv::Rect(0, 0, w, h)).copyTo(img(cv::Rect(4, top, w, h)));
    }

    // Series: polylines clipped to the area (drawn into its sub-image, which
    // OpenCV clips to), sub-pixel precise (shift 4: 1/16 px).
    cv::Mat area = img(r);
    constexpr int kShift = 4;
    auto fixed = [&](double x, double y) {
        const cv::Point2d p = f.px(x, y);
        return cv::Point(static_cast<int>(std::lround((p.x - r.x) * 16)), static_cast<int>(std::lround((p.y - r.y) * 16)));
    };
    std::vector<std::string> names;
    std::vector<cv::Scalar> colours;
    std::vector<const PlotSeries *> listed;
    for (size_t si = 0; si < spec.series.size(); ++si) {
        const PlotSeries &s = spec.series[si];
        const cv::Scalar c = s.colour[0] < 0 ? plot_colour(si) : s.colour;
        for (size_t i = 1; i < s.x.size(); ++i)
            if (usable(s.x[i - 1], s.y[i - 1], f.log_y) && usable(s.x[i], s.y[i], f.log_y))
                cv::line(area, fixed(s.x[i - 1], s.y[i - 1]), fixed(s.x[i], s.y[i]), c, s.thickness, cv::LINE_8, kShift);
        if (s.markers)
            for (size_t i = 0; i < s.x.size(); ++i)
                if (usable(s.x[i], s.y[i], f.log_y))
                    cv::circle(area, fixed(s.x[i], s.y[i]), 3 * 16, c, cv::FILLED, cv::LINE_8, kShift);
        if (!s.name.empty()) {
            names.push_back(s.name);
            colours.push_back(c);
            listed.push_back(&s);
        }
    }

    // Legend: a boxed list in a corner of the area.
    if (spec.legend != LegendPlace::kNone && !names.empty()) {
        int tw = 0, th = 0;
        for (const std::string &n : names) {
            const cv::Size z = text_size(n, kTickScale);
            tw = std::max(tw, z.width);
            th = std::max(th, z.height);
        }
        const int row = th + 8, bw = tw + 46, bh = row * static_cast<int>(names.size()) + 8;
        auto box = [&](LegendPlace where) {
            const bool right = where == LegendPlace::kTopRight || where == LegendPlace::kBottomRight;
            const bool top = where == LegendPlace::kTopRight || where == LegendPlace::kTopLeft;
            return cv::Rect(right ? r.x + r.width - bw - 8 : r.x + 8, top ? r.y + 8 : r.y + r.height - bh - 8, bw, bh);
        };
        LegendPlace where = spec.legend;
        if (where == LegendPlace::kAuto) {
            // Points along every drawn segment, 4 px apart, counted per corner.
            int best = -1;
            for (LegendPlace c : {LegendPlace::kTopRight, LegendPlace::kTopLeft, LegendPlace::kBottomRight,
                                  LegendPlace::kBottomLeft}) {
                const cv::Rect b = box(c);
                int hits = 0;
                for (const PlotSeries &sr : spec.series)
                    for (size_t i = 0; i < sr.x.size(); ++i) {
                        if (!usable(sr.x[i], sr.y[i], f.log_y))
                            continue;
                        const cv::Point2d q = f.px(sr.x[i], sr.y[i]);
                        const bool next = i + 1 < sr.x.size() && usable(sr.x[i + 1], sr.y[i + 1], f.log_y);
                        const cv::Point2d e = next ? f.px(sr.x[i + 1], sr.y[i + 1]) : q;
                        const int steps = 1 + static_cast<int>(cv::norm(e - q) / 4);
                        for (int k = 0; k < steps; ++k) {
                            const cv::Point2d m = q + (e - q) * (static_cast<double>(k) / steps);
                            hits += b.contains(cv::Point(static_cast<int>(m.x), static_cast<int>(m.y)));
                        }
                    }
                if (best < 0 || hits < best) {
                    best = hits;
                    where = c;
                }
            }
        }
        const cv::Rect lb = box(where);
        const int bx = lb.x, by = lb.y;
        cv::rectangle(img, cv::Rect(bx, by, bw, bh), kWhite, cv::FILLED);
        cv::rectangle(img, cv::Rect(bx, by, bw, bh), kInk, 1);
        for (size_t i = 0; i < names.size(); ++i) {
            const int cy = by + 4 + row * static_cast<int>(i) + row / 2;
            cv::line(img, {bx + 6, cy}, {bx + 30, cy}, colours[i], listed[i]->thickness, cv::LINE_8);
            if (listed[i]->markers)
                cv::circle(img, {bx + 18, cy}, 3, colours[i], cv::FILLED, cv::LINE_8);
            text(img, names[i], {bx + 38, cy + th / 2}, kTickScale);
        }
    }
    return img;
}

cv::Mat stack_vertical(const std::vector<cv::Mat> &images) {
    int w = 0, h = 0;
    for (const cv::Mat &m : images) {
        w = std::max(w, m.cols);
        h += m.rows;
    }
    cv::Mat out(std::max(h, 1), std::max(w, 1), CV_8UC3, kWhite);
    int y = 0;
    for (const cv::Mat &m : images) {
        if (m.empty())
            continue;
        cv::Mat bgr;
        if (m.channels() == 1)
            cv::cvtColor(m, bgr, cv::COLOR_GRAY2BGR);
        else
            bgr = m;
        bgr.copyTo(out(cv::Rect((w - m.cols) / 2, y, m.cols, m.rows)));
        y += m.rows;
    }
    return out;
}

} // namespace render
} // namespace afm
