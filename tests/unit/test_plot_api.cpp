// Line plots from C (afm_render_plots_png, afm/render.h): the picture is
// the plot helper's (render/plot.h) pixel for pixel, plots stack one above
// the other, the palette is the helper's, and bad plots are refused.
#include "afm/render.h"

#include "render/plot.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace {

std::string tmp_png(const char *leaf) { return "/tmp/afm-plot-api-" + std::to_string(getpid()) + "-" + leaf; }

} // namespace

TEST(PlotApi, DrawsWhatThePlotHelperDraws) {
    const double x[4] = {0, 1, 2, 3}, y[4] = {0.1, 0.7, NAN, 0.4};
    afm_plot_series_t s[2];
    afm_plot_series_default(&s[0]);
    afm_plot_series_default(&s[1]);
    s[0].name = "first";
    s[0].x = x, s[0].y = y, s[0].n = 4;
    s[1].x = x, s[1].y = y, s[1].n = 2; // unnamed: no legend entry
    s[1].use_rgb = 1, s[1].rgb[0] = 10, s[1].rgb[1] = 20, s[1].rgb[2] = 30;
    s[1].thickness = 3, s[1].markers = 0;
    afm_plot_t p;
    afm_plot_default(&p);
    p.title = "a title";
    p.xlabel = "x";
    p.ylabel = "y";
    p.ymin = 0, p.ymax = 1;
    p.series = s;
    p.n_series = 2;
    const std::string path = tmp_png("one.png");
    ASSERT_EQ(afm_render_plots_png(&p, 1, path.c_str()), AFM_OK) << afm_error_detail();

    afm::render::PlotSpec spec;
    spec.title = "a title", spec.xlabel = "x", spec.ylabel = "y";
    spec.ymin = 0, spec.ymax = 1;
    afm::render::PlotSeries a, b;
    a.name = "first", a.x.assign(x, x + 4), a.y.assign(y, y + 4);
    b.x.assign(x, x + 2), b.y.assign(y, y + 2), b.colour = cv::Scalar(30, 20, 10), b.thickness = 3, b.markers = false;
    spec.series = {a, b};
    const cv::Mat want = afm::render::render_plot(spec);
    const cv::Mat got = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_EQ(got.size(), want.size());
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0);

    // Two plots stack: the widest sets the width, the heights add up.
    afm_plot_t two[2] = {p, p};
    two[1].width = 500, two[1].height = 200, two[1].log_y = 1, two[1].ymin = NAN, two[1].ymax = NAN;
    ASSERT_EQ(afm_render_plots_png(two, 2, path.c_str()), AFM_OK) << afm_error_detail();
    const cv::Mat both = cv::imread(path, cv::IMREAD_COLOR);
    EXPECT_EQ(both.cols, 640);
    EXPECT_EQ(both.rows, 420 + 200);
    EXPECT_EQ(cv::norm(both(cv::Rect(0, 0, 640, 420)), want, cv::NORM_INF), 0.0);
    std::remove(path.c_str());
}

TEST(PlotApi, ThePaletteIsTheHelpers) {
    for (size_t i = 0; i < 12; ++i) {
        unsigned char rgb[3];
        afm_plot_palette(i, rgb);
        const cv::Scalar bgr = afm::render::plot_colour(i);
        EXPECT_EQ(rgb[0], bgr[2]);
        EXPECT_EQ(rgb[1], bgr[1]);
        EXPECT_EQ(rgb[2], bgr[0]);
    }
}

TEST(PlotApi, BadPlotsAreRefused) {
    const double x[2] = {0, 1};
    afm_plot_series_t s;
    afm_plot_series_default(&s);
    s.x = x, s.y = x, s.n = 2;
    afm_plot_t p;
    afm_plot_default(&p);
    p.series = &s;
    p.n_series = 1;
    const std::string path = tmp_png("bad.png");
    EXPECT_EQ(afm_render_plots_png(&p, 0, path.c_str()), AFM_EINVAL);
    EXPECT_EQ(afm_render_plots_png(nullptr, 1, path.c_str()), AFM_EINVAL);
    s.thickness = 0;
    EXPECT_EQ(afm_render_plots_png(&p, 1, path.c_str()), AFM_EINVAL);
    s.thickness = 2;
    s.y = nullptr;
    EXPECT_EQ(afm_render_plots_png(&p, 1, path.c_str()), AFM_EINVAL);
    s.y = x;
    p.legend = 9;
    EXPECT_EQ(afm_render_plots_png(&p, 1, path.c_str()), AFM_EINVAL);
    p.legend = AFM_PLOT_LEGEND_NONE;
    p.width = 100;
    EXPECT_EQ(afm_render_plots_png(&p, 1, path.c_str()), AFM_EINVAL);
    p.width = 640;
    EXPECT_EQ(afm_render_plots_png(&p, 1, "/nonexistent-dir/plot.png"), AFM_EIO);
    EXPECT_EQ(access(path.c_str(), F_OK), -1); // nothing written on failure
}
