// Line plots for the learning figures (imbalance sweeps, training curves):
// axes with tick marks at round numbers, tick labels, axis labels, a title,
// one polyline per series with optional point markers, and a legend. Drawn
// with OpenCV into a BGR image; the C API is afm_render_plots_png
// (plot_api.cpp, afm/render.h). Pictures read like the plan views (canvas.h): white ground, dark
// ink, Hershey simplex text.
//
// Thread contract: pure functions of their arguments; reentrant.
#ifndef AFM_SRC_RENDER_PLOT_H
#define AFM_SRC_RENDER_PLOT_H

#include <opencv2/core.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace afm {
namespace render {

struct PlotSeries {
    std::string name;          // legend entry (empty: not listed)
    std::vector<double> x, y;  // same length; a non-finite y breaks the line
    cv::Scalar colour{-1, -1, -1, -1}; // BGR; negative: the palette's colour for the series' index
    int thickness = 2;
    bool markers = true;       // a small filled circle at every point
};

// Where the legend goes; kAuto: the corner of the plotting area whose box
// covers the fewest points of the series' lines (ties: top right first).
enum class LegendPlace { kTopRight, kBottomRight, kTopLeft, kBottomLeft, kNone, kAuto };

struct PlotSpec {
    std::string title, xlabel, ylabel;
    std::vector<PlotSeries> series;
    // Axis ranges; NaN (the default) extends the data's range to round tick
    // values. A fixed range is used exactly.
    double xmin = NAN, xmax = NAN, ymin = NAN, ymax = NAN;
    bool log_y = false;        // logarithmic y axis (base 10); only positive y are drawn
    int width = 640, height = 420;
    LegendPlace legend = LegendPlace::kAuto;
};

// Where data land in a plot's pixels: the plotting area (inside the axes) and
// the ranges it spans. y grows upwards in data, downwards in pixels.
struct PlotFrame {
    cv::Rect area;
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1; // data ranges of the area (log10 of y when log_y)
    bool log_y = false;
    // Pixel position of data point (x, y), in sub-pixel precision.
    cv::Point2d px(double x, double y) const;
};

// The frame render_plot() draws into, without drawing.
PlotFrame plot_frame(const PlotSpec &spec);

// Renders the plot; throws afm::Error (AFM_EINVAL) on mismatched series
// lengths or an image smaller than 160 × 120.
cv::Mat render_plot(const PlotSpec &spec);

// Round tick values covering [lo, hi]: about `target` steps of 1, 2 or 5
// times a power of ten. With extend, *lo and *hi are widened to the
// outermost ticks.
std::vector<double> nice_ticks(double *lo, double *hi, int target, bool extend);

// The palette's i-th colour (BGR; ten distinct colours, then repeats).
cv::Scalar plot_colour(size_t i);

// Images one above the other on a white ground, centred, widest sets the width.
cv::Mat stack_vertical(const std::vector<cv::Mat> &images);

} // namespace render
} // namespace afm

#endif
