// The synthetic room's internal representation and the stages that make it:
// layout (walls, doors, furniture as primitives), the simulated scan, and
// labels. Never installed.
#ifndef AFM_SRC_SYNTH_ROOM_IMPL_H
#define AFM_SRC_SYNTH_ROOM_IMPL_H

#include "afm/synth.h"

#include <cmath>
#include <array>
#include <cstdint>
#include <vector>

namespace afm {
namespace synth {

class Rng;

// An item as the generator keeps it: the public record plus what labels
// need. Seats: the seat top rectangle in the item's frame (x forward).
struct Item {
    afm_synth_item_t pub{};
    int group = -1;                 // items placed together (a desk and its chair)
    double seat_x0 = 0, seat_x1 = 0; // seat top along local x, metres
    double seat_w = 0;              // seat top across, metres
    // Tables, desks, counters: 1 when a person can stand at the front
    // (local +x) and work on the top.
    int stand_front = 0;
    // Counters: the part of the front, local y in [stand_y0, stand_y1], kept
    // free for standing (bar stools may take the rest).
    double stand_y0 = 0, stand_y1 = 0;
    // Chairs swivelled on their base (afm_synth_params_t.swivel): the yaw a
    // sitter faces, toward the desk; NaN when that is the chair's own yaw.
    double label_yaw = NAN;
};

// An axis-aligned-in-z box that furniture of other groups must stay out of
// (space in front of seats and counters, door swings, walkways).
struct Keepout {
    afm_synth_prim_t box; // type is always AFM_PRIM_BOX
    int group;
};

} // namespace synth
} // namespace afm

struct afm_synth_room {
    afm_synth_params_t params{};
    afm_synth_info_t info{};
    std::vector<afm::synth::Item> items;
    std::vector<afm_synth_prim_t> prims;
    std::vector<afm::synth::Keepout> keepouts;
    std::vector<std::array<double, 4>> doors; // x0 y0 x1 y1 on the interior wall face
    std::vector<double> path;                 // camera stops, 3 per stop
    afm_cloud_t *cloud = nullptr;             // owned
    std::vector<std::vector<float>> stop_scans; // per stop, when params.keep_stop_scans
    double view_eye[3] = {0, 0, 0};           // params.single_view: its camera's position,
    double view_yaw = 0, view_pitch = 0;      // heading and downward pitch, radians
    ~afm_synth_room();
};

namespace afm {
namespace synth {

// Footprint corners of a primitive (cylinders as their bounding square),
// counter-clockwise, metres.
void prim_corners(const afm_synth_prim_t &p, double out[4][2]);

// True when two primitives overlap by more than eps in 3D (SAT on the
// footprints, intervals in z). Touching is not overlapping.
bool prims_overlap(const afm_synth_prim_t &a, const afm_synth_prim_t &b, double eps = 1e-4);

// Checks parameters; throws Error(AFM_EINVAL) naming the field.
void check_params(const afm_synth_params_t &p);

// Walls, doors and furniture of the room's kind (layout.cpp + furniture.cpp).
void layout_room(afm_synth_room &room, Rng &rng);

// The walked camera path and the simulated scan (scan.cpp); sets room.cloud.
void scan_room(afm_synth_room &room);

} // namespace synth
} // namespace afm

#endif
