// afm-eval's pictures (eval.h), drawn with the plot helper of render/plot.h.
#include "eval.h"

#include "common/internal.h"
#include "render/canvas.h"
#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace afm_eval {

using afm::render::PlotSeries;
using afm::render::PlotSpec;

void plot_sweep(const std::string &affordance, const std::vector<SweepPoint> &points, const std::string &path) {
    PlotSpec spec;
    spec.title = affordance + ": F1 on the test rooms against the training imbalance";
    spec.xlabel = "log2(#negatives / #positives) of the training sample";
    spec.ylabel = "F1";
    spec.ymin = 0;
    spec.ymax = 1;
    spec.width = 720;
    spec.height = 460;
    std::vector<std::string> order;
    std::map<std::string, std::vector<const SweepPoint *>> by;
    for (const SweepPoint &p : points) {
        if (!by.count(p.learner))
            order.push_back(p.learner);
        by[p.learner].push_back(&p);
    }
    for (const std::string &l : order) {
        std::vector<const SweepPoint *> v = by[l];
        std::stable_sort(v.begin(), v.end(),
                         [](const SweepPoint *a, const SweepPoint *b) { return a->log2_ratio < b->log2_ratio; });
        PlotSeries s;
        s.name = l;
        for (const SweepPoint *p : v) {
            s.x.push_back(p->log2_ratio);
            s.y.push_back(p->counts.f1);
        }
        spec.series.push_back(std::move(s));
    }
    afm::render::write_png(afm::render::render_plot(spec), path);
}

void plot_curve(const std::string &affordance, const std::vector<CurveRow> &rows, const std::string &path) {
    PlotSpec f1;
    const std::string run = rows.empty() ? std::string()
                                         : afm::format(" (fold %d, C = %g)", rows.front().fold, rows.front().c);
    f1.title = affordance + ": S-SVM training curve" + run;
    f1.xlabel = "cutting-plane iteration";
    f1.ylabel = "F1 at threshold 0";
    f1.ymin = 0;
    f1.ymax = 1;
    f1.width = 720;
    f1.height = 380;
    PlotSeries tr, va, te, sel;
    tr.name = "training rooms";
    va.name = "validation rooms";
    te.name = "test rooms";
    sel.name = "selected iteration";
    for (PlotSeries *s : {&tr, &va, &te})
        s->markers = rows.size() <= 80;
    for (const CurveRow &r : rows) {
        tr.x.push_back(r.iteration);
        tr.y.push_back(r.train_f1);
        va.x.push_back(r.iteration);
        va.y.push_back(r.valid_f1);
        te.x.push_back(r.iteration);
        te.y.push_back(r.test_f1);
        if (r.selected) {
            sel.x.push_back(r.iteration);
            sel.y.push_back(r.valid_f1);
        }
    }
    sel.colour = cv::Scalar(0, 0, 0);
    sel.thickness = 1;
    f1.series = {tr, va, te, sel};

    PlotSpec obj;
    obj.title = "objective J, gap J - dual, QP slack (log scale; < 1e-9 not drawn)";
    obj.xlabel = "cutting-plane iteration";
    obj.ylabel = "value";
    obj.log_y = true;
    obj.width = 720;
    obj.height = 340;
    PlotSeries o, gp, x;
    o.name = "objective J";
    gp.name = "gap J - dual";
    x.name = "QP slack";
    o.markers = gp.markers = x.markers = rows.size() <= 80;
    o.colour = afm::render::plot_colour(3);
    gp.colour = afm::render::plot_colour(5);
    x.colour = afm::render::plot_colour(4);
    auto positive = [](double v) { return v > 1e-9 ? v : NAN; }; // rounding, not a value
    for (const CurveRow &r : rows) {
        o.x.push_back(r.iteration);
        o.y.push_back(positive(r.objective));
        gp.x.push_back(r.iteration);
        gp.y.push_back(positive(r.gap));
        x.x.push_back(r.iteration);
        x.y.push_back(positive(r.slack));
    }
    obj.series = {o, gp, x};
    if (!rows.empty()) {
        f1.xmin = obj.xmin = 0;
        f1.xmax = obj.xmax = std::max(1, rows.back().iteration);
    }
    afm::render::write_png(
        afm::render::stack_vertical({afm::render::render_plot(f1), afm::render::render_plot(obj)}), path);
}

} // namespace afm_eval
