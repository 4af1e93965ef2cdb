// afm-eval's pictures (eval.h), drawn with afm_render_plots_png.
#include "eval.h"

#include "afm/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace afm_eval {

namespace {

// A series' points, kept alive for the afm_plot_series_t that points at them.
struct Line {
    std::string name;
    std::vector<double> x, y;
    afm_plot_series_t s;
    Line() { afm_plot_series_default(&s); }
    const afm_plot_series_t &series() {
        s.name = name.c_str();
        s.x = x.data();
        s.y = y.data();
        s.n = x.size();
        return s;
    }
};

void colour(Line &l, const unsigned char rgb[3]) {
    l.s.use_rgb = 1;
    std::copy(rgb, rgb + 3, l.s.rgb);
}

void palette(Line &l, size_t i) {
    unsigned char rgb[3];
    afm_plot_palette(i, rgb);
    colour(l, rgb);
}

std::vector<afm_plot_series_t> series_of(std::vector<Line> &lines) {
    std::vector<afm_plot_series_t> out;
    for (Line &l : lines)
        out.push_back(l.series());
    return out;
}

void write(const afm_plot_t *plots, size_t n, const std::string &path) {
    if (afm_render_plots_png(plots, n, path.c_str()) != AFM_OK)
        throw std::runtime_error(afm_error_detail());
}

} // namespace

void plot_sweep(const std::string &affordance, const std::vector<SweepPoint> &points, const std::string &path) {
    std::vector<std::string> order;
    std::map<std::string, std::vector<const SweepPoint *>> by;
    for (const SweepPoint &p : points) {
        if (!by.count(p.learner))
            order.push_back(p.learner);
        by[p.learner].push_back(&p);
    }
    std::vector<Line> lines(order.size());
    for (size_t i = 0; i < order.size(); ++i) {
        std::vector<const SweepPoint *> v = by[order[i]];
        std::stable_sort(v.begin(), v.end(),
                         [](const SweepPoint *a, const SweepPoint *b) { return a->log2_ratio < b->log2_ratio; });
        lines[i].name = order[i];
        for (const SweepPoint *p : v) {
            lines[i].x.push_back(p->log2_ratio);
            lines[i].y.push_back(p->counts.f1);
        }
    }
    const std::vector<afm_plot_series_t> series = series_of(lines);
    const std::string title = affordance + ": F1 on the test rooms against the training imbalance";
    afm_plot_t spec;
    afm_plot_default(&spec);
    spec.title = title.c_str();
    spec.xlabel = "log2(#negatives / #positives) of the training sample";
    spec.ylabel = "F1";
    spec.ymin = 0;
    spec.ymax = 1;
    spec.width = 720;
    spec.height = 460;
    spec.series = series.data();
    spec.n_series = series.size();
    write(&spec, 1, path);
}

void plot_curve(const std::string &affordance, const std::vector<CurveRow> &rows, const std::string &path) {
    char run[64] = "";
    if (!rows.empty())
        std::snprintf(run, sizeof run, " (fold %d, C = %g)", rows.front().fold, rows.front().c);
    const std::string title = affordance + ": S-SVM training curve" + run;
    std::vector<Line> f1(4);
    f1[0].name = "training rooms";
    f1[1].name = "validation rooms";
    f1[2].name = "test rooms";
    f1[3].name = "selected iteration";
    for (size_t i = 0; i < 3; ++i)
        f1[i].s.markers = rows.size() <= 80;
    for (const CurveRow &r : rows) {
        const double v[3] = {r.train_f1, r.valid_f1, r.test_f1};
        for (size_t i = 0; i < 3; ++i) {
            f1[i].x.push_back(r.iteration);
            f1[i].y.push_back(v[i]);
        }
        if (r.selected) {
            f1[3].x.push_back(r.iteration);
            f1[3].y.push_back(r.valid_f1);
        }
    }
    const unsigned char black[3] = {0, 0, 0};
    colour(f1[3], black);
    f1[3].s.thickness = 1;

    std::vector<Line> obj(3);
    obj[0].name = "objective J";
    obj[1].name = "gap J - dual";
    obj[2].name = "QP slack";
    palette(obj[0], 3);
    palette(obj[1], 5);
    palette(obj[2], 4);
    auto positive = [](double v) { return v > 1e-9 ? v : NAN; }; // rounding, not a value
    for (const CurveRow &r : rows) {
        const double v[3] = {r.objective, r.gap, r.slack};
        for (size_t i = 0; i < 3; ++i) {
            obj[i].s.markers = rows.size() <= 80;
            obj[i].x.push_back(r.iteration);
            obj[i].y.push_back(positive(v[i]));
        }
    }
    const std::vector<afm_plot_series_t> s1 = series_of(f1), s2 = series_of(obj);
    afm_plot_t plots[2];
    afm_plot_default(&plots[0]);
    afm_plot_default(&plots[1]);
    plots[0].title = title.c_str();
    plots[0].xlabel = "cutting-plane iteration";
    plots[0].ylabel = "F1 at threshold 0";
    plots[0].ymin = 0;
    plots[0].ymax = 1;
    plots[0].width = 720;
    plots[0].height = 380;
    plots[0].series = s1.data();
    plots[0].n_series = s1.size();
    plots[1].title = "objective J, gap J - dual, QP slack (log scale; < 1e-9 not drawn)";
    plots[1].xlabel = "cutting-plane iteration";
    plots[1].ylabel = "value";
    plots[1].log_y = 1;
    plots[1].width = 720;
    plots[1].height = 340;
    plots[1].series = s2.data();
    plots[1].n_series = s2.size();
    if (!rows.empty()) {
        plots[0].xmin = plots[1].xmin = 0;
        plots[0].xmax = plots[1].xmax = std::max(1, rows.back().iteration);
    }
    write(plots, 2, path);
}

} // namespace afm_eval
