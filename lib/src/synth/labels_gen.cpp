// Region labels from the generated furniture (thesis §3.3.2: hips and feet
// rectangles marked per seat, the hands' work surface for working). The
// regions follow the built-in templates' geometry (docs/synth.md): hips on
// the seat top, feet on the floor in front of it; for standing-working the
// hips in a strip in front of the counter at standing hip height.
#include "afm/labels.h"
#include "afm/synth.h"

#include "common/internal.h"
#include "synth/builder.h"
#include "synth/room_impl.h"

#include <cmath>
#include <cstdio>
#include <cstring>

using afm::fail;

namespace afm {
namespace synth {
namespace {

// Region of the local rectangle [x0, x1] × [y0, y1] of item frame pose.
afm_region_t region(const Pose2 &pose, double x0, double x1, double y0, double y1, double z0, double z1) {
    afm_region_t r{};
    pose.apply((x0 + x1) / 2, (y0 + y1) / 2, r.cx, r.cy);
    r.length = x1 - x0;
    r.width = y1 - y0;
    r.yaw = pose.yaw;
    r.zmin = z0;
    r.zmax = z1;
    return r;
}

Pose2 pose_of(const Item &it) { return {it.pub.cx, it.pub.cy, it.pub.yaw}; }

afm_region_label_t seat_label(const Item &seat, const char *affordance) {
    afm_region_label_t l{};
    std::snprintf(l.affordance, sizeof l.affordance, "%s", affordance);
    std::snprintf(l.source, sizeof l.source, "%s", seat.pub.name);
    const Pose2 p = pose_of(seat);
    const double inset = 0.02, h = seat.pub.surface_z, hw = seat.seat_w / 2;
    l.hips = region(p, seat.seat_x0 + inset, seat.seat_x1 - inset, -hw + inset, hw - inset, h - 0.02, h + 0.20);
    // From under the seat's front edge to 0.7 m ahead, a bit wider than it;
    // ahead of a swivelled chair is toward its desk.
    const Pose2 face = std::isfinite(seat.label_yaw) ? Pose2{p.x, p.y, seat.label_yaw} : p;
    l.feet = region(face, seat.seat_x1 - 0.10, seat.seat_x1 + 0.70, -hw - 0.10, hw + 0.10, -0.05, 0.25);
    return l;
}

// A bar stool's seat is smaller than a person's hips: they may overhang it
// by 5 cm a side; the feet rest on a footrest or hang, anywhere from the
// floor to 0.15 m under the seat, ahead of it and as wide as the template's
// stance (its feet are 0.3 m apart).
afm_region_label_t stool_label(const Item &stool) {
    afm_region_label_t l{};
    std::snprintf(l.affordance, sizeof l.affordance, "sitting-working");
    std::snprintf(l.source, sizeof l.source, "%s", stool.pub.name);
    const Pose2 p = pose_of(stool);
    const double h = stool.pub.surface_z, half = stool.seat_w / 2 / 0.7 + 0.05; // seat_w is 1.4 radii
    l.hips = region(p, -half, half, -half, half, h - 0.02, h + 0.20);
    l.feet = region(p, 0.0, 0.75, -0.40, 0.40, -0.05, h - 0.15);
    return l;
}

} // namespace
} // namespace synth
} // namespace afm

extern "C" int afm_synth_room_labels(const afm_synth_room_t *room, afm_labels_t *labels) {
    using namespace afm::synth;
    return afm::guard([&] {
        if (!room || !labels)
            fail(AFM_EINVAL, "afm_synth_room_labels: NULL argument");
        for (const Item &it : room->items) {
            afm_region_label_t l{};
            switch (it.pub.kind) {
            case AFM_ITEM_SOFA:
            case AFM_ITEM_ARMCHAIR: l = seat_label(it, "sitting-relaxing"); break;
            case AFM_ITEM_OFFICE_CHAIR:
            case AFM_ITEM_CHAIR:
                if (it.pub.faces_item < 0) {
                    // Turned away from the desk: one sits, but does not work
                    // (thesis §5.4.1.2). An office chair's seat is deep and
                    // its backrest high enough for the reclined
                    // sitting-relaxing template; an upright dining chair's
                    // is not (its backrest meets the template's back), so
                    // it gets no label.
                    if (it.pub.kind != AFM_ITEM_OFFICE_CHAIR)
                        continue;
                    l = seat_label(it, "sitting-relaxing");
                    break;
                }
                {
                    l = seat_label(it, "sitting-working");
                    const Item &t = room->items[static_cast<size_t>(it.pub.faces_item)];
                    const double top = t.pub.surface_z;
                    l.has_work_surface = 1;
                    l.work_surface = region(pose_of(t), -t.pub.length / 2, t.pub.length / 2, -t.pub.width / 2,
                                            t.pub.width / 2, top - 0.05, top + 0.30);
                }
                break;
            case AFM_ITEM_COUNTER:
            case AFM_ITEM_WORKBENCH: {
                if (!it.stand_front)
                    continue;
                std::snprintf(l.affordance, sizeof l.affordance, "standing-working");
                std::snprintf(l.source, sizeof l.source, "%s", it.pub.name);
                const Pose2 p = pose_of(it);
                const double e = it.pub.length / 2, top = it.pub.surface_z;
                const double y0 = it.stand_y0 + 0.05, y1 = it.stand_y1 - 0.05;
                l.hips = region(p, e + 0.10, e + 0.45, y0, y1, 0.65, 1.05);
                l.feet = region(p, e, e + 0.70, y0, y1, -0.05, 0.25);
                l.has_work_surface = 1;
                l.work_surface = region(p, -e, e, it.stand_y0, it.stand_y1, top - 0.30, top + 0.25);
                break;
            }
            case AFM_ITEM_STOOL: {
                // A bar stool at an island (afm_synth_params_t.bar_stools):
                // sitting-working on a seat the seat levels reach, the feet
                // on a footrest or hanging. Free-standing stools hold no
                // label: without a backrest or a work surface, neither
                // template fits.
                if (!room->params.bar_stools || it.pub.faces_item < 0)
                    continue;
                l = stool_label(it);
                const Item &t = room->items[static_cast<size_t>(it.pub.faces_item)];
                const double top = t.pub.surface_z;
                l.has_work_surface = 1;
                l.work_surface = region(pose_of(t), -t.pub.length / 2, t.pub.length / 2, -t.pub.width / 2,
                                        t.pub.width / 2, top - 0.05, top + 0.30);
                break;
            }
            default: continue; // the rest hold no one
            }
            const int rc = afm_labels_add_region(labels, &l);
            if (rc != AFM_OK)
                fail(rc, "afm_synth_room_labels: %s: %s", it.pub.name, afm_error_detail());
        }
    });
}
