// The C entry points of afm/synth.h: parameters, names, the room handle and
// its accessors.
#include "afm/synth.h"

#include "common/internal.h"
#include "synth/rng.h"
#include "synth/room_impl.h"

#include <cmath>
#include <cstring>

using afm::fail;

afm_synth_room::~afm_synth_room() { afm_cloud_destroy(cloud); }

namespace afm {
namespace synth {
namespace {

const char *const kRoomNames[AFM_ROOM_KIND_COUNT] = {"office", "living", "workshop", "kitchen"};
const char *const kItemNames[AFM_ITEM_KIND_COUNT] = {
    "sofa",     "armchair", "coffee table", "tv unit", "shelf",   "desk",     "office chair",
    "cabinet",  "meeting table", "chair",   "workbench", "counter", "stool",  "rack",
    "monitor",  "keyboard", "clutter",      "bin",     "table"};

void range(double v, double lo, double hi, const char *name) {
    if (!(v >= lo && v <= hi))
        fail(AFM_EINVAL, "afm_synth_params_t.%s = %g is outside [%g, %g]", name, v, lo, hi);
}

} // namespace

void check_params(const afm_synth_params_t &p) {
    const int kind = p.kind;
    if (kind < 0 || kind >= AFM_ROOM_KIND_COUNT)
        fail(AFM_EINVAL, "afm_synth_params_t.kind = %d is not a room kind", kind);
    range(p.room_min, 3, 10, "room_min");
    range(p.room_max, p.room_min, 10, "room_max");
    range(p.wall_min, 2.2, 4, "wall_min");
    range(p.wall_max, p.wall_min, 4, "wall_max");
    range(p.image_width, 8, 2048, "image_width");
    range(p.image_height, 8, 2048, "image_height");
    range(p.fov_h, 0.3, 2.5, "fov_h");
    range(p.cam_height_min, 0.3, 2.0, "cam_height_min");
    range(p.cam_height_max, p.cam_height_min, 2.0, "cam_height_max");
    range(p.pitch_min, -1.0, 1.5, "pitch_min");
    range(p.pitch_max, p.pitch_min, 1.5, "pitch_max");
    range(p.view_spacing, 0.1, 5, "view_spacing");
    range(p.views_per_stop, 1, 64, "views_per_stop");
    range(p.range_min, 0, 20, "range_min");
    range(p.range_max, p.range_min + 1e-9, 20, "range_max");
    range(p.noise_a, 0, 0.1, "noise_a");
    range(p.noise_b, 0, 0.1, "noise_b");
    range(p.glossy_dropout, 0, 1, "glossy_dropout");
    range(p.thin_dropout, 0, 1, "thin_dropout");
    range(p.dropout, 0, 1, "dropout");
    range(p.voxel, 0.005, 0.2, "voxel");
    range(p.min_returns, 1, 1000, "min_returns");
    range(p.swivel, 0, 1, "swivel");
    range(p.real_heights, 0, 1, "real_heights");
    range(p.bar_stools, 0, 1, "bar_stools");
    range(p.single_view, -1, 100000, "single_view");
    range(p.chair_gap_min, 0, 0.6, "chair_gap_min");
    range(p.chair_gap_max, p.chair_gap_min, 0.6, "chair_gap_max");
    if (p.max_points > 100000000)
        afm::fail(AFM_EINVAL, "afm_synth_params_t.max_points = %llu, expected at most 100 000 000",
                  static_cast<unsigned long long>(p.max_points));
}

} // namespace synth
} // namespace afm

extern "C" {

const char *afm_room_kind_name(int kind) {
    return kind >= 0 && kind < AFM_ROOM_KIND_COUNT ? afm::synth::kRoomNames[kind] : nullptr;
}

int afm_room_kind_from_name(const char *name, afm_room_kind_t *kind) {
    return afm::guard([&] {
        if (!name || !kind)
            fail(AFM_EINVAL, "afm_room_kind_from_name: NULL argument");
        for (int k = 0; k < AFM_ROOM_KIND_COUNT; ++k)
            if (std::strcmp(name, afm::synth::kRoomNames[k]) == 0) {
                *kind = static_cast<afm_room_kind_t>(k);
                return;
            }
        fail(AFM_ENOTFOUND, "no room kind '%.40s' (there are office, living, workshop and kitchen)", name);
    });
}

const char *afm_synth_item_kind_name(int kind) {
    return kind >= 0 && kind < AFM_ITEM_KIND_COUNT ? afm::synth::kItemNames[kind] : nullptr;
}

void afm_synth_params_default(afm_synth_params_t *p) {
    if (!p)
        return;
    *p = afm_synth_params_t{};
    p->kind = AFM_ROOM_OFFICE;
    p->seed = 1;
    p->room_min = 4.0;
    p->room_max = 8.0;
    p->wall_min = 2.4;
    p->wall_max = 3.0;
    p->ceiling = 0;
    p->image_width = 160;
    p->image_height = 120;
    p->fov_h = 1.01;
    p->cam_height_min = 1.2;
    p->cam_height_max = 1.7;
    p->pitch_min = 0.25;
    p->pitch_max = 0.70;
    p->view_spacing = 0.6;
    p->views_per_stop = 6;
    p->range_min = 0.5;
    p->range_max = 4.0;
    p->noise_a = 0.0012;
    p->noise_b = 0.0019;
    p->glossy_dropout = 0.85;
    p->thin_dropout = 0.4;
    p->dropout = 0.02;
    p->voxel = 0.02;
    p->min_returns = 2;
    p->max_points = 0;
    p->swivel = 0;
    p->real_heights = 0;
    p->bar_stools = 0;
    p->single_view = -1;
    p->chair_gap_min = 0.10;
    p->chair_gap_max = 0.18;
}

afm_synth_room_t *afm_synth_room_create(const afm_synth_params_t *params) {
    return afm::guard_ptr<afm_synth_room_t>([&] {
        afm_synth_params_t p;
        afm_synth_params_default(&p);
        if (params)
            p = *params;
        afm::synth::check_params(p);
        auto *room = new afm_synth_room;
        try {
            room->params = p;
            afm::synth::Rng rng(p.seed, 1);
            afm::synth::layout_room(*room, rng);
            afm::synth::scan_room(*room);
        } catch (...) {
            delete room;
            throw;
        }
        return room;
    });
}

void afm_synth_room_destroy(afm_synth_room_t *room) { delete room; }

int afm_synth_room_info(const afm_synth_room_t *room, afm_synth_info_t *out) {
    return afm::guard([&] {
        if (!room || !out)
            fail(AFM_EINVAL, "afm_synth_room_info: NULL argument");
        *out = room->info;
    });
}

const afm_cloud_t *afm_synth_room_cloud(const afm_synth_room_t *room) { return room ? room->cloud : nullptr; }

int afm_synth_room_item(const afm_synth_room_t *room, size_t i, afm_synth_item_t *out) {
    return afm::guard([&] {
        if (!room || !out)
            fail(AFM_EINVAL, "afm_synth_room_item: NULL argument");
        if (i >= room->items.size())
            fail(AFM_EINVAL, "afm_synth_room_item: item %zu of %zu", i, room->items.size());
        *out = room->items[i].pub;
    });
}

int afm_synth_room_prim(const afm_synth_room_t *room, size_t i, afm_synth_prim_t *out) {
    return afm::guard([&] {
        if (!room || !out)
            fail(AFM_EINVAL, "afm_synth_room_prim: NULL argument");
        if (i >= room->prims.size())
            fail(AFM_EINVAL, "afm_synth_room_prim: primitive %zu of %zu", i, room->prims.size());
        *out = room->prims[i];
    });
}

int afm_synth_room_door(const afm_synth_room_t *room, int i, double out[4]) {
    return afm::guard([&] {
        if (!room || !out)
            fail(AFM_EINVAL, "afm_synth_room_door: NULL argument");
        if (i < 0 || static_cast<size_t>(i) >= room->doors.size())
            fail(AFM_EINVAL, "afm_synth_room_door: door %d of %zu", i, room->doors.size());
        for (int k = 0; k < 4; ++k)
            out[k] = room->doors[static_cast<size_t>(i)][static_cast<size_t>(k)];
    });
}

int afm_synth_room_stop_scan(const afm_synth_room_t *room, size_t i, afm_cloud_t **out) {
    return afm::guard([&] {
        if (!room || !out)
            afm::fail(AFM_EINVAL, "afm_synth_room_stop_scan: NULL argument");
        if (!room->params.keep_stop_scans)
            afm::fail(AFM_EINVAL, "afm_synth_room_stop_scan: the room was made without keep_stop_scans");
        if (i >= room->stop_scans.size())
            afm::fail(AFM_ERANGE, "afm_synth_room_stop_scan: stop %zu of %zu", i, room->stop_scans.size());
        const std::vector<float> &pts = room->stop_scans[i];
        if (pts.empty())
            afm::fail(AFM_EEMPTY, "afm_synth_room_stop_scan: stop %zu saw nothing", i);
        afm_cloud_t *c = afm_cloud_create(pts.data(), nullptr, pts.size() / 3);
        if (!c || afm_cloud_set_sensor_origin(c, room->path.data() + 3 * i) != AFM_OK) {
            afm_cloud_destroy(c);
            afm::fail(AFM_ENOMEM, "afm_synth_room_stop_scan: cannot make the cloud");
        }
        *out = c;
    });
}

int afm_synth_room_view_camera(const afm_synth_room_t *room, double T[16]) {
    return afm::guard([&] {
        if (!room || !T)
            afm::fail(AFM_EINVAL, "afm_synth_room_view_camera: NULL argument");
        if (room->params.single_view < 0)
            afm::fail(AFM_EINVAL, "afm_synth_room_view_camera: the room is not a single view");
        // The camera's axes in the room's frame, as cast_frame casts them:
        // forward f pitched down, right r, down = f × r.
        const double cy = std::cos(room->view_yaw), sy = std::sin(room->view_yaw);
        const double cp = std::cos(room->view_pitch), sp = std::sin(room->view_pitch);
        const double f[3] = {cy * cp, sy * cp, -sp}, r[3] = {sy, -cy, 0};
        const double d[3] = {f[1] * r[2] - f[2] * r[1], f[2] * r[0] - f[0] * r[2], f[0] * r[1] - f[1] * r[0]};
        const double *rows[3] = {r, d, f};
        for (int i = 0; i < 3; ++i) {
            double t = 0;
            for (int j = 0; j < 3; ++j) {
                T[4 * i + j] = rows[i][j];
                t -= rows[i][j] * room->view_eye[j];
            }
            T[4 * i + 3] = t;
        }
        T[12] = T[13] = T[14] = 0;
        T[15] = 1;
    });
}

const double *afm_synth_room_camera_path(const afm_synth_room_t *room, size_t *n) {
    if (!room) {
        if (n)
            *n = 0;
        return nullptr;
    }
    if (n)
        *n = room->path.size() / 3;
    return room->path.data();
}

} // extern "C"
