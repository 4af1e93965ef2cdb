// Line plots from C (afm/render.h): the plot helper of plot.h behind a
// plain struct.
#include "afm/render.h"

#include "common/internal.h"
#include "render/canvas.h"
#include "render/plot.h"

#include <cmath>
#include <vector>

using afm::fail;

namespace {

afm::render::LegendPlace place_of(int legend) {
    using afm::render::LegendPlace;
    switch (legend) {
    case AFM_PLOT_LEGEND_AUTO: return LegendPlace::kAuto;
    case AFM_PLOT_LEGEND_TOP_RIGHT: return LegendPlace::kTopRight;
    case AFM_PLOT_LEGEND_BOTTOM_RIGHT: return LegendPlace::kBottomRight;
    case AFM_PLOT_LEGEND_TOP_LEFT: return LegendPlace::kTopLeft;
    case AFM_PLOT_LEGEND_BOTTOM_LEFT: return LegendPlace::kBottomLeft;
    case AFM_PLOT_LEGEND_NONE: return LegendPlace::kNone;
    default: fail(AFM_EINVAL, "afm_render_plots_png: legend %d is not an afm_plot_legend_t", legend);
    }
}

afm::render::PlotSpec spec_of(const afm_plot_t &p) {
    afm::render::PlotSpec spec;
    spec.title = p.title ? p.title : "";
    spec.xlabel = p.xlabel ? p.xlabel : "";
    spec.ylabel = p.ylabel ? p.ylabel : "";
    spec.xmin = p.xmin, spec.xmax = p.xmax, spec.ymin = p.ymin, spec.ymax = p.ymax;
    spec.log_y = p.log_y != 0;
    spec.width = p.width;
    spec.height = p.height;
    spec.legend = place_of(p.legend);
    if (p.n_series > 0 && !p.series)
        fail(AFM_EINVAL, "afm_render_plots_png: %zu series but no array", p.n_series);
    for (size_t i = 0; i < p.n_series; ++i) {
        const afm_plot_series_t &s = p.series[i];
        if (s.n > 0 && (!s.x || !s.y))
            fail(AFM_EINVAL, "afm_render_plots_png: series %zu has %zu points but no x or y", i, s.n);
        if (s.thickness < 1 || s.thickness > 20)
            fail(AFM_EINVAL, "afm_render_plots_png: series %zu: thickness %d is not in [1, 20]", i, s.thickness);
        afm::render::PlotSeries out;
        out.name = s.name ? s.name : "";
        out.x.assign(s.x, s.x + s.n);
        out.y.assign(s.y, s.y + s.n);
        if (s.use_rgb)
            out.colour = cv::Scalar(s.rgb[2], s.rgb[1], s.rgb[0]); // BGR
        out.thickness = s.thickness;
        out.markers = s.markers != 0;
        spec.series.push_back(std::move(out));
    }
    return spec;
}

} // namespace

extern "C" {

void afm_plot_series_default(afm_plot_series_t *s) {
    if (!s)
        return;
    *s = afm_plot_series_t{};
    s->thickness = 2;
    s->markers = 1;
}

void afm_plot_default(afm_plot_t *p) {
    if (!p)
        return;
    *p = afm_plot_t{};
    p->xmin = p->xmax = p->ymin = p->ymax = NAN;
    p->width = 640;
    p->height = 420;
    p->legend = AFM_PLOT_LEGEND_AUTO;
}

void afm_plot_palette(size_t i, unsigned char rgb[3]) {
    if (!rgb)
        return;
    const cv::Scalar c = afm::render::plot_colour(i); // BGR
    rgb[0] = static_cast<unsigned char>(c[2]);
    rgb[1] = static_cast<unsigned char>(c[1]);
    rgb[2] = static_cast<unsigned char>(c[0]);
}

int afm_render_plots_png(const afm_plot_t *plots, size_t n, const char *path) {
    return afm::guard([&] {
        if (!plots || n == 0 || !path)
            fail(AFM_EINVAL, "afm_render_plots_png: NULL argument or no plot");
        std::vector<cv::Mat> images;
        for (size_t i = 0; i < n; ++i)
            images.push_back(afm::render::render_plot(spec_of(plots[i])));
        afm::render::write_png(n == 1 ? images[0] : afm::render::stack_vertical(images), path);
    });
}

} // extern "C"
