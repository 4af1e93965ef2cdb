// The rule that turns measured seats and work surfaces into region labels
// (docs/labels.md, "Labels from object annotations"). The regions follow
// afm-synth's and the Scan2CAD labels' geometry: hips on the seat top, feet
// on the floor in front of it, a hand on the work surface.
#include "objects.h"
#include "scan2cad.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace scan2cad {
namespace {

// Offsets of the regions, metres (as afm-scan2cad's Scan2CAD labels: the
// hips band reaches 5 cm under the seat top, where the CAD-60 template's
// hip joints lie at voxel-centre torso heights; docs/scannet.md).
constexpr double kHipsInset = 0.03, kHipsBelow = 0.05, kHipsAbove = 0.20;
constexpr double kFeetUnder = 0.10, kFeetAhead = 0.70, kFeetWider = 0.20, kFeetBelow = 0.05, kFeetAbove = 0.25;
constexpr double kFeetAround = 0.80; // a seat without a backrest: feet anywhere this far round it
constexpr double kWorkBelow = 0.05, kWorkAbove = 0.30;
// Standing at a counter (afm-synth's rule): hips 0.10-0.45 m out from the
// edge at 0.65-1.05 m, feet 0-0.70 m out, a hand 0.30 m under to 0.25 m over the top.
constexpr double kStandHips0 = 0.10, kStandHips1 = 0.45, kStandHipsLo = 0.65, kStandHipsHi = 1.05;
constexpr double kStandFeet = 0.70, kStandEdgeInset = 0.05, kStandWorkBelow = 0.30, kStandWorkAbove = 0.25;

afm_region_t region(const Rect &r, double zmin, double zmax) { return afm_region_t{r.cx, r.cy, r.length, r.width, r.yaw, zmin, zmax}; }

// r moved by u along its yaw and v across it.
Rect moved(Rect r, double u, double v) {
    const double c = std::cos(r.yaw), s = std::sin(r.yaw);
    r.cx += c * u - s * v;
    r.cy += s * u + c * v;
    return r;
}

afm_region_label_t seat_label(const Seat &st, const char *affordance, const std::string &source, bool feet_around) {
    afm_region_label_t l;
    std::memset(&l, 0, sizeof l);
    std::snprintf(l.affordance, sizeof l.affordance, "%s", affordance);
    std::snprintf(l.source, sizeof l.source, "%s", source.c_str());
    Rect hips = grown(st.seat, -kHipsInset);
    l.hips = region(hips, st.seat_z - kHipsBelow, st.seat_z + kHipsAbove);
    Rect feet;
    if (feet_around) {
        feet = grown(st.seat, kFeetAround);
    } else {
        // Along the heading: from kFeetUnder behind the seat's front edge
        // to kFeetAhead in front of it.
        feet = moved(st.seat, st.seat.length / 2 + (kFeetAhead - kFeetUnder) / 2, 0);
        feet.length = kFeetAhead + kFeetUnder;
        feet.width = st.seat.width + kFeetWider;
    }
    l.feet = region(feet, st.floor_z - kFeetBelow, st.floor_z + kFeetAbove);
    return l;
}

// The surfaces one works at seated within reach of a seat's centre: index,
// distance and the heading from the seat centre to the nearest point.
struct Near {
    size_t surface;
    double distance, heading;
    bool under; // the seat centre lies under the top
};

std::vector<Near> work_surfaces_near(const ObjectRoom &room, const Seat &st, const RuleParams &p, double reach) {
    std::vector<Near> out;
    for (size_t k = 0; k < room.surfaces.size(); ++k) {
        const Surface &su = room.surfaces[k];
        const double h = su.top_z - su.floor_z;
        if (!su.has_top || h < p.sit_top_lo || h > p.sit_top_hi || su.top_z <= st.seat_z)
            continue;
        double nx, ny;
        const double d = nearest_on_rect(su.top, st.seat.cx, st.seat.cy, nx, ny);
        if (d > reach)
            continue;
        out.push_back({k, d, heading_to_rect(su.top, st.seat.cx, st.seat.cy),
                       inside_rect(grown(su.top, -p.under), st.seat.cx, st.seat.cy)});
    }
    return out;
}

void add_standing(const Surface &su, const RuleParams &p, std::vector<afm_region_label_t> &out,
                  std::vector<Decision> &decisions) {
    const std::string name = object_name(su.cls, su.instance);
    int edges = 0;
    // The four edges, each as the outward heading of a strip along it.
    for (int e = 0; e < 4; ++e) {
        const double yaw = wrap(su.top.yaw + e * kPi / 2);
        const double half_depth = (e % 2 == 0 ? su.top.length : su.top.width) / 2;
        const double edge = e % 2 == 0 ? su.top.width : su.top.length;
        if (edge < p.min_edge)
            continue;
        Rect base;
        base.cx = su.top.cx, base.cy = su.top.cy, base.yaw = yaw, base.width = edge - 2 * kStandEdgeInset;
        afm_region_label_t l;
        std::memset(&l, 0, sizeof l);
        std::snprintf(l.affordance, sizeof l.affordance, "standing-working");
        std::snprintf(l.source, sizeof l.source, "%s edge %d", name.c_str(), e);
        Rect hips = moved(base, half_depth + (kStandHips0 + kStandHips1) / 2, 0);
        hips.length = kStandHips1 - kStandHips0;
        l.hips = region(hips, su.floor_z + kStandHipsLo, su.floor_z + kStandHipsHi);
        Rect feet = moved(base, half_depth + kStandFeet / 2, 0);
        feet.length = kStandFeet;
        l.feet = region(feet, su.floor_z - kFeetBelow, su.floor_z + kFeetAbove);
        l.has_work_surface = 1;
        l.work_surface = region(su.top, su.top_z - kStandWorkBelow, su.top_z + kStandWorkAbove);
        out.push_back(l);
        ++edges;
    }
    char why[128];
    std::snprintf(why, sizeof why, "%stop %.2f m above the floor: %d edges%s",
                  su.sink ? ("a counter (sink " + std::to_string(su.sink) + " in it), ").c_str() : "",
                  su.top_z - su.floor_z, edges, edges ? "" : " of 0.40 m or more");
    decisions.push_back({name, "standing-working", false, why});
}

// The don't-care labels of an ambiguous seat near work surface su: seated
// work facing it, and sitting-relaxing along the seat's own heading.
void add_dont_care(const Seat &st0, const Surface &su, double heading, const std::string &name,
                   std::vector<afm_region_label_t> &out) {
    Seat st = st0;
    st.heading = heading;
    st.seat = extent_along(st0.top, heading);
    afm_region_label_t w = seat_label(st, "sitting-working", name, false);
    w.has_work_surface = 1;
    w.work_surface = region(su.top, su.top_z - kWorkBelow, su.top_z + kWorkAbove);
    w.dont_care = 1;
    out.push_back(w);
    afm_region_label_t r = seat_label(st0, "sitting-relaxing", name, !st0.has_back);
    r.dont_care = 1;
    out.push_back(r);
}

} // namespace

std::string object_name(uint32_t cls, uint32_t instance) {
    const char *name = "object";
    switch (cls) {
    case kChair: name = "chair"; break;
    case kSofa: name = "sofa"; break;
    case kTable: name = "table"; break;
    case kDesk: name = "desk"; break;
    case kCounter: name = "counter"; break;
    case kCabinet: name = "cabinet"; break;
    }
    return std::string(name) + " " + std::to_string(instance);
}

std::vector<afm_region_label_t> object_labels(const ObjectRoom &room, const RuleParams &p,
                                              std::vector<Decision> &decisions) {
    std::vector<afm_region_label_t> out;
    char why[160];
    for (const Seat &st0 : room.seats) {
        const std::string name = object_name(st0.cls, st0.instance);
        if (!st0.has_seat) {
            decisions.push_back({name, "", false, "no seat layer at least 0.25 m wide found"});
            continue;
        }
        const std::vector<Near> near = work_surfaces_near(room, st0, p, p.reach);
        bool two_ways = false;
        for (size_t a = 0; a < near.size(); ++a)
            for (size_t b = a + 1; b < near.size(); ++b)
                two_ways = two_ways || std::fabs(wrap(near[a].heading - near[b].heading)) > p.two_desks_angle;
        const Near *nearest = nullptr;
        for (const Near &n : near)
            if (!nearest || n.distance < nearest->distance)
                nearest = &n;
        if (nearest && !nearest->under && !two_ways &&
            room.surfaces[nearest->surface].top.length * room.surfaces[nearest->surface].top.width < p.min_work_area) {
            // A seat beside a top too small to work at (an end table by an
            // armchair, a nightstand): one may rest there or work; neither a
            // positive nor a negative.
            const Surface &su = room.surfaces[nearest->surface];
            std::snprintf(why, sizeof why, "%.2f m from %s, a top of %.2f m^2 (under %.2f: a side table?)",
                          nearest->distance, object_name(su.cls, su.instance).c_str(), su.top.length * su.top.width,
                          p.min_work_area);
            decisions.push_back({name, "sitting-working", true, why});
            add_dont_care(st0, su, nearest->heading, name, out);
            continue;
        }
        if (nearest && (nearest->under || two_ways)) {
            // Pushed under a table, or between two desks: a person might sit
            // there to work, or might not; neither a positive nor a negative.
            std::snprintf(why, sizeof why, "%s", nearest->under ? "under the top of " : "between ");
            std::string w = why + object_name(room.surfaces[nearest->surface].cls, room.surfaces[nearest->surface].instance);
            if (two_ways)
                w += " and another work surface";
            decisions.push_back({name, "sitting-working", true, w});
            add_dont_care(st0, room.surfaces[nearest->surface], nearest->heading, name, out);
            continue;
        }
        if (nearest) {
            // A seat within reach of a desk: one sits at it facing the desk,
            // however the chair stands (a swivel chair turned away is turned
            // back by whoever sits on it).
            const Surface &su = room.surfaces[nearest->surface];
            Seat st = st0;
            st.heading = nearest->heading;
            st.seat = extent_along(st0.top, st.heading);
            afm_region_label_t l = seat_label(st, "sitting-working", name, false);
            l.has_work_surface = 1;
            l.work_surface = region(su.top, su.top_z - kWorkBelow, su.top_z + kWorkAbove);
            out.push_back(l);
            std::snprintf(why, sizeof why, "seat %.2f m high, %.2f m from %s (top %.2f m), facing it%s",
                          st0.seat_z - st0.floor_z, nearest->distance, object_name(su.cls, su.instance).c_str(),
                          su.top_z - su.floor_z,
                          st0.has_back && std::fabs(wrap(st0.heading - st.heading)) > kPi / 4 ? " (chair turned away)" : "");
            decisions.push_back({name, "sitting-working", false, why});
            continue;
        }
        const std::vector<Near> beside = work_surfaces_near(room, st0, p, p.beside);
        if (st0.cls == kChair && !beside.empty()) {
            // A chair pulled back from a table: one sits there to work or
            // to rest, and the scan cannot say which.
            const Near &b = *std::min_element(beside.begin(), beside.end(),
                                              [](const Near &x, const Near &y) { return x.distance < y.distance; });
            const Surface &su = room.surfaces[b.surface];
            std::snprintf(why, sizeof why, "%.2f m from %s: beside it, out of reach", b.distance,
                          object_name(su.cls, su.instance).c_str());
            decisions.push_back({name, "sitting-working", true, why});
            add_dont_care(st0, su, b.heading, name, out);
            continue;
        }
        out.push_back(seat_label(st0, "sitting-relaxing", name, !st0.has_back));
        std::snprintf(why, sizeof why, "seat %.2f m high, no work surface within %.2f m%s", st0.seat_z - st0.floor_z,
                      p.reach, st0.has_back ? "" : ", no backrest: any heading");
        decisions.push_back({name, "sitting-relaxing", false, why});
    }
    for (const Surface &su : room.surfaces) {
        const double h = su.top_z - su.floor_z;
        if (su.has_top && h >= p.stand_top_lo && h <= p.stand_top_hi)
            add_standing(su, p, out, decisions);
        else if (!su.has_top)
            decisions.push_back({object_name(su.cls, su.instance), "", false, "no top layer found"});
    }
    return out;
}

} // namespace scan2cad
