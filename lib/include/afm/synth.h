/* afm/synth.h — synthetic furnished rooms with exact ground truth: a
 * procedural room (walls, doors, parametric furniture, clutter) made of
 * primitives, the point cloud a person walking through it with an RGB-D
 * camera would have reconstructed, and region labels (afm/labels.h) derived
 * from the furniture. See docs/synth.md.
 *
 * Everything is a pure function of the parameters: the same seed gives a
 * byte-identical room and cloud on every run and machine (afm's own RNG, no
 * threads), so rooms are a reproducible benchmark.
 *
 * Frame: metres, z up, the floor at z = 0, the room's interior spanning
 * [0, size_x] × [0, size_y]; yaw θ = 0 faces +x. A furniture item's "front"
 * (where a person sits or stands) is its local +x.
 *
 * Thread contract: an afm_synth_room_t is immutable once created; any number
 * of threads may read it concurrently. Creating rooms is reentrant.
 */
#ifndef AFM_SYNTH_H
#define AFM_SYNTH_H

#include <stddef.h>
#include <stdint.h>

#include "afm/cloud.h"
#include "afm/common.h"
#include "afm/labels.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The kinds of room. New kinds are only ever added at the end. */
typedef enum {
    AFM_ROOM_OFFICE = 0,   /* desks with monitors, office chairs, cabinets, a meeting table */
    AFM_ROOM_LIVING = 1,   /* sofas, armchairs, coffee table, TV unit, shelves */
    AFM_ROOM_WORKSHOP = 2, /* workbenches, racks, tall stools */
    AFM_ROOM_KITCHEN = 3   /* counters, an island with bar stools, a table with chairs */
} afm_room_kind_t;

#define AFM_ROOM_KIND_COUNT 4

/* Returns the short name of a room kind ("office", "living", "workshop",
 * "kitchen"), or NULL for a value outside the enum. */
AFM_API const char *afm_room_kind_name(int kind);

/* Looks a room kind up by its short name. Returns 0 and stores it in *kind,
 * or AFM_ENOTFOUND (AFM_EINVAL on NULL). */
AFM_API int afm_room_kind_from_name(const char *name, afm_room_kind_t *kind);

/* Tunables of a synthetic room and its scan. */
typedef struct {
    /* What to furnish: an afm_room_kind_t. Default AFM_ROOM_OFFICE. An int, so
     * that a bad value from C is an error, not undefined behaviour in C++. */
    int kind;
    /* Seed of every random choice. Default 1. */
    uint64_t seed;
    /* Interior side lengths are drawn uniformly in [room_min, room_max],
     * metres. Defaults 4.0 and 8.0. Range [3, 10], room_min <= room_max. */
    double room_min, room_max;
    /* Wall height drawn in [wall_min, wall_max], metres. Defaults 2.4 and
     * 3.0. Range [2.2, 4]. */
    double wall_min, wall_max;
    /* 1: add a ceiling (real scans usually lack it). Default 0. */
    int ceiling;
    /* The camera: image size in pixels (default 160 × 120, a Kinect-class
     * 640 × 480 frame subsampled by 4, which the thinning below makes
     * equivalent) and horizontal field of view in radians (default 1.01,
     * 58°; the vertical follows from the aspect ratio). Range: 8..2048
     * pixels, fov in [0.3, 2.5]. */
    int image_width, image_height;
    double fov_h;
    /* Camera height drawn per viewpoint in [cam_height_min, cam_height_max]
     * metres (defaults 1.2 and 1.7), pitched down by an angle drawn in
     * [pitch_min, pitch_max] radians (defaults 0.25 and 0.70). */
    double cam_height_min, cam_height_max;
    double pitch_min, pitch_max;
    /* Distance between viewpoints along the walked path, metres. Default
     * 0.6. Range [0.1, 5]. At each viewpoint the camera looks in
     * views_per_stop directions spread over a full turn (default 6). */
    double view_spacing;
    int views_per_stop;
    /* Depth range of the sensor, metres. Defaults 0.5 and 4.0. */
    double range_min, range_max;
    /* Depth noise σ(d) = noise_a + noise_b·(d − 0.4)² metres along the ray
     * (Nguyen, Izadi & Lovell 2012, for the Kinect). Defaults 0.0012 and
     * 0.0019. Set both to 0 for a noise-free cloud. */
    double noise_a, noise_b;
    /* Probability that a pixel on a glossy surface (monitor screens) returns
     * nothing. Default 0.85 (§3.4.1.2: screens are mostly missing). */
    double glossy_dropout;
    /* Probability that a pixel on a thin part (legs, rods thinner than
     * 3 cm) returns nothing. Default 0.4. */
    double thin_dropout;
    /* Probability that any other pixel returns nothing. Default 0.02. */
    double dropout;
    /* The merged points are thinned to one point (the mean) per cube of this
     * edge, metres, like a reconstruction's resolution. Default 0.02. Range
     * [0.005, 0.2]. */
    double voxel;
    /* A voxel keeps its point only when at least this many returns fell in
     * it, as a reconstruction drops surfaces seen once (mostly far-range
     * noise). Default 2. Range [1, 1000]. */
    int min_returns;
    /* 1: also keep each camera stop's own scan (its views' returns thinned
     * to one point per `voxel`, with the stop as sensor origin) for
     * afm_synth_room_stop_scan — what a robot streams as it walks, e.g. to
     * afmd. Default 0 (they cost memory). */
    int keep_stop_scans;
    /* When > 0 and the thinned cloud has more points, a uniformly random
     * subset of this many is kept (drawn from the seed): the density of the
     * sparse clouds many maps and detectors keep (the real rooms of
     * ../shared/data/scannet-rooms/ have 50 000 points; a room here has
     * about 225 000). Labels do not change. Default 0 (every point).
     * Range [0, 100 000 000]. */
    uint64_t max_points;
    /* Probability that an office chair pushed to a desk or table stands
     * swivelled 25-80 degrees on its five-star base, as office chairs are
     * left; its sitting-working label still faces the desk (a person turns
     * the chair to sit; the real rooms' labels follow the same rule).
     * Default 0 (every chair square to its desk). Range [0, 1]. */
    double swivel;
    /* 1: chairs' seats 0.36-0.52 m and desks' and tables' tops 0.62-0.84 m
     * high, the spread measured on the real rooms (afm-scan2cad's reports:
     * seats 0.34-0.49 m, tops 0.63-0.86 m), instead of standard furniture's
     * 0.42-0.47 and 0.70-0.76 m. Default 0. */
    int real_heights;
    /* 1: the bar stools at a kitchen island are labelled sitting-working,
     * facing the island, hands on its top, feet anywhere from the floor to
     * 0.15 m under the seat (a footrest); their seats (0.62-0.72 m) are
     * above the seated templates' band and are reached through the pose
     * grid's seat levels (afm_pose_grid_t.seat_levels). The stools stand
     * pulled out 0.15 m from the island's edge, knees under its overhang,
     * instead of tucked under it. Default 0 (stools unlabelled and tucked
     * in, as in the benchmark rooms). */
    int bar_stools;
    /* When >= 0: the room's cloud is what camera frame `single_view` of the
     * walk (frames numbered from 0 in the order cast, views_per_stop per
     * stop) saw, alone: a robot's one RGB-D frame instead of a fused room,
     * its returns thinned to one point per `voxel` (min_returns does not
     * apply), with the camera as the cloud's sensor origin. Labels are
     * derived as for the full scan, over the scene of this view.
     * afm_synth_room_view_camera gives the camera's pose. Default -1 (the
     * whole walk). Range [-1, 100 000]; a frame past the walk's last is
     * AFM_ERANGE. */
    int single_view;
    /* The gap between the seat's front edge and the desk's or table's edge
     * of a chair pushed to it, drawn uniformly from [chair_gap_min,
     * chair_gap_max] metres. The defaults 0.10-0.18 m are a chair drawn up
     * to work (knees and elbows clear the top); unused chairs stand
     * anywhere from touching the edge to pulled back, and the label rule of
     * real scans (docs/labels.md) calls a chair sitting-working up to 0.60 m
     * from its seat centre to the top, a gap of about 0.40 m: 0.00-0.40
     * spreads the rooms so. Range 0 <= min <= max <= 0.60. */
    double chair_gap_min;
    double chair_gap_max;
} afm_synth_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_synth_params_default(afm_synth_params_t *p);

/* Kinds of primitive. */
typedef enum {
    AFM_PRIM_BOX = 0,     /* an oriented box: yaw about z only */
    AFM_PRIM_CYLINDER = 1 /* a vertical cylinder: size[0] is the radius */
} afm_prim_type_t;

/* A primitive of the room. */
typedef struct {
    afm_prim_type_t type;
    double center[3];  /* metres; the box's or cylinder's centre */
    double size[3];    /* box: full extents along its local x, y, z; cylinder: radius, radius, height */
    double yaw;        /* box: rotation about z, radians */
    int item;          /* index of the furniture item it belongs to, or -1 (floor, walls) */
    int glossy;        /* 1: a screen, mostly missing from the scan */
} afm_synth_prim_t;

/* Kinds of furniture item; afm_synth_item_kind_name() names them. New kinds
 * are only ever added at the end. */
typedef enum {
    AFM_ITEM_SOFA = 0,
    AFM_ITEM_ARMCHAIR = 1,
    AFM_ITEM_COFFEE_TABLE = 2,
    AFM_ITEM_TV_UNIT = 3,
    AFM_ITEM_SHELF = 4,
    AFM_ITEM_DESK = 5,
    AFM_ITEM_OFFICE_CHAIR = 6,
    AFM_ITEM_CABINET = 7,
    AFM_ITEM_MEETING_TABLE = 8,
    AFM_ITEM_CHAIR = 9,
    AFM_ITEM_WORKBENCH = 10,
    AFM_ITEM_COUNTER = 11,
    AFM_ITEM_STOOL = 12,
    AFM_ITEM_RACK = 13,
    AFM_ITEM_MONITOR = 14,
    AFM_ITEM_KEYBOARD = 15,
    AFM_ITEM_CLUTTER = 16, /* boxes, cups, books on surfaces */
    AFM_ITEM_BIN = 17,     /* bins and bags on the floor */
    AFM_ITEM_TABLE = 18    /* a dining or side table */
} afm_item_kind_t;

#define AFM_ITEM_KIND_COUNT 19

/* Returns the name of an item kind ("sofa", "office chair", ...), or NULL
 * for a value outside the enum. */
AFM_API const char *afm_synth_item_kind_name(int kind);

/* A furniture item: what it is and its footprint. */
typedef struct {
    afm_item_kind_t kind;
    char name[48];      /* e.g. "office chair 3", unique within the room */
    double cx, cy;      /* footprint centre, metres */
    double length;      /* footprint extent along the item's front direction (local x), metres */
    double width;       /* footprint extent across it (local y), metres */
    double yaw;         /* direction the item's front faces, radians */
    double z0, z1;      /* vertical extent, metres */
    /* Seats: the seat top's height; tables, desks, counters: the top's
     * height; 0 for other items. Metres. */
    double surface_z;
    /* Seats: 1 with a backrest. Chairs at a desk: the index of the desk it
     * faces and is pushed to, or -1 (turned away, or not at a desk). */
    int backrest, armrests;
    int faces_item;
    int on_item;        /* clutter, monitors: the item it stands on, or -1 */
} afm_synth_item_t;

/* Facts about a room. */
typedef struct {
    afm_room_kind_t kind;
    uint64_t seed;
    double size_x, size_y;   /* interior, metres */
    double wall_height;      /* metres */
    int n_doors;
    size_t n_items, n_prims;
    size_t n_viewpoints;     /* camera frames cast */
    uint64_t n_rays, n_returns; /* rays cast, and those that returned a point */
    size_t n_points;         /* points of the thinned cloud */
} afm_synth_info_t;

typedef struct afm_synth_room afm_synth_room_t;

/* Generates a room: layout, furniture, the simulated scan and its cloud.
 * params NULL means the defaults. Takes about a second for a 6 m room.
 * Returns a new room owned by the caller (free with afm_synth_room_destroy()),
 * or NULL on bad parameters (afm_error_detail() says which) or when out of
 * memory. */
AFM_API afm_synth_room_t *afm_synth_room_create(const afm_synth_params_t *params);

/* Frees a room. A no-op on NULL. */
AFM_API void afm_synth_room_destroy(afm_synth_room_t *room);

/* Copies the room's facts to *out. Returns 0 or AFM_EINVAL. */
AFM_API int afm_synth_room_info(const afm_synth_room_t *room, afm_synth_info_t *out);

/* The simulated scan, owned by the room (valid until it is destroyed). It has
 * no normals and no sensor origin: it was merged from many viewpoints. */
AFM_API const afm_cloud_t *afm_synth_room_cloud(const afm_synth_room_t *room);

/* Copies item i (0 <= i < n_items) to *out. Returns 0 or AFM_EINVAL. */
AFM_API int afm_synth_room_item(const afm_synth_room_t *room, size_t i, afm_synth_item_t *out);

/* Copies primitive i (0 <= i < n_prims) to *out. Returns 0 or AFM_EINVAL. */
AFM_API int afm_synth_room_prim(const afm_synth_room_t *room, size_t i, afm_synth_prim_t *out);

/* Door i (0 <= i < n_doors) as the segment of wall it opens, from (x0, y0)
 * to (x1, y1) on the interior wall face, metres, to out[4]. Returns 0 or
 * AFM_EINVAL. */
AFM_API int afm_synth_room_door(const afm_synth_room_t *room, int i, double out[4]);

/* The scan of camera stop i (i < the number of afm_synth_room_camera_path
 * stops) as a new cloud with the stop as its sensor origin, when the room
 * was made with keep_stop_scans; the caller owns it (afm_cloud_destroy()).
 * Returns 0, AFM_EINVAL (not kept, NULL) or AFM_ERANGE (no such stop);
 * AFM_EEMPTY when the stop saw nothing. */
AFM_API int afm_synth_room_stop_scan(const afm_synth_room_t *room, size_t i, afm_cloud_t **out);

/* The camera positions in walking order, 3 doubles each (metres), owned by
 * the room; their number in *n. One per stop, not per view direction. */
AFM_API const double *afm_synth_room_camera_path(const afm_synth_room_t *room, size_t *n);

/* The camera of a single-view room (afm_synth_params_t.single_view): the
 * row-major 4 × 4 transform from the room's frame into the camera's optical
 * frame (x right, y down, z forward, origin at the camera), as a depth
 * camera's driver gives its cloud. Returns 0, AFM_EINVAL (NULL, or not a
 * single-view room). */
AFM_API int afm_synth_room_view_camera(const afm_synth_room_t *room, double room_to_camera[16]);

/* Derives region labels from the furniture (docs/synth.md says how):
 * sitting-relaxing for sofas, armchairs and chairs turned away from their
 * desk; sitting-working for chairs facing a desk or table within reach, with
 * its top as work surface; standing-working in front of counters and
 * workbenches; bar stools get none (docs/synth.md: no built-in template sits
 * that high). Appends them to labels, which the caller owns. Returns 0,
 * AFM_EINVAL or AFM_ENOMEM. */
AFM_API int afm_synth_room_labels(const afm_synth_room_t *room, afm_labels_t *labels);

/* Draws the plan view of a room as a PNG (atomically): furniture footprints
 * filled by kind with a legend, walls, doors, the camera path, the region
 * labels of labels (hips, feet and work surface outlined, one colour per
 * affordance) and, when labels holds expanded poses, one small circle with a
 * stroke along θ per positive (x, y, θ) (any z). labels may be NULL.
 * pixels_per_metre: default when 0 is 80; range [10, 400]. Returns 0,
 * AFM_EINVAL or AFM_EIO. */
AFM_API int afm_synth_render_png(const afm_synth_room_t *room, const afm_labels_t *labels, int pixels_per_metre,
                                 const char *path);

#ifdef __cplusplus
}
#endif

#endif /* AFM_SYNTH_H */
