// Measuring the floor, the table top and each chair's seat, backrest and
// heading on ScanNet's labelled mesh (NYU40 ids per vertex; afm gives every
// sample its face's majority label). The annotation only says which chair
// is where; everything afm's labels rest on is measured on the mesh itself.
#include "scan2cad.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace scan2cad {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Sample {
    double x, y, z;
    bool horizontal; // the face's normal within ~25 degrees of vertical
};

struct CloudDeleter {
    void operator()(afm_cloud_t *c) const { afm_cloud_destroy(c); }
};

double wrap(double a) {
    while (a > kPi)
        a -= 2 * kPi;
    while (a <= -kPi)
        a += 2 * kPi;
    return a;
}

// The q-quantile of v (v is reordered).
double quantile(std::vector<double> &v, double q) {
    const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

// The dominant horizontal surface among pts between zlo and zhi: the peak of
// a 1 cm histogram of the horizontal samples' heights (smoothed 1-2-1),
// refined to the median height within 3 cm of it. Returns false when there
// is no horizontal sample in the band.
bool dominant_surface(const std::vector<Sample> &pts, double zlo, double zhi, double &z) {
    const double bin = 0.01;
    const int nb = static_cast<int>(std::ceil((zhi - zlo) / bin));
    std::vector<double> h(static_cast<size_t>(nb) + 2, 0.0);
    for (const Sample &s : pts)
        if (s.horizontal && s.z >= zlo && s.z < zhi)
            h[static_cast<size_t>((s.z - zlo) / bin) + 1] += 1;
    int best = -1;
    double best_v = 0;
    for (int i = 1; i <= nb; ++i) {
        const double v = h[i - 1] + 2 * h[i] + h[i + 1];
        if (v > best_v)
            best_v = v, best = i;
    }
    if (best < 0)
        return false;
    const double peak = zlo + (best - 0.5) * bin;
    std::vector<double> near;
    for (const Sample &s : pts)
        if (s.horizontal && std::fabs(s.z - peak) <= 0.03)
            near.push_back(s.z);
    z = quantile(near, 0.5);
    return true;
}

// The horizontal samples within 3 cm of height z.
std::vector<Sample> surface_at(const std::vector<Sample> &pts, double z) {
    std::vector<Sample> out;
    for (const Sample &s : pts)
        if (s.horizontal && std::fabs(s.z - z) <= 0.03)
            out.push_back(s);
    return out;
}

// The rectangle along yaw holding the 2nd to 98th percentiles of pts (the
// mesh has stray faces; a percentile ignores them).
Rect extent_along(const std::vector<Sample> &pts, double yaw) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    std::vector<double> u, v;
    for (const Sample &p : pts) {
        u.push_back(c * p.x + s * p.y);
        v.push_back(-s * p.x + c * p.y);
    }
    const double u0 = quantile(u, 0.02), u1 = quantile(u, 0.98);
    const double v0 = quantile(v, 0.02), v1 = quantile(v, 0.98);
    const double um = (u0 + u1) / 2, vm = (v0 + v1) / 2;
    Rect r;
    r.cx = c * um - s * vm;
    r.cy = s * um + c * vm;
    r.length = u1 - u0;
    r.width = v1 - v0;
    r.yaw = yaw;
    return r;
}

// The smallest such rectangle over headings in 1 degree steps, turned so
// that `length` is the longer side (yaw in (-90, 90] degrees).
Rect min_area_rect(const std::vector<Sample> &pts) {
    Rect best;
    double best_area = INFINITY;
    for (int d = 0; d < 90; ++d) {
        const Rect r = extent_along(pts, d * kPi / 180);
        if (r.length * r.width < best_area - 1e-9)
            best_area = r.length * r.width, best = r;
    }
    if (best.width > best.length) {
        std::swap(best.length, best.width);
        best.yaw = wrap(best.yaw + kPi / 2);
    }
    if (best.yaw > kPi / 2)
        best.yaw -= kPi;
    return best;
}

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
