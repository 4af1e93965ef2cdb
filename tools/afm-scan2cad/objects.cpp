// Seats and work surfaces measured on a cloud with per-point NYU40 classes
// and object instances (objects.h). The clouds are sparse (a few points per
// 10 cm cell) and have no normals, so every point counts as a horizontal
// sample: a seat or a table top is the densest layer of its object's
// heights, which a backrest or a leg is not: a seat is the lowest layer
// with half the densest one's points (armrests and a backrest's top are
// above it), a top the highest (a shelf is below it).
//
// A kitchen's counter is as often annotated as base cabinets (NYU40
// cabinet) as as a counter: the scans of one ScanNet kitchen (scene0003)
// have it either way. A cabinet is taken for a counter when a sink stands
// in its top; other cabinets (wardrobes, wall cabinets, a chest of drawers)
// are not work surfaces.
#include "objects.h"
#include "scan2cad.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

namespace scan2cad {
namespace {

using CloudPtr = std::unique_ptr<afm_cloud_t, CloudDeleter>;

CloudPtr load_with(const std::string &path, const char *property) {
    afm_load_params_t lp;
    afm_load_params_default(&lp);
    std::snprintf(lp.label_property, sizeof lp.label_property, "%s", property);
    afm_cloud_t *raw = nullptr;
    if (afm_cloud_load(path.c_str(), AFM_FORMAT_AUTO, &lp, &raw) != AFM_OK)
        throw std::runtime_error(afm_error_detail());
    CloudPtr c(raw);
    if (!afm_cloud_labels(c.get()))
        throw std::runtime_error(path + ": no per-point \"" + property +
                                 "\" (a cloud with NYU40 classes in `label` and object ids in `instance`)");
    return c;
}

// The median height of the floor points within radius of (x, y), or the
// room's floor when fewer than min_points are there: a scan that is not
// quite level keeps each object's seat height right.
double local_floor(const std::vector<Sample> &floor, double x, double y, double room_floor, const ObjectParams &p) {
    std::vector<double> z;
    for (const Sample &s : floor)
        if (std::hypot(s.x - x, s.y - y) <= p.floor_radius)
            z.push_back(s.z);
    return z.size() >= p.floor_min_points ? quantile(z, 0.5) : room_floor;
}

void centroid(const std::vector<Sample> &pts, double &x, double &y) {
    x = y = 0;
    for (const Sample &s : pts)
        x += s.x, y += s.y;
    x /= static_cast<double>(pts.size()), y /= static_cast<double>(pts.size());
}

void measure_seat(Seat &st, const std::vector<Sample> &pts, const ObjectParams &p) {
    const double hi = st.cls == kSofa ? p.sofa_hi : p.seat_hi;
    st.has_seat = dominant_surface(pts, st.floor_z + p.seat_lo, st.floor_z + hi, st.seat_z, Layer::lowest, p.seat_share);
    if (!st.has_seat)
        return;
    const std::vector<Sample> seat = surface_at(pts, st.seat_z);
    std::vector<Sample> back;
    for (const Sample &s : pts)
        if (s.z > st.seat_z + p.back_above_seat)
            back.push_back(s);
    st.has_back = back.size() >= std::max(p.back_min_points, pts.size() / 10);
    double sx, sy, bx = 0, by = 0;
    centroid(seat, sx, sy);
    if (st.has_back)
        centroid(back, bx, by);
    if (st.cls == kSofa) {
        // A sofa faces across its long side, away from its back.
        const Rect r = min_area_rect(seat);
        double h = wrap(r.yaw + kPi / 2);
        if (st.has_back && std::cos(h) * (sx - bx) + std::sin(h) * (sy - by) < 0)
            h = wrap(h + kPi);
        st.heading = h;
    } else {
        st.heading = st.has_back ? std::atan2(sy - by, sx - bx) : 0.0;
    }
    st.seat = extent_along(seat, st.heading);
    st.top = seat;
    // A layer one could not sit on: the top of a backrest whose seat the
    // camera did not see (a chair pushed under a desk).
    if (std::min(st.seat.length, st.seat.width) < p.seat_min_side)
        st.has_seat = false;
}

// A sink: its instance and its points' centroid.
struct Sink {
    uint32_t instance;
    double x, y, z;
};

// The instance of a sink in the top of su, 0 if none: its centroid within
// p.sink_beside of the top's rectangle in plan, and between p.sink_below
// under and p.sink_above over it (a basin is sunk into the top).
uint32_t sink_in(const std::vector<Sink> &sinks, const Surface &su, const ObjectParams &p) {
    for (const Sink &k : sinks)
        if (inside_rect(grown(su.top, p.sink_beside), k.x, k.y) && k.z >= su.top_z - p.sink_below &&
            k.z <= su.top_z + p.sink_above)
            return k.instance;
    return 0;
}

} // namespace

ObjectRoom measure_objects(const std::string &path, const ObjectParams &p) {
    const CloudPtr classes = load_with(path, "label"), instances = load_with(path, "instance");
    const size_t n = afm_cloud_size(classes.get());
    if (afm_cloud_size(instances.get()) != n)
        throw std::runtime_error(path + ": the class and instance loads disagree on the points");
    ObjectRoom room;
    if (p.level) {
        // Only the classes' cloud: its points are the ones measured.
        if (afm_cloud_level(classes.get(), nullptr, &room.level) != AFM_OK)
            throw std::runtime_error(path + ": cannot level: " + afm_error_detail());
        room.levelled = true;
    }
    const float *xyz = afm_cloud_points(classes.get());
    const uint32_t *cls = afm_cloud_labels(classes.get()), *inst = afm_cloud_labels(instances.get());
    std::vector<Sample> floor;
    std::map<uint32_t, std::vector<Sample>> objects;
    std::map<uint32_t, std::map<uint32_t, size_t>> votes; // instance -> class -> points
    for (size_t i = 0; i < n; ++i) {
        const Sample s{xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], true};
        if (cls[i] == kFloor)
            floor.push_back(s);
        if (inst[i] != 0) {
            objects[inst[i]].push_back(s);
            ++votes[inst[i]][cls[i]];
        }
    }
    if (floor.empty())
        throw std::runtime_error(path + ": no point is labelled floor (NYU40 id 2)");
    if (objects.empty())
        throw std::runtime_error(path + ": no point belongs to an object instance");
    std::vector<double> fz;
    for (const Sample &s : floor)
        fz.push_back(s.z);
    room.floor_z = quantile(fz, 0.5);
    room.floor_points = floor.size();
    // An instance's class: the one most of its points carry.
    std::map<uint32_t, uint32_t> class_of;
    std::vector<Sink> sinks;
    for (const auto &[id, pts] : objects) {
        size_t most = 0;
        for (const auto &[k, count] : votes[id])
            if (count > most)
                most = count, class_of[id] = k;
        if (class_of[id] == kSink) {
            Sink k{id, 0, 0, 0};
            centroid(pts, k.x, k.y);
            for (const Sample &q : pts)
                k.z += q.z;
            k.z /= static_cast<double>(pts.size());
            sinks.push_back(k);
        }
    }
    for (const auto &[id, pts] : objects) {
        const uint32_t c = class_of[id];
        const bool seat = c == kChair || c == kSofa,
                   surface = c == kTable || c == kDesk || c == kCounter || c == kCabinet;
        if ((!seat && !surface) || pts.size() < p.min_points)
            continue;
        double cx, cy;
        centroid(pts, cx, cy);
        const double f = local_floor(floor, cx, cy, room.floor_z, p);
        if (seat) {
            Seat st;
            st.instance = id, st.cls = c, st.points = pts.size(), st.floor_z = f;
            measure_seat(st, pts, p);
            room.seats.push_back(st);
        } else {
            Surface su;
            su.instance = id, su.cls = c, su.points = pts.size(), su.floor_z = f;
            su.has_top = dominant_surface(pts, f + p.top_lo, f + p.top_hi, su.top_z, Layer::highest);
            if (su.has_top)
                su.top = min_area_rect(surface_at(pts, su.top_z));
            if (c == kCabinet && !(su.has_top && (su.sink = sink_in(sinks, su, p))))
                continue;
            room.surfaces.push_back(su);
        }
    }
    return room;
}

} // namespace scan2cad
