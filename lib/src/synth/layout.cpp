// Room layout: walls with door gaps, then furniture groups of the room's
// kind, biggest first, each tried at random places until it fits. Pieces
// stand with their back to a wall, as furniture does; tables with chairs
// stand free. Keepouts keep the space in front of seats, desks, counters and
// doors clear, so every labelled place can actually be used.
#include "common/internal.h"
#include "synth/builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace afm {
namespace synth {
namespace {

constexpr double kWall = 0.10; // wall thickness, metres

struct Ctx {
    afm_synth_room &room;
    Builder &b;
    Rng &rng;
    double area() const { return room.info.size_x * room.info.size_y; }
};

double wall_length(const Ctx &c, int w) { return w % 2 == 0 ? c.room.info.size_x : c.room.info.size_y; }

// The frame of a piece of the given depth with its back to wall w at distance
// gap, centred at t along the wall; its front faces into the room.
Pose2 wall_pose(const Ctx &c, int w, double t, double depth, double gap, double jitter) {
    const double sx = c.room.info.size_x, sy = c.room.info.size_y, d = depth / 2 + gap;
    switch (w) {
    case 0: return {t, d, M_PI / 2 + jitter};
    case 1: return {sx - d, t, M_PI + jitter};
    case 2: return {t, sy - d, -M_PI / 2 + jitter};
    default: return {d, t, jitter};
    }
}

// Tries to place a group built by fn at a wall; fn builds it at the pose and
// returns false if it gave up. Returns whether it was placed.
bool on_wall(Ctx &c, double depth, double width, int tries, const std::function<bool(const Pose2 &, int)> &fn) {
    for (int k = 0; k < tries; ++k) {
        const int w = c.rng.range(0, 3);
        const double len = wall_length(c, w);
        if (len < width + 0.1)
            continue;
        const double t = c.rng.uniform(width / 2 + 0.05, len - width / 2 - 0.05);
        const Pose2 p = wall_pose(c, w, t, depth, c.rng.uniform(0.02, 0.06), c.rng.uniform(-0.015, 0.015));
        const Builder::Mark m = c.b.mark();
        if (fn(p, c.b.new_group()) && c.b.commit_or_rollback(m))
            return true;
        c.b.rollback(m);
    }
    return false;
}

// Tries to place a free-standing group, axis-aligned give or take.
bool free_standing(Ctx &c, double margin, int tries, const std::function<bool(const Pose2 &, int)> &fn) {
    const double sx = c.room.info.size_x, sy = c.room.info.size_y;
    if (sx < 2 * margin || sy < 2 * margin)
        return false;
    for (int k = 0; k < tries; ++k) {
        const Pose2 p{c.rng.uniform(margin, sx - margin), c.rng.uniform(margin, sy - margin),
                      c.rng.range(0, 3) * M_PI / 2 + c.rng.uniform(-0.12, 0.12)};
        const Builder::Mark m = c.b.mark();
        if (fn(p, c.b.new_group()) && c.b.commit_or_rollback(m))
            return true;
        c.b.rollback(m);
    }
    return false;
}

void add_prim_box(afm_synth_room &r, double x0, double y0, double z0, double x1, double y1, double z1) {
    afm_synth_prim_t p{};
    p.type = AFM_PRIM_BOX;
    p.center[0] = (x0 + x1) / 2, p.center[1] = (y0 + y1) / 2, p.center[2] = (z0 + z1) / 2;
    p.size[0] = x1 - x0, p.size[1] = y1 - y0, p.size[2] = z1 - z0;
    p.item = -1;
    r.prims.push_back(p);
}

// Floor, walls with door gaps (and lintels), optional ceiling, door keepouts.
void build_shell(Ctx &c) {
    afm_synth_room &r = c.room;
    const double sx = r.info.size_x, sy = r.info.size_y, H = r.info.wall_height;
    add_prim_box(r, -kWall, -kWall, -0.05, sx + kWall, sy + kWall, 0);
    if (r.params.ceiling)
        add_prim_box(r, -kWall, -kWall, H, sx + kWall, sy + kWall, H + 0.05);
    const int n_doors = 1 + c.rng.chance(0.4);
    int walls[4] = {0, 1, 2, 3};
    for (int i = 3; i > 0; --i)
        std::swap(walls[i], walls[c.rng.range(0, i)]);
    double door_t[4], door_w[4], door_h[4];
    bool has[4] = {false, false, false, false};
    for (int i = 0; i < n_doors; ++i) {
        const int w = walls[i];
        const double len = wall_length(c, w);
        door_w[w] = c.rng.uniform(0.80, 0.95);
        door_h[w] = c.rng.uniform(2.00, 2.10);
        door_t[w] = c.rng.uniform(0.35 + door_w[w] / 2, len - 0.35 - door_w[w] / 2);
        has[w] = true;
    }
    for (int w = 0; w < 4; ++w) {
        const double len = wall_length(c, w);
        // Segments along the wall's own coordinate u in [-kWall, len + kWall].
        auto seg = [&](double u0, double u1, double z0, double z1) {
            switch (w) {
            case 0: add_prim_box(r, u0, -kWall, z0, u1, 0, z1); break;
            case 1: add_prim_box(r, sx, u0, z0, sx + kWall, u1, z1); break;
            case 2: add_prim_box(r, u0, sy, z0, u1, sy + kWall, z1); break;
            default: add_prim_box(r, -kWall, u0, z0, 0, u1, z1); break;
            }
        };
        if (!has[w]) {
            seg(-kWall, len + kWall, 0, H);
            continue;
        }
        const double a = door_t[w] - door_w[w] / 2, bnd = door_t[w] + door_w[w] / 2;
        seg(-kWall, a, 0, H);
        seg(bnd, len + kWall, 0, H);
        seg(a, bnd, door_h[w], H);
        std::array<double, 4> d{};
        switch (w) {
        case 0: d = {a, 0, bnd, 0}; break;
        case 1: d = {sx, a, sx, bnd}; break;
        case 2: d = {a, sy, bnd, sy}; break;
        default: d = {0, a, 0, bnd}; break;
        }
        r.doors.push_back(d);
        // The door swing and the way in stay free.
        const Pose2 p = wall_pose(c, w, door_t[w], 0, 0, 0);
        c.b.keepout(c.b.new_group(), p, 0, 1.1, -door_w[w] / 2 - 0.15, door_w[w] / 2 + 0.15);
    }
}

// A chair for a desk or table edge at local x = edge of pose `table`,
// facing it (pushed in with a realistic gap) or, with probability p_away,
// pulled back and turned away. Returns the chair or -1.
int chair_at(Ctx &c, int table, const Pose2 &edge_frame, int group, bool office, double p_away) {
    const bool wide = c.room.params.real_heights != 0;
    const SeatDims d = office ? draw_office_chair(c.rng, wide) : draw_plain_chair(c.rng, wide);
    const bool away = c.rng.chance(p_away);
    Pose2 p;
    double swivel = 0; // an office chair turned on its base, still at the desk
    if (!away) {
        // Seat front 0.10–0.18 m from the edge by default: close enough for
        // the hands to reach the top, far enough that knees and elbows
        // clear it (afm_synth_params_t.chair_gap_min/max).
        const double gap = c.rng.uniform(c.room.params.chair_gap_min, c.room.params.chair_gap_max);
        p = edge_frame.child(gap + d.depth / 2, c.rng.uniform(-0.08, 0.08), M_PI + c.rng.uniform(-0.08, 0.08));
        // Drawn only when asked for, so that rooms made without it stay
        // exactly as they were.
        const double ps = c.room.params.swivel;
        if (office && ps > 0 && c.rng.chance(ps))
            swivel = c.rng.uniform(0.45, 1.40) * (c.rng.chance(0.5) ? 1 : -1);
    } else {
        const double turn = c.rng.uniform(1.4, M_PI) * (c.rng.chance(0.5) ? 1 : -1);
        p = edge_frame.child(c.rng.uniform(0.55, 0.80), c.rng.uniform(-0.2, 0.2), M_PI + turn);
    }
    const auto build = [&](const Pose2 &at) {
        const Builder::Mark m = c.b.mark();
        const int ch = office ? build_office_chair(c.b, c.rng, at, group, d) : build_plain_chair(c.b, at, group, d);
        return c.b.commit_or_rollback(m) ? ch : -1;
    };
    int ch = -1;
    if (swivel != 0) {
        // Its base's corners may then touch the desk: square to it instead.
        ch = build(Pose2{p.x, p.y, p.yaw + swivel});
        if (ch >= 0)
            c.b.at(ch).label_yaw = p.yaw;
    }
    if (ch < 0)
        ch = build(p);
    if (ch < 0)
        return -1;
    c.b.at(ch).pub.faces_item = away ? -1 : table;
    return ch;
}

bool desk_group(Ctx &c, const Pose2 &p, int g, double depth, double width) {
    const double top = c.room.params.real_heights ? c.rng.uniform(0.62, 0.84) : c.rng.uniform(0.70, 0.76);
    const int desk = build_table(c.b, c.rng, AFM_ITEM_DESK, p, g, {depth, width}, top);
    const int n_mon = width >= 1.5 && c.rng.chance(0.4) ? 2 : 1;
    for (int k = 0; k < n_mon; ++k) {
        // Two monitors stand side by side, square to the desk, never touching.
        const double y = n_mon == 1 ? c.rng.uniform(-0.15, 0.15) : (k ? 0.36 : -0.36);
        const double turn = n_mon == 1 ? c.rng.uniform(-0.1, 0.1) : 0;
        build_monitor(c.b, c.rng, p.child(-depth / 2 + c.rng.uniform(0.18, 0.26), y, turn), g, top, desk);
    }
    build_keyboard(c.b, p.child(depth / 2 - c.rng.uniform(0.13, 0.17), c.rng.uniform(-0.1, 0.1), 0), g, top, desk);
    c.b.keepout(g, p, depth / 2, depth / 2 + 1.0, -width / 2, width / 2);
    scatter_clutter(c.b, c.rng, desk, g, -depth / 2 + 0.12, depth / 2 - 0.30, -width / 2 + 0.12, width / 2 - 0.12, top,
                    3);
    const Pose2 edge = p.child(depth / 2, 0, 0);
    chair_at(c, desk, edge, g, true, 0.25);
    return true;
}

bool table_with_chairs(Ctx &c, const Pose2 &p, int g, afm_item_kind_t kind, bool office) {
    const double depth = kind == AFM_ITEM_MEETING_TABLE ? c.rng.uniform(0.9, 1.1) : c.rng.uniform(0.8, 0.9);
    const double width = kind == AFM_ITEM_MEETING_TABLE ? c.rng.uniform(1.6, 2.4) : c.rng.uniform(1.2, 1.6);
    const double top = c.room.params.real_heights ? c.rng.uniform(0.62, 0.84)
                       : kind == AFM_ITEM_MEETING_TABLE ? c.rng.uniform(0.72, 0.75)
                                                        : c.rng.uniform(0.73, 0.76);
    const int t = build_table(c.b, c.rng, kind, p, g, {depth, width}, top);
    c.b.keepout(g, p, -depth / 2 - 0.9, depth / 2 + 0.9, -width / 2 - 0.3, width / 2 + 0.3);
    const int per_side = width >= 2.0 ? 3 : width >= 1.35 ? 2 : 1;
    for (int side = -1; side <= 1; side += 2)
        for (int k = 0; k < per_side; ++k) {
            const double y = (k + 0.5) * width / per_side - width / 2;
            const Pose2 edge = p.child(side * depth / 2, y, side > 0 ? 0 : M_PI);
            chair_at(c, t, edge, g, office, 0.2);
        }
    scatter_clutter(c.b, c.rng, t, g, -depth / 2 + 0.25, depth / 2 - 0.25, -width / 2 + 0.15, width / 2 - 0.15, top,
                    2);
    return true;
}

bool counter_group(Ctx &c, const Pose2 &p, int g, double depth, double width, bool bench) {
    const double top = c.rng.uniform(0.85, 0.95);
    int it;
    if (bench) {
        it = build_table(c.b, c.rng, AFM_ITEM_WORKBENCH, p, g, {depth, width}, top);
        Item &w = c.b.at(it);
        w.stand_front = 1;
        w.stand_y0 = -width / 2;
        w.stand_y1 = width / 2;
    } else {
        it = build_counter(c.b, c.rng, p, g, {depth, width}, top, 0, c.rng.chance(0.7));
    }
    c.b.keepout(g, p, depth / 2, depth / 2 + 0.9, -width / 2, width / 2);
    scatter_clutter(c.b, c.rng, it, g, -depth / 2 + 0.10, depth / 2 - 0.35, -width / 2 + 0.15, width / 2 - 0.15, top,
                    bench ? 5 : 4);
    return true;
}

bool island_group(Ctx &c, const Pose2 &p, int g) {
    const double depth = c.rng.uniform(0.9, 1.0), width = c.rng.uniform(1.2, 1.8), oh = c.rng.uniform(0.25, 0.30);
    const double top = c.rng.uniform(0.86, 0.94);
    const int it = build_counter(c.b, c.rng, p, g, {depth, width}, top, oh, 0);
    c.b.keepout(g, p, depth / 2, depth / 2 + 0.9, -width / 2, width / 2);
    c.b.keepout(g, p, -depth / 2 - 0.7, -depth / 2, -width / 2, width / 2);
    const int n = std::max(1, static_cast<int>(width / 0.55));
    for (int k = 0; k < n; ++k) {
        const double y = (k + 0.5) * width / n - width / 2;
        const Builder::Mark m = c.b.mark();
        // Tucked under the overhang; with bar_stools, pulled out to where a
        // person sits on it, knees under the overhang (as the label wants).
        const double x = c.room.params.bar_stools ? -depth / 2 - 0.15 : -depth / 2 + oh - 0.24;
        const int stool = build_stool(c.b, c.rng, p.child(x, y, 0), g, c.rng.uniform(0.62, 0.72));
        c.b.at(stool).pub.faces_item = it; // a person on it faces the island (afm_synth_params_t.bar_stools)
        c.b.commit_or_rollback(m);
    }
    scatter_clutter(c.b, c.rng, it, g, -depth / 2 + 0.1, depth / 2 - 0.35, -width / 2 + 0.15, width / 2 - 0.15, top, 2);
    return true;
}

bool living_group(Ctx &c, const Pose2 &p, int g, int seats, double depth, double seat_w) {
    const int sofa = build_sofa(c.b, c.rng, p, g, seats, depth, seat_w);
    const double sw = c.b.at(sofa).pub.width;
    const double gap = c.rng.uniform(0.38, 0.50), td = c.rng.uniform(0.5, 0.7);
    const double tw = std::min(c.rng.uniform(0.9, 1.3), sw - 0.1);
    const double tx = depth / 2 + gap + td / 2;
    c.b.keepout(g, p, depth / 2, depth / 2 + gap + td + 0.6, -sw / 2, sw / 2);
    const int table = build_table(c.b, c.rng, AFM_ITEM_COFFEE_TABLE, p.child(tx, 0, 0), g, {td, tw},
                                  c.rng.uniform(0.38, 0.45));
    const double ttop = c.b.at(table).pub.surface_z;
    scatter_clutter(c.b, c.rng, table, g, -td / 2 + 0.1, td / 2 - 0.1, -tw / 2 + 0.12, tw / 2 - 0.12, ttop, 3);
    for (int side = -1; side <= 1; side += 2) {
        if (!c.rng.chance(0.6))
            continue;
        const double ad = c.rng.uniform(0.78, 0.88), aw = c.rng.uniform(0.58, 0.68);
        const Pose2 a = p.child(tx + c.rng.uniform(-0.1, 0.1), side * (tw / 2 + c.rng.uniform(0.45, 0.6) + ad / 2),
                                -side * M_PI / 2 + c.rng.uniform(-0.25, 0.25));
        const Builder::Mark m = c.b.mark();
        build_sofa(c.b, c.rng, a, g, 1, ad, aw);
        c.b.keepout(g, a, ad / 2, ad / 2 + 0.6, -0.4, 0.4);
        c.b.commit_or_rollback(m);
    }
    return true;
}

void floor_clutter(Ctx &c, int n) {
    for (int k = 0; k < n; ++k)
        on_wall(c, 0.36, 0.45, 30, [&](const Pose2 &p, int g) {
            build_floor_clutter(c.b, c.rng, p.child(c.rng.uniform(-0.05, 0.05), 0, c.rng.uniform(-0.3, 0.3)), g);
            return true;
        });
}

void wall_pieces(Ctx &c, afm_item_kind_t kind, int n) {
    for (int k = 0; k < n; ++k) {
        Box2 d{};
        switch (kind) {
        case AFM_ITEM_SHELF: d = {c.rng.uniform(0.28, 0.38), c.rng.uniform(0.7, 1.2)}; break;
        case AFM_ITEM_CABINET: d = {c.rng.uniform(0.45, 0.60), c.rng.uniform(0.5, 1.2)}; break;
        case AFM_ITEM_RACK: d = {c.rng.uniform(0.40, 0.60), c.rng.uniform(0.9, 1.8)}; break;
        default: d = {c.rng.uniform(0.38, 0.45), c.rng.uniform(1.2, 1.8)}; break;
        }
        on_wall(c, d.depth, d.width, 40, [&](const Pose2 &p, int g) {
            switch (kind) {
            case AFM_ITEM_SHELF: build_shelf(c.b, c.rng, p, g, d); break;
            case AFM_ITEM_CABINET: build_cabinet(c.b, c.rng, p, g, d); break;
            case AFM_ITEM_RACK: build_rack(c.b, c.rng, p, g, d); break;
            default: build_tv_unit(c.b, c.rng, p, g, d); break;
            }
            c.b.keepout(g, p, d.depth / 2, d.depth / 2 + 0.6, -d.width / 2, d.width / 2);
            return true;
        });
    }
}

void office(Ctx &c) {
    const int n_desks = std::min(5, c.rng.range(1, 2 + static_cast<int>(c.area() / 12)));
    for (int k = 0; k < n_desks; ++k) {
        const double depth = c.rng.uniform(0.6, 0.8), width = c.rng.uniform(1.2, 1.8);
        on_wall(c, depth, width, 40, [&](const Pose2 &p, int g) { return desk_group(c, p, g, depth, width); });
    }
    if (c.area() >= 16 && c.rng.chance(0.7))
        free_standing(c, 1.2, 80, [&](const Pose2 &p, int g) {
            return table_with_chairs(c, p, g, AFM_ITEM_MEETING_TABLE, true);
        });
    wall_pieces(c, AFM_ITEM_CABINET, c.rng.range(0, 2));
    wall_pieces(c, AFM_ITEM_SHELF, c.rng.range(0, 1));
    floor_clutter(c, c.rng.range(1, 3));
}

void living(Ctx &c) {
    const int seats = c.rng.range(2, 3);
    const double depth = c.rng.uniform(0.78, 0.88), seat_w = c.rng.uniform(0.55, 0.65);
    on_wall(c, depth, seats * seat_w + 0.4, 60,
            [&](const Pose2 &p, int g) { return living_group(c, p, g, seats, depth, seat_w); });
    wall_pieces(c, AFM_ITEM_TV_UNIT, 1);
    if (c.rng.chance(0.3)) {
        const double d2 = c.rng.uniform(0.78, 0.88), w2 = c.rng.uniform(0.55, 0.65);
        on_wall(c, d2, 2 * w2 + 0.4, 40, [&](const Pose2 &p, int g) {
            build_sofa(c.b, c.rng, p, g, 2, d2, w2);
            c.b.keepout(g, p, d2 / 2, d2 / 2 + 0.7, -w2, w2);
            return true;
        });
    }
    wall_pieces(c, AFM_ITEM_SHELF, c.rng.range(1, 2));
    floor_clutter(c, c.rng.range(0, 2));
}

void workshop(Ctx &c) {
    const int n = c.rng.range(1, std::min(3, 1 + static_cast<int>(c.area() / 10)));
    for (int k = 0; k < n; ++k) {
        const double depth = c.rng.uniform(0.6, 0.8), width = c.rng.uniform(1.5, 2.4);
        on_wall(c, depth, width, 40, [&](const Pose2 &p, int g) { return counter_group(c, p, g, depth, width, true); });
    }
    wall_pieces(c, AFM_ITEM_RACK, c.rng.range(1, 3));
    wall_pieces(c, AFM_ITEM_CABINET, c.rng.range(0, 1));
    const int stools = c.rng.range(1, 2);
    for (int k = 0; k < stools; ++k)
        free_standing(c, 0.5, 40, [&](const Pose2 &p, int g) {
            build_stool(c.b, c.rng, p, g, c.rng.uniform(0.60, 0.70));
            return true;
        });
    floor_clutter(c, c.rng.range(1, 2));
}

void kitchen(Ctx &c) {
    const int n = c.rng.range(1, 2);
    for (int k = 0; k < n; ++k) {
        const double depth = c.rng.uniform(0.60, 0.65);
        const double width = c.rng.uniform(1.2, std::min(3.0, std::min(c.room.info.size_x, c.room.info.size_y) - 0.3));
        on_wall(c, depth, width, 50, [&](const Pose2 &p, int g) { return counter_group(c, p, g, depth, width, false); });
    }
    if (c.area() >= 20 && c.rng.chance(0.6))
        free_standing(c, 1.3, 80, [&](const Pose2 &p, int g) { return island_group(c, p, g); });
    if (c.rng.chance(0.75))
        free_standing(c, 1.1, 80, [&](const Pose2 &p, int g) {
            return table_with_chairs(c, p, g, AFM_ITEM_TABLE, false);
        });
    wall_pieces(c, AFM_ITEM_CABINET, c.rng.range(0, 1));
    floor_clutter(c, c.rng.range(1, 2));
}

// Names items "<kind> <n>", numbered per kind in placement order.
void name_items(afm_synth_room &r) {
    int count[AFM_ITEM_KIND_COUNT] = {0};
    for (auto &it : r.items) {
        const int k = it.pub.kind;
        std::snprintf(it.pub.name, sizeof it.pub.name, "%s %d", afm_synth_item_kind_name(k), ++count[k]);
    }
}

} // namespace

void layout_room(afm_synth_room &room, Rng &rng) {
    const afm_synth_params_t &p = room.params;
    room.info.kind = static_cast<afm_room_kind_t>(p.kind); // checked by check_params
    room.info.seed = p.seed;
    room.info.size_x = rng.uniform(p.room_min, p.room_max);
    room.info.size_y = rng.uniform(p.room_min, p.room_max);
    room.info.wall_height = rng.uniform(p.wall_min, p.wall_max);
    Builder b(room);
    Ctx c{room, b, rng};
    build_shell(c);
    switch (p.kind) {
    case AFM_ROOM_OFFICE: office(c); break;
    case AFM_ROOM_LIVING: living(c); break;
    case AFM_ROOM_WORKSHOP: workshop(c); break;
    case AFM_ROOM_KITCHEN: kitchen(c); break;
    }
    name_items(room);
    room.info.n_doors = static_cast<int>(room.doors.size());
    room.info.n_items = room.items.size();
    room.info.n_prims = room.prims.size();
}

} // namespace synth
} // namespace afm
