// Parametric furniture as boxes and cylinders. Dimension ranges follow
// common furniture standards (desks 0.70–0.76 m, counters 0.85–0.95 m) and
// were tuned so that afm's built-in skeletons fit (docs/synth.md): seats
// 0.40–0.49 m high put a sitting template's hips (0.41–0.44 m below its
// torso) on the seat at one of the pose grid's torso levels.
#include "synth/builder.h"

#include <algorithm>
#include <cmath>

namespace afm {
namespace synth {

namespace {
constexpr double kThin = 0.03; // parts thinner than this are "thin" for the sensor (scan.cpp)
} // namespace

SeatDims draw_office_chair(Rng &rng, bool wide) {
    SeatDims d;
    d.depth = rng.uniform(0.44, 0.48);
    d.width = rng.uniform(0.46, 0.52);
    d.top = wide ? rng.uniform(0.36, 0.52) : rng.uniform(0.42, 0.47);
    d.backrest = 1;
    d.armrests = rng.chance(0.5);
    return d;
}

SeatDims draw_plain_chair(Rng &rng, bool wide) {
    SeatDims d;
    d.depth = rng.uniform(0.40, 0.45);
    d.width = rng.uniform(0.40, 0.46);
    d.top = wide ? rng.uniform(0.36, 0.52) : rng.uniform(0.43, 0.47);
    d.backrest = 1;
    d.armrests = 0;
    return d;
}

int build_office_chair(Builder &b, Rng &rng, const Pose2 &pose, int group, const SeatDims &d) {
    const double foot = 0.30; // radius of the five-star base
    const int it = b.item(AFM_ITEM_OFFICE_CHAIR, pose, d.depth + 0.08, std::max(d.width + 0.14, 2 * foot), group);
    Item &c = b.at(it);
    c.pub.surface_z = d.top;
    c.pub.backrest = 1;
    c.pub.armrests = d.armrests;
    c.seat_x0 = -d.depth / 2;
    c.seat_x1 = d.depth / 2;
    c.seat_w = d.width;
    b.box(it, 0, 0, d.top - 0.07, d.top, d.depth, d.width);
    b.cyl(it, 0, 0, 0.10, d.top - 0.07, 0.025);
    const double spin = rng.uniform(0, 2 * M_PI / 5);
    for (int k = 0; k < 5; ++k) {
        const double a = spin + k * 2 * M_PI / 5, ca = std::cos(a), sa = std::sin(a);
        b.box(it, ca * foot / 2, sa * foot / 2, 0.05, 0.10, foot, 0.05, a);
        b.cyl(it, ca * (foot - 0.02), sa * (foot - 0.02), 0.0, 0.05, 0.02);
    }
    const double back_h = rng.uniform(0.40, 0.50);
    b.box(it, -d.depth / 2 - 0.02, 0, d.top - 0.04, d.top + 0.14, 0.03, 0.06);
    b.box(it, -d.depth / 2 - 0.03, 0, d.top + 0.14, d.top + 0.14 + back_h, 0.04, d.width - 0.04);
    if (d.armrests)
        for (int s = -1; s <= 1; s += 2) {
            const double y = s * (d.width / 2 + 0.04);
            b.box(it, -d.depth / 2 + 0.10, y, d.top - 0.05, d.top + 0.18, 0.03, 0.03);
            b.box(it, -d.depth / 2 + 0.13, y, d.top + 0.18, d.top + 0.21, 0.24, 0.06);
        }
    return it;
}

int build_plain_chair(Builder &b, const Pose2 &pose, int group, const SeatDims &d) {
    const int it = b.item(AFM_ITEM_CHAIR, pose, d.depth + 0.03, d.width, group);
    Item &c = b.at(it);
    c.pub.surface_z = d.top;
    c.pub.backrest = 1;
    c.seat_x0 = -d.depth / 2;
    c.seat_x1 = d.depth / 2;
    c.seat_w = d.width;
    b.box(it, 0, 0, d.top - 0.04, d.top, d.depth, d.width);
    const double lx = d.depth / 2 - 0.03, ly = d.width / 2 - 0.03;
    for (int sx = -1; sx <= 1; sx += 2)
        for (int sy = -1; sy <= 1; sy += 2)
            b.box(it, sx * lx, sy * ly, 0, d.top - 0.04, kThin, kThin);
    for (int sy = -1; sy <= 1; sy += 2)
        b.box(it, -d.depth / 2 - 0.01, sy * ly, d.top, d.top + 0.42, 0.025, 0.03);
    b.box(it, -d.depth / 2 - 0.01, 0, d.top + 0.20, d.top + 0.40, 0.02, d.width - 0.06);
    return it;
}

int build_stool(Builder &b, Rng &rng, const Pose2 &pose, int group, double seat_top) {
    const double r = rng.uniform(0.16, 0.19), base = rng.uniform(0.19, 0.22);
    const int it = b.item(AFM_ITEM_STOOL, pose, 2 * base, 2 * base, group);
    Item &s = b.at(it);
    s.pub.surface_z = seat_top;
    s.seat_x0 = -r * 0.7;
    s.seat_x1 = r * 0.7;
    s.seat_w = 1.4 * r;
    b.cyl(it, 0, 0, seat_top - 0.05, seat_top, r);
    b.cyl(it, 0, 0, 0.03, seat_top - 0.05, 0.025);
    b.cyl(it, 0, 0, 0, 0.03, base);
    return it;
}

int build_sofa(Builder &b, Rng &rng, const Pose2 &pose, int group, int seats, double depth, double width_hint) {
    // width_hint is the inner seat width per seat; depth the footprint depth.
    const int arms = seats == 1 ? rng.chance(0.85) : rng.chance(0.7);
    const double aw = arms ? rng.uniform(0.12, seats == 1 ? 0.16 : 0.20) : 0.0;
    const double inner = seats * width_hint, width = inner + 2 * aw;
    const double top = rng.uniform(0.40, 0.46), tb = rng.uniform(0.18, 0.22);
    const double back_top = rng.uniform(0.70, 0.78), arm_top = std::min(top + rng.uniform(0.14, 0.20), 0.65);
    const int it = b.item(seats == 1 ? AFM_ITEM_ARMCHAIR : AFM_ITEM_SOFA, pose, depth, width, group);
    Item &s = b.at(it);
    s.pub.surface_z = top;
    s.pub.backrest = 1;
    s.pub.armrests = arms;
    s.seat_x0 = -depth / 2 + tb;
    s.seat_x1 = depth / 2;
    s.seat_w = inner;
    const double leg = 0.07;
    b.box(it, tb / 2, 0, leg, top, depth - tb, inner);
    b.box(it, -depth / 2 + tb / 2, 0, leg, back_top, tb, width);
    if (arms)
        for (int sy = -1; sy <= 1; sy += 2)
            b.box(it, tb / 2, sy * (inner / 2 + aw / 2), leg, arm_top, depth - tb, aw);
    for (int sx = -1; sx <= 1; sx += 2)
        for (int sy = -1; sy <= 1; sy += 2)
            b.cyl(it, sx * (depth / 2 - 0.05), sy * (width / 2 - 0.05), 0, leg, 0.02);
    return it;
}

int build_tv_unit(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d) {
    const double h = rng.uniform(0.42, 0.55);
    const int it = b.item(AFM_ITEM_TV_UNIT, pose, d.depth, d.width, group);
    b.at(it).pub.surface_z = h;
    b.box(it, 0, 0, 0.05, h, d.depth, d.width);
    b.box(it, 0, 0, 0, 0.05, d.depth - 0.06, d.width - 0.06);
    const double tw = std::min(d.width - 0.1, rng.uniform(0.9, 1.3)), th = tw * 0.58;
    const double bottom = h + rng.uniform(0.06, 0.10);
    b.box(it, -0.02, 0, h, h + 0.02, 0.22, 0.36);
    b.box(it, -0.06, 0, h + 0.02, bottom + 0.1, 0.04, 0.08);
    b.box(it, -0.03, 0, bottom, bottom + th, 0.05, tw);
    b.box(it, 0.0 + 0.005, 0, bottom + 0.01, bottom + th - 0.01, 0.012, tw - 0.02, 0, 1);
    return it;
}

int build_shelf(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d) {
    const double h = rng.uniform(1.6, 2.0), t = 0.02;
    const int boards = rng.range(3, 5);
    const int it = b.item(AFM_ITEM_SHELF, pose, d.depth, d.width, group);
    for (int sy = -1; sy <= 1; sy += 2)
        b.box(it, 0, sy * (d.width / 2 - t / 2), 0, h, d.depth, t);
    b.box(it, -d.depth / 2 + 0.005, 0, 0, h, 0.01, d.width - 2 * t);
    b.box(it, 0.005, 0, 0, 0.08, d.depth - 0.01, d.width - 2 * t);
    const double step = (h - 0.08) / boards;
    for (int k = 0; k <= boards; ++k) {
        const double z = 0.08 + k * step;
        if (k > 0)
            b.box(it, 0.005, 0, z - t, z, d.depth - 0.01, d.width - 2 * t);
        if (k == boards)
            break;
        // Rows of books: blocks of various width and height on each board.
        double y = -d.width / 2 + t + 0.01;
        while (y < d.width / 2 - t - 0.12) {
            const double w = rng.uniform(0.10, 0.40), bh = std::min(rng.uniform(0.16, 0.30), step - t - 0.03);
            const double bd = std::min(rng.uniform(0.15, 0.25), d.depth - 0.04);
            if (y + w > d.width / 2 - t - 0.01)
                break;
            if (rng.chance(0.75))
                b.box(it, -d.depth / 2 + 0.015 + bd / 2, y + w / 2, z, z + bh, bd, w);
            y += w + rng.uniform(0.01, 0.12);
        }
    }
    return it;
}

int build_cabinet(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d) {
    const double h = rng.uniform(0.70, 1.30);
    const int it = b.item(AFM_ITEM_CABINET, pose, d.depth, d.width, group);
    b.at(it).pub.surface_z = h;
    b.box(it, 0, 0, 0.02, h, d.depth, d.width);
    b.box(it, -0.01, 0, 0, 0.02, d.depth - 0.04, d.width - 0.04);
    if (h < 1.1)
        scatter_clutter(b, rng, it, group, -d.depth / 2 + 0.05, d.depth / 2 - 0.05, -d.width / 2 + 0.05,
                        d.width / 2 - 0.05, h, 2);
    return it;
}

int build_rack(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d) {
    const double h = rng.uniform(1.8, 2.0), post = 0.03;
    const int levels = rng.range(4, 5);
    const int it = b.item(AFM_ITEM_RACK, pose, d.depth, d.width, group);
    for (int sx = -1; sx <= 1; sx += 2)
        for (int sy = -1; sy <= 1; sy += 2)
            b.box(it, sx * (d.depth / 2 - post / 2), sy * (d.width / 2 - post / 2), 0, h, post, post);
    const double step = (h - 0.12) / (levels - 1);
    for (int k = 0; k < levels; ++k) {
        const double z = 0.12 + k * step;
        b.box(it, 0, 0, z - 0.02, z, d.depth - 2 * post, d.width - 2 * post);
        if (k == levels - 1)
            break;
        double y = -d.width / 2 + post + 0.02;
        while (y < d.width / 2 - post - 0.15) {
            const double w = rng.uniform(0.15, 0.45), bh = std::min(rng.uniform(0.10, 0.35), step - 0.06);
            const double bd = rng.uniform(0.2, d.depth - 2 * post - 0.02);
            if (y + w > d.width / 2 - post - 0.01)
                break;
            if (rng.chance(0.7))
                b.box(it, rng.uniform(-0.02, 0.02), y + w / 2, z, z + bh, bd, w);
            y += w + rng.uniform(0.02, 0.15);
        }
    }
    return it;
}

int build_table(Builder &b, Rng &rng, afm_item_kind_t kind, const Pose2 &pose, int group, const Box2 &d,
                double top) {
    const int it = b.item(kind, pose, d.depth, d.width, group);
    b.at(it).pub.surface_z = top;
    const double thick = kind == AFM_ITEM_WORKBENCH ? rng.uniform(0.04, 0.06) : rng.uniform(0.025, 0.04);
    b.box(it, 0, 0, top - thick, top, d.depth, d.width);
    const double leg = kind == AFM_ITEM_WORKBENCH ? 0.07 : kind == AFM_ITEM_COFFEE_TABLE ? 0.04 : 0.05;
    const double lx = d.depth / 2 - leg / 2 - 0.03, ly = d.width / 2 - leg / 2 - 0.03;
    const bool panels = kind == AFM_ITEM_DESK && rng.chance(0.5);
    if (panels) {
        // Side panels instead of legs, and often a modesty panel at the back.
        for (int sy = -1; sy <= 1; sy += 2)
            b.box(it, 0, sy * (d.width / 2 - 0.02), 0, top - thick, d.depth - 0.02, 0.025);
        if (rng.chance(0.6))
            b.box(it, -d.depth / 2 + 0.06, 0, 0.30, top - thick, 0.02, d.width - 0.07);
    } else {
        for (int sx = -1; sx <= 1; sx += 2)
            for (int sy = -1; sy <= 1; sy += 2)
                b.box(it, sx * lx, sy * ly, 0, top - thick, leg, leg);
    }
    if (kind == AFM_ITEM_WORKBENCH) {
        b.box(it, 0, 0, 0.18, 0.20, d.depth - 0.10, d.width - 0.16);
        if (rng.chance(0.6)) // pegboard behind the top
            b.box(it, -d.depth / 2 + 0.01, 0, top, top + 0.75, 0.02, d.width);
    }
    if (kind == AFM_ITEM_COFFEE_TABLE && rng.chance(0.4))
        b.box(it, 0, 0, 0.10, 0.12, d.depth - 0.08, d.width - 0.08);
    return it;
}

int build_counter(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d, double top, double overhang,
                  int upper_cabinets) {
    const int it = b.item(AFM_ITEM_COUNTER, pose, d.depth, d.width, group);
    Item &c = b.at(it);
    c.pub.surface_z = top;
    c.stand_front = 1;
    c.stand_y0 = -d.width / 2;
    c.stand_y1 = d.width / 2;
    const double slab = 0.04, front = d.depth / 2 - 0.03, back = -d.depth / 2 + overhang;
    b.box(it, 0, 0, top - slab, top, d.depth, d.width);
    b.box(it, (front + back) / 2, 0, 0.10, top - slab, front - back, d.width - 0.01);
    b.box(it, (front - 0.07 + back) / 2, 0, 0, 0.10, front - 0.07 - back, d.width - 0.04);
    if (upper_cabinets)
        b.box(it, -d.depth / 2 + 0.175, 0, 1.45, rng.uniform(2.05, 2.2), 0.35, d.width);
    return it;
}

int build_monitor(Builder &b, Rng &rng, const Pose2 &pose, int group, double on_z, int on_item) {
    const double w = rng.uniform(0.48, 0.62), h = rng.uniform(0.30, 0.38), bottom = on_z + rng.uniform(0.10, 0.15);
    const int it = b.item(AFM_ITEM_MONITOR, pose, 0.22, w, group);
    b.at(it).pub.on_item = on_item;
    b.box(it, 0, 0, on_z, on_z + 0.015, 0.20, 0.22);
    b.box(it, -0.05, 0, on_z + 0.015, bottom + 0.05, 0.03, 0.05);
    b.box(it, -0.02, 0, bottom, bottom + h, 0.03, w);
    // The screen: glossy, so the sensor sees little of it (§3.4.1.2).
    b.box(it, 0.001, 0, bottom + 0.01, bottom + h - 0.01, 0.012, w - 0.02, 0, 1);
    return it;
}

int build_keyboard(Builder &b, const Pose2 &pose, int group, double on_z, int on_item) {
    const int it = b.item(AFM_ITEM_KEYBOARD, pose, 0.15, 0.44, group);
    b.at(it).pub.on_item = on_item;
    b.box(it, 0, 0, on_z, on_z + 0.025, 0.15, 0.44);
    return it;
}

int build_clutter(Builder &b, Rng &rng, const Pose2 &pose, int group, double on_z, int on_item) {
    const int what = rng.range(0, 3);
    int it;
    switch (what) {
    case 0: { // cup
        const double r = rng.uniform(0.035, 0.045);
        it = b.item(AFM_ITEM_CLUTTER, pose, 2 * r, 2 * r, group);
        b.cyl(it, 0, 0, on_z, on_z + rng.uniform(0.08, 0.11), r);
        break;
    }
    case 1: { // book or a stack of them
        const double l = rng.uniform(0.15, 0.22), w = rng.uniform(0.20, 0.30);
        it = b.item(AFM_ITEM_CLUTTER, pose, l, w, group);
        b.box(it, 0, 0, on_z, on_z + rng.range(1, 4) * 0.03, l, w);
        break;
    }
    case 2: { // bottle
        const double r = rng.uniform(0.03, 0.04);
        it = b.item(AFM_ITEM_CLUTTER, pose, 2 * r, 2 * r, group);
        b.cyl(it, 0, 0, on_z, on_z + rng.uniform(0.2, 0.3), r);
        break;
    }
    default: { // box
        const double l = rng.uniform(0.10, 0.35), w = rng.uniform(0.10, 0.35);
        it = b.item(AFM_ITEM_CLUTTER, pose, l, w, group);
        b.box(it, 0, 0, on_z, on_z + rng.uniform(0.05, 0.25), l, w);
        break;
    }
    }
    b.at(it).pub.on_item = on_item;
    return it;
}

int build_floor_clutter(Builder &b, Rng &rng, const Pose2 &pose, int group) {
    int it;
    if (rng.chance(0.6)) { // bin
        const double r = rng.uniform(0.12, 0.18);
        it = b.item(AFM_ITEM_BIN, pose, 2 * r, 2 * r, group);
        b.cyl(it, 0, 0, 0, rng.uniform(0.30, 0.45), r);
    } else { // bag
        const double l = rng.uniform(0.18, 0.30), w = rng.uniform(0.30, 0.45);
        it = b.item(AFM_ITEM_BIN, pose, l, w, group);
        b.box(it, 0, 0, 0, rng.uniform(0.30, 0.45), l, w);
    }
    return it;
}

void scatter_clutter(Builder &b, Rng &rng, int on_item, int group, double x0, double x1, double y0, double y1,
                     double z, int tries) {
    const Pose2 base = b.pose_of(on_item);
    for (int k = 0; k < tries; ++k) {
        const Pose2 p = base.child(rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(-0.5, 0.5));
        const Builder::Mark m = b.mark();
        build_clutter(b, rng, p, group, z, on_item);
        b.commit_or_rollback(m);
    }
}

} // namespace synth
} // namespace afm
