// afm-scan2cad's second source: furniture measured on a cloud whose points
// carry an NYU40 class and an object instance each (ScanNet's 3D-detection
// layout: PLY vertex properties `label` and `instance`), and the region
// labels derived from it (docs/labels.md, "Labels from object annotations").
#ifndef AFM_TOOLS_SCAN2CAD_OBJECTS_H
#define AFM_TOOLS_SCAN2CAD_OBJECTS_H

#include "afm/afm.h"
#include "surfaces.h"

#include <cstdint>
#include <string>
#include <vector>

namespace scan2cad {

// NYU40 classes of seats and work surfaces (besides kChair, kTable), and
// of what makes a cabinet a counter.
constexpr uint32_t kCabinet = 3, kSofa = 6, kCounter = 12, kDesk = 14, kSink = 34;

struct ObjectParams {
    size_t min_points = 40;          // instances with fewer points are skipped
    double floor_radius = 1.5;       // the local floor: floor points within this of the object (plan), metres
    size_t floor_min_points = 30;    // fewer: the room's median floor instead
    double seat_lo = 0.30, seat_hi = 0.90;    // seat search band above the local floor (stools, high chairs)
    double seat_share = 0.7;                  // the lowest layer with this share of the densest one
    double seat_min_side = 0.25;              // a narrower layer is no seat (a backrest's top)
    double sofa_hi = 0.60;                    // a sofa's seat is its lowest wide layer
    double top_lo = 0.35, top_hi = 1.25;      // work-surface search band
    double sink_beside = 0.10;       // a cabinet holds a sink whose centre is this near its top (plan), metres
    double sink_below = 0.35, sink_above = 0.10; // ... and this far under / over the top
    double back_above_seat = 0.10;   // backrest: points this far above the seat top (low backs are 0.3 m)
    size_t back_min_points = 20;     // and at least this many (and 10 % of the object's)
    bool level = false;              // rotate the cloud so that its floor is level first (afm/level.h)
};

struct Seat {
    uint32_t instance = 0, cls = 0;
    size_t points = 0;
    double floor_z = 0;
    bool has_seat = false, has_back = false;
    double seat_z = 0;           // seat top, metres (map frame)
    Rect seat;                   // the seat's extent, along `heading` (sofas: along their depth)
    double heading = 0;          // radians: facing away from the backrest (valid with has_back)
    std::vector<Sample> top;     // the seat layer's points (to measure it along another heading)
};

struct Surface {
    uint32_t instance = 0, cls = 0;
    size_t points = 0;
    double floor_z = 0;
    bool has_top = false;
    double top_z = 0;            // the highest wide horizontal layer, metres
    Rect top;                    // its extent (minimum-area rectangle)
    uint32_t sink = 0;           // a cabinet: the instance of the sink in its top (it is a counter then)
};

struct ObjectRoom {
    double floor_z = 0;
    size_t floor_points = 0;
    bool levelled = false;           // ObjectParams::level: the cloud was levelled by `level`
    afm_level_t level{};
    std::vector<Seat> seats;         // chairs and sofas
    std::vector<Surface> surfaces;   // tables, desks, counters and cabinets that hold a sink
};

// Loads path (classes from `label`, instances from `instance`) and
// measures every seat and work surface. Throws naming the file when it has
// no classes, no instances or no floor.
ObjectRoom measure_objects(const std::string &path, const ObjectParams &p);

struct RuleParams {
    double reach = 0.60;               // seat centre to a work surface, metres (as for Scan2CAD)
    double sit_top_lo = 0.55, sit_top_hi = 1.10;    // a surface one works at seated (tops above the floor)
    double stand_top_lo = 0.85, stand_top_hi = 1.10; // ... standing (thesis Table 5.2's counters)
    double two_desks_angle = 1.5707963267948966;    // two surfaces within reach this far apart: ambiguous
    double under = 0.10;               // a seat centre this far inside a top's edge is pushed under it
    double beside = 1.20;              // a chair this near a work surface but out of reach: ambiguous
    double min_edge = 0.40;            // standing places along edges at least this long, metres
    double min_work_area = 0.30;       // m²: a smaller top (a side table, a nightstand) makes the seat at it ambiguous
};

// One decision of the rules, for the report and the picture.
struct Decision {
    std::string object;        // "chair 12", "table 5"
    std::string affordance;    // the label's affordance, or "" when none
    bool dont_care = false;    // an ambiguous place: don't-care labels, neither positive nor negative
    std::string why;
};

// "chair 12", "cabinet 5": an object as the report and the labels' sources name it.
std::string object_name(uint32_t cls, uint32_t instance);

// The region labels of a measured room (docs/labels.md gives the rule).
std::vector<afm_region_label_t> object_labels(const ObjectRoom &room, const RuleParams &p,
                                              std::vector<Decision> &decisions);

} // namespace scan2cad

#endif
