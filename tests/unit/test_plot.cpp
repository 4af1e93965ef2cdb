// The plot helper (render/plot.h): plots encode to PNGs of the requested
// size that decode again; a series' line passes through the pixels its data
// map to; ticks are round numbers covering the range; bad input is refused.
#include "render/plot.h"

#include "common/internal.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <vector>

using afm::render::PlotFrame;
using afm::render::PlotSeries;
using afm::render::PlotSpec;

namespace {

// Distance of a pixel's colour to c (max over channels).
int colour_distance(const cv::Vec3b &p, const cv::Scalar &c) {
    int d = 0;
    for (int k = 0; k < 3; ++k)
        d = std::max(d, std::abs(static_cast<int>(p[k]) - static_cast<int>(c[k])));
    return d;
}

// True when the pixel nearest (x, y), or one of its 8 neighbours, has colour c.
bool has_colour_near(const cv::Mat &img, cv::Point2d at, const cv::Scalar &c) {
    const int x = static_cast<int>(std::lround(at.x)), y = static_cast<int>(std::lround(at.y));
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            if (colour_distance(img.at<cv::Vec3b>(y + dy, x + dx), c) <= 2)
                return true;
    return false;
}

PlotSpec two_point_plot(const cv::Scalar &colour) {
    PlotSpec spec;
    spec.title = "test";
    spec.xlabel = "x";
    spec.ylabel = "y";
    spec.xmin = 0;
    spec.xmax = 10;
    spec.ymin = 0;
    spec.ymax = 1;
    spec.width = 500;
    spec.height = 300;
    spec.legend = afm::render::LegendPlace::kNone;
    PlotSeries s;
    s.name = "line";
    s.x = {2, 8};
    s.y = {0.2, 0.9};
    s.colour = colour;
    s.markers = false;
    spec.series.push_back(s);
    return spec;
}

} // namespace

TEST(Plot, EncodesToAPngOfTheRequestedSize) {
    PlotSpec spec = two_point_plot(cv::Scalar(200, 30, 10));
    spec.legend = afm::render::LegendPlace::kTopRight;
    const cv::Mat img = afm::render::render_plot(spec);
    ASSERT_EQ(img.type(), CV_8UC3);
    std::vector<uchar> png;
    ASSERT_TRUE(cv::imencode(".png", img, png));
    const cv::Mat back = cv::imdecode(png, cv::IMREAD_COLOR);
    ASSERT_FALSE(back.empty());
    EXPECT_EQ(back.cols, 500);
    EXPECT_EQ(back.rows, 300);
    // PNG is lossless: the decoded image is the rendered one.
    EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
}

TEST(Plot, LineBetweenTwoPointsPassesThroughTheExpectedPixels) {
    const cv::Scalar colour(200, 30, 10);
    const PlotSpec spec = two_point_plot(colour);
    const cv::Mat img = afm::render::render_plot(spec);
    const PlotFrame f = afm::render::plot_frame(spec);
    // The fixed ranges map the area's corners exactly.
    EXPECT_NEAR(f.px(0, 0).x, f.area.x, 1e-9);
    EXPECT_NEAR(f.px(0, 0).y, f.area.y + f.area.height - 1, 1e-9);
    EXPECT_NEAR(f.px(10, 1).x, f.area.x + f.area.width - 1, 1e-9);
    EXPECT_NEAR(f.px(10, 1).y, f.area.y, 1e-9);
    ASSERT_GT(f.area.width, 300);
    ASSERT_GT(f.area.height, 150);
    // Points along the segment from (2, 0.2) to (8, 0.9), ends included.
    for (double t : {0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0}) {
        const double x = 2 + 6 * t, y = 0.2 + 0.7 * t;
        EXPECT_TRUE(has_colour_near(img, f.px(x, y), colour)) << "t = " << t;
    }
    // And not elsewhere: off the line (same x, y well away) is background.
    for (double t : {0.25, 0.5, 0.75}) {
        const double x = 2 + 6 * t, y = 0.2 + 0.7 * t;
        EXPECT_FALSE(has_colour_near(img, f.px(x, y + 0.3), colour)) << "t = " << t;
        EXPECT_FALSE(has_colour_near(img, f.px(x, y - 0.15), colour)) << "t = " << t;
    }
    // Beyond the ends the line does not continue.
    EXPECT_FALSE(has_colour_near(img, f.px(1, 0.2 - 0.7 / 6), colour));
    EXPECT_FALSE(has_colour_near(img, f.px(9, 0.9 + 0.7 / 6), colour));
    // The frame is drawn just outside the area, in dark ink.
    const cv::Vec3b frame = img.at<cv::Vec3b>(f.area.y + f.area.height / 2, f.area.x - 1);
    EXPECT_LT(frame[0], 80);
}

TEST(Plot, AutomaticRangesCoverTheDataWithRoundTicks) {
    PlotSpec spec;
    PlotSeries s;
    s.x = {0.3, 7.2};
    s.y = {-0.13, 0.61};
    spec.series.push_back(s);
    const PlotFrame f = afm::render::plot_frame(spec);
    EXPECT_LE(f.x0, 0.3);
    EXPECT_GE(f.x1, 7.2);
    EXPECT_LE(f.y0, -0.13);
    EXPECT_GE(f.y1, 0.61);
    // The data sit inside the area.
    const cv::Point2d a = f.px(0.3, -0.13), b = f.px(7.2, 0.61);
    EXPECT_TRUE(f.area.contains(cv::Point(static_cast<int>(a.x), static_cast<int>(a.y))));
    EXPECT_TRUE(f.area.contains(cv::Point(static_cast<int>(b.x), static_cast<int>(b.y))));

    double lo = 0.3, hi = 7.2;
    const std::vector<double> t = afm::render::nice_ticks(&lo, &hi, 8, true);
    ASSERT_GE(t.size(), 2u);
    EXPECT_DOUBLE_EQ(lo, 0.0);
    EXPECT_DOUBLE_EQ(hi, 8.0);
    EXPECT_DOUBLE_EQ(t.front(), 0.0);
    EXPECT_DOUBLE_EQ(t.back(), 8.0);
    for (size_t i = 1; i < t.size(); ++i)
        EXPECT_NEAR(t[i] - t[i - 1], 1.0, 1e-12);
    lo = 0;
    hi = 1;
    const std::vector<double> u = afm::render::nice_ticks(&lo, &hi, 5, false);
    EXPECT_EQ(u.size(), 6u); // 0, 0.2, …, 1
}

TEST(Plot, LogAxisPlacesDecadesEvenly) {
    PlotSpec spec;
    spec.log_y = true;
    PlotSeries s;
    s.x = {0, 1, 2};
    s.y = {1e-3, 0.0, 10}; // a zero is not drawable on a log axis and is skipped
    spec.series.push_back(s);
    const PlotFrame f = afm::render::plot_frame(spec);
    EXPECT_DOUBLE_EQ(f.y0, -3);
    EXPECT_DOUBLE_EQ(f.y1, 1);
    const double y1 = f.px(0, 1e-3).y, y2 = f.px(0, 1e-2).y, y3 = f.px(0, 1e-1).y;
    EXPECT_NEAR(y1 - y2, y2 - y3, 1e-9);
    EXPECT_NO_THROW(afm::render::render_plot(spec));
}

TEST(Plot, RefusesMismatchedSeriesAndTinyImages) {
    PlotSpec spec;
    PlotSeries s;
    s.x = {1, 2, 3};
    s.y = {1, 2};
    spec.series.push_back(s);
    EXPECT_THROW(afm::render::render_plot(spec), afm::Error);
    spec.series.clear();
    spec.width = 100;
    EXPECT_THROW(afm::render::render_plot(spec), afm::Error);
}

TEST(Plot, StackedImagesKeepTheirPixels) {
    cv::Mat a(20, 30, CV_8UC3, cv::Scalar(1, 2, 3)), b(10, 50, CV_8UC3, cv::Scalar(4, 5, 6));
    const cv::Mat s = afm::render::stack_vertical({a, b});
    EXPECT_EQ(s.cols, 50);
    EXPECT_EQ(s.rows, 30);
    EXPECT_EQ(s.at<cv::Vec3b>(5, 25), cv::Vec3b(1, 2, 3));
    EXPECT_EQ(s.at<cv::Vec3b>(25, 0), cv::Vec3b(4, 5, 6));
    EXPECT_EQ(s.at<cv::Vec3b>(5, 0), cv::Vec3b(255, 255, 255));
}

TEST(Plot, AutomaticLegendAvoidsTheData) {
    // A line along the whole top of the area and one along the right half
    // of its bottom: the legend belongs in the bottom left, the only free
    // corner.
    PlotSpec spec;
    spec.xmin = 0;
    spec.xmax = 10;
    spec.ymin = 0;
    spec.ymax = 1;
    PlotSeries s;
    s.name = "a long legend entry";
    s.x = {0, 10};
    s.y = {0.95, 0.95};
    s.colour = cv::Scalar(10, 200, 10);
    spec.series.push_back(s);
    PlotSeries low;
    low.x = {5, 10};
    low.y = {0.03, 0.03};
    spec.series.push_back(low);
    const cv::Mat img = afm::render::render_plot(spec);
    const PlotFrame f = afm::render::plot_frame(spec);
    // The legend's box border (dark ink) runs 8 px inside the area's
    // bottom-left corner; the top-left corner shows the line instead.
    const cv::Vec3b bl = img.at<cv::Vec3b>(f.area.y + f.area.height - 9, f.area.x + 20);
    EXPECT_LT(bl[0], 80) << "no legend border at the bottom left";
    EXPECT_TRUE(has_colour_near(img, f.px(1, 0.95), s.colour));
}

TEST(Plot, TicksAreWholeStepsOfOneTwoOrFive) {
    for (double hi : {7.0, 19.0, 0.37, 1234.0}) {
        double lo = 0, h = hi;
        const std::vector<double> t = afm::render::nice_ticks(&lo, &h, 8, true);
        ASSERT_GE(t.size(), 2u) << hi;
        const double step = t[1] - t[0];
        const double mag = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
        const double m = step / mag;
        EXPECT_TRUE(std::fabs(m - 1) < 1e-9 || std::fabs(m - 2) < 1e-9 || std::fabs(m - 5) < 1e-9) << hi << ": " << step;
        EXPECT_GE(h, hi);
    }
}
