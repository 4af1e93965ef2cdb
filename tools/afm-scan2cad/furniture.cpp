// Measuring the floor, the table top and each chair's seat, backrest and
// heading on ScanNet's labelled mesh (NYU40 ids per vertex; afm gives every
// sample its face's majority label). The annotation only says which chair
// is where; everything afm's labels rest on is measured on the mesh itself.
#include "scan2cad.h"
#include "surfaces.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace scan2cad {
namespace {

// Distance from (x, y) to the nearest of pts that lies within half_angle
// of heading as seen from there (the part of the table a person sitting at
// (x, y) facing heading has in front of them), or -1 when none does.
double nearest_ahead(double x, double y, double heading, const std::vector<Sample> &pts, double half_angle) {
    double best = -1;
    for (const Sample &s : pts) {
        const double dx = s.x - x, dy = s.y - y, d = std::hypot(dx, dy);
        if (std::fabs(wrap(std::atan2(dy, dx) - heading)) <= half_angle && (best < 0 || d < best))
            best = d;
    }
    return best;
}

void measure_chair(Chair &ch, const std::vector<Sample> &pts, double floor_z, const Params &p) {
    ch.points = pts.size();
    ch.has_seat = dominant_surface(pts, floor_z + p.seat_lo, floor_z + p.seat_hi, ch.seat_z);
    if (!ch.has_seat)
        return;
    const std::vector<Sample> seat = surface_at(pts, ch.seat_z);
    double sx = 0, sy = 0, bx = 0, by = 0;
    size_t nb = 0;
    for (const Sample &s : seat)
        sx += s.x, sy += s.y;
    sx /= static_cast<double>(seat.size()), sy /= static_cast<double>(seat.size());
    for (const Sample &s : pts)
        if (s.z > ch.seat_z + p.back_above_seat)
            bx += s.x, by += s.y, ++nb;
    // A backrest needs enough samples for its centroid to mean something.
    ch.has_back = nb >= 50;
    if (!ch.has_back)
        return;
    bx /= static_cast<double>(nb), by /= static_cast<double>(nb);
    // A person sits facing away from the backrest.
    ch.heading_mesh = std::atan2(sy - by, sx - bx);
    ch.seat = extent_along(seat, ch.heading_mesh);
}

} // namespace

Room measure(const std::string &mesh_path, const std::vector<CadObject> &cad, const Params &p) {
    afm_load_params_t lp;
    afm_load_params_default(&lp);
    lp.mesh_sample_spacing = p.spacing;
    afm_cloud_t *raw = nullptr;
    if (afm_cloud_load(mesh_path.c_str(), AFM_FORMAT_AUTO, &lp, &raw) != AFM_OK)
        throw std::runtime_error(afm_error_detail());
    std::unique_ptr<afm_cloud_t, CloudDeleter> cloud(raw);
    const uint32_t *lab = afm_cloud_labels(cloud.get());
    const float *xyz = afm_cloud_points(cloud.get()), *nrm = afm_cloud_normals(cloud.get());
    if (!lab)
        throw std::runtime_error(mesh_path + ": the mesh has no per-vertex \"label\" (use ScanNet's *.labels.ply)");
    const size_t n = afm_cloud_size(cloud.get());
    std::vector<Sample> floor, table, chair;
    for (size_t i = 0; i < n; ++i) {
        // cos 25 degrees: the mesh's faces on a flat seat tilt a little.
        const bool horiz = nrm && std::fabs(nrm[3 * i + 2]) >= 0.906;
        const Sample s{xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], horiz};
        if (lab[i] == kFloor)
            floor.push_back(s);
        else if (lab[i] == kTable)
            table.push_back(s);
        else if (lab[i] == kChair)
            chair.push_back(s);
    }
    if (floor.empty())
        throw std::runtime_error(mesh_path + ": no sample is labelled floor (NYU40 id 2)");
    Room room;
    std::vector<double> fz;
    for (const Sample &s : floor)
        fz.push_back(s.z);
    room.floor_z = quantile(fz, 0.5);
    room.floor_points = floor.size();

    // The table: the annotated one nearest the labelled table samples'
    // centroid; its top is their dominant horizontal surface.
    if (table.empty())
        throw std::runtime_error(mesh_path + ": no sample is labelled table (NYU40 id 7)");
    Table &t = room.table;
    if (!dominant_surface(table, room.floor_z + p.table_lo, room.floor_z + p.table_hi, t.top_z))
        throw std::runtime_error(mesh_path + ": the table samples have no horizontal surface " +
                                 std::to_string(p.table_lo) + "-" + std::to_string(p.table_hi) +
                                 " m above the floor");
    const std::vector<Sample> top = surface_at(table, t.top_z);
    t.points = top.size();
    t.top = min_area_rect(top);
    double best = INFINITY;
    for (const CadObject &o : cad)
        if (o.catid == kTableCat) {
            const double d = std::hypot(o.centre.x() - t.top.cx, o.centre.y() - t.top.cy);
            if (d < best)
                best = d, t.cad = o.index;
        }

    // Chairs: each chair sample goes to the nearest annotated chair (in plan).
    std::vector<const CadObject *> chairs;
    for (const CadObject &o : cad)
        if (o.catid == kChairCat)
            chairs.push_back(&o);
    if (chairs.empty())
        throw std::runtime_error("the annotation has no chair (catid_cad " + std::string(kChairCat) + ")");
    std::vector<std::vector<Sample>> mine(chairs.size());
    for (const Sample &s : chair) {
        size_t k = 0;
        double dk = INFINITY;
        for (size_t j = 0; j < chairs.size(); ++j) {
            const double d = std::hypot(s.x - chairs[j]->centre.x(), s.y - chairs[j]->centre.y());
            if (d < dk)
                dk = d, k = j;
        }
        if (dk <= p.assign_radius)
            mine[k].push_back(s);
        else
            ++room.stray_chair_points;
    }
    for (size_t j = 0; j < chairs.size(); ++j) {
        Chair ch;
        ch.cad = chairs[j]->index;
        measure_chair(ch, mine[j], room.floor_z, p);
        room.chairs.push_back(ch);
    }

    // Which CAD axis is a chair's front: of the four horizontal ones (the
    // models are y-up, so +-x and +-z), the one closest to the headings
    // measured on the mesh, summed over all chairs.
    double best_score = -INFINITY;
    for (int a : {0, 2})
        for (int s : {1, -1}) {
            double score = 0;
            for (size_t j = 0; j < chairs.size(); ++j)
                if (room.chairs[j].has_back)
                    score += std::cos(chairs[j]->axis_yaw(a, s) - room.chairs[j].heading_mesh);
            if (score > best_score)
                best_score = score, room.front_axis = a, room.front_sign = s;
        }
    for (size_t j = 0; j < chairs.size(); ++j) {
        Chair &ch = room.chairs[j];
        ch.heading_cad = chairs[j]->axis_yaw(room.front_axis, room.front_sign);
        if (!ch.has_back)
            continue;
        ch.table_distance = nearest_ahead(ch.seat.cx, ch.seat.cy, ch.heading_mesh, top, p.facing_half_angle);
        ch.faces_table = ch.table_distance >= 0 && ch.table_distance <= p.reach;
    }
    return room;
}

} // namespace scan2cad
