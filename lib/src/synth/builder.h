// Placing furniture as primitives: items are built in their own frame
// (x forward, y to their left, z up from the floor), transformed to the
// room, and kept only if they interpenetrate nothing — a group is tried,
// checked and rolled back as a whole.
#ifndef AFM_SRC_SYNTH_BUILDER_H
#define AFM_SRC_SYNTH_BUILDER_H

#include "synth/rng.h"
#include "synth/room_impl.h"

#include <cstddef>

namespace afm {
namespace synth {

// Where an item's frame sits in the room: origin (x, y) on the floor, front
// facing yaw.
struct Pose2 {
    double x, y, yaw;
    // The room point of local (lx, ly).
    void apply(double lx, double ly, double &wx, double &wy) const;
    // The pose of a child frame at local (lx, ly), turned by lyaw.
    Pose2 child(double lx, double ly, double lyaw) const;
};

class Builder {
  public:
    explicit Builder(afm_synth_room &room) : r_(room) {}

    // Starts an item; length/width are its footprint along/across its front.
    int item(afm_item_kind_t kind, const Pose2 &pose, double length, double width, int group);
    // Adds an oriented box to item `it`: local centre (lx, ly), z in [z0, z1],
    // extents sx (along local x) × sy, turned by lyaw within the item.
    void box(int it, double lx, double ly, double z0, double z1, double sx, double sy, double lyaw = 0,
             int glossy = 0);
    // Adds a vertical cylinder of radius rad to item `it`.
    void cyl(int it, double lx, double ly, double z0, double z1, double rad);
    // Reserves local rectangle [x0, x1] × [y0, y1] of pose, floor to 2 m,
    // against furniture of other groups.
    void keepout(int group, const Pose2 &pose, double x0, double x1, double y0, double y1);

    Item &at(int it) { return r_.items[static_cast<size_t>(it)]; }
    const Pose2 &pose_of(int it) const { return poses_[static_cast<size_t>(it)]; }
    int new_group() { return next_group_++; }

    struct Mark {
        size_t items, prims, keepouts;
    };
    Mark mark() const { return {r_.items.size(), r_.prims.size(), r_.keepouts.size()}; }
    // True when everything added since m lies inside the room and overlaps
    // nothing it may not (other items' primitives; other groups' keepouts).
    bool valid_since(const Mark &m) const;
    void rollback(const Mark &m);
    // valid_since(m), rolling back when not. Returns whether it was kept.
    bool commit_or_rollback(const Mark &m);

    double size_x() const { return r_.info.size_x; }
    double size_y() const { return r_.info.size_y; }

  private:
    bool inside_room(const afm_synth_prim_t &p) const;
    afm_synth_room &r_;
    std::vector<Pose2> poses_;
    int next_group_ = 0;
};

// Furniture (furniture.cpp). Each draws its own dimensions from rng within
// realistic ranges (docs/synth.md), builds at pose, and returns the item.
struct SeatDims {
    double depth, width, top; // seat top rectangle and height, metres
    int backrest, armrests;
};
// wide: seat heights drawn from the spread of real rooms (afm_synth_params_t.real_heights).
SeatDims draw_office_chair(Rng &rng, bool wide = false);
SeatDims draw_plain_chair(Rng &rng, bool wide = false);
// Chairs' frames are centred on the seat.
int build_office_chair(Builder &b, Rng &rng, const Pose2 &pose, int group, const SeatDims &d);
int build_plain_chair(Builder &b, const Pose2 &pose, int group, const SeatDims &d);
int build_stool(Builder &b, Rng &rng, const Pose2 &pose, int group, double seat_top);

// Pieces along walls: frames are centred on the footprint, front at +x.
struct Box2 {
    double depth, width; // along and across the front, metres
};
int build_sofa(Builder &b, Rng &rng, const Pose2 &pose, int group, int seats, double depth, double width_hint);
int build_tv_unit(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d);
int build_shelf(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d);
int build_cabinet(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d);
int build_rack(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d);
// Tables: kind is a desk, meeting table, coffee table, table or workbench;
// top is the height of the top surface.
int build_table(Builder &b, Rng &rng, afm_item_kind_t kind, const Pose2 &pose, int group, const Box2 &d, double top);
// A kitchen counter (overhang 0) or island (overhang > 0 at its back, for
// bar stools).
int build_counter(Builder &b, Rng &rng, const Pose2 &pose, int group, const Box2 &d, double top, double overhang,
                  int upper_cabinets);
int build_monitor(Builder &b, Rng &rng, const Pose2 &pose, int group, double on_z, int on_item);
int build_keyboard(Builder &b, const Pose2 &pose, int group, double on_z, int on_item);
// A small object (cup, book, box, bottle) on a surface at height on_z.
int build_clutter(Builder &b, Rng &rng, const Pose2 &pose, int group, double on_z, int on_item);
// A bin or a bag on the floor.
int build_floor_clutter(Builder &b, Rng &rng, const Pose2 &pose, int group);

// Tries up to `tries` clutter objects at random spots of the item's top
// (local rectangle [x0, x1] × [y0, y1] at height z); keeps those that fit.
void scatter_clutter(Builder &b, Rng &rng, int on_item, int group, double x0, double x1, double y0, double y1,
                     double z, int tries);

} // namespace synth
} // namespace afm

#endif
