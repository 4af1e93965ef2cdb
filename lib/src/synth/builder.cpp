// Primitive geometry and the placement checks of Builder: furniture of a
// room never interpenetrates, and stays out of the space reserved in front
// of seats, counters and doors.
#include "synth/builder.h"

#include <algorithm>
#include <cmath>

namespace afm {
namespace synth {

void Pose2::apply(double lx, double ly, double &wx, double &wy) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    wx = x + c * lx - s * ly;
    wy = y + s * lx + c * ly;
}

Pose2 Pose2::child(double lx, double ly, double lyaw) const {
    Pose2 p{0, 0, yaw + lyaw};
    apply(lx, ly, p.x, p.y);
    return p;
}

void prim_corners(const afm_synth_prim_t &p, double out[4][2]) {
    const double yaw = p.type == AFM_PRIM_BOX ? p.yaw : 0;
    const double hx = p.type == AFM_PRIM_BOX ? p.size[0] / 2 : p.size[0];
    const double hy = p.type == AFM_PRIM_BOX ? p.size[1] / 2 : p.size[0];
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    for (int i = 0; i < 4; ++i) {
        out[i][0] = p.center[0] + c * sx[i] * hx - s * sy[i] * hy;
        out[i][1] = p.center[1] + s * sx[i] * hx + c * sy[i] * hy;
    }
}

namespace {

// Separating-axis test of two convex quadrilaterals: overlap deeper than eps
// along every edge normal of both.
bool quads_overlap(const double a[4][2], const double b[4][2], double eps) {
    const double(*q[2])[2] = {a, b};
    for (int k = 0; k < 2; ++k)
        for (int e = 0; e < 4; ++e) {
            const double *p0 = q[k][e], *p1 = q[k][(e + 1) % 4];
            const double nx = -(p1[1] - p0[1]), ny = p1[0] - p0[0];
            const double len = std::hypot(nx, ny);
            if (len < 1e-12)
                continue;
            double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
            for (int i = 0; i < 4; ++i) {
                const double pa = (a[i][0] * nx + a[i][1] * ny) / len, pb = (b[i][0] * nx + b[i][1] * ny) / len;
                amin = std::min(amin, pa), amax = std::max(amax, pa);
                bmin = std::min(bmin, pb), bmax = std::max(bmax, pb);
            }
            if (amax <= bmin + eps || bmax <= amin + eps)
                return false;
        }
    return true;
}

} // namespace

bool prims_overlap(const afm_synth_prim_t &a, const afm_synth_prim_t &b, double eps) {
    const double az0 = a.center[2] - a.size[2] / 2, az1 = a.center[2] + a.size[2] / 2;
    const double bz0 = b.center[2] - b.size[2] / 2, bz1 = b.center[2] + b.size[2] / 2;
    if (az1 <= bz0 + eps || bz1 <= az0 + eps)
        return false;
    if (a.type == AFM_PRIM_CYLINDER && b.type == AFM_PRIM_CYLINDER)
        return std::hypot(a.center[0] - b.center[0], a.center[1] - b.center[1]) < a.size[0] + b.size[0] - eps;
    double ca[4][2], cb[4][2];
    prim_corners(a, ca);
    prim_corners(b, cb);
    return quads_overlap(ca, cb, eps);
}

int Builder::item(afm_item_kind_t kind, const Pose2 &pose, double length, double width, int group) {
    Item it;
    it.pub.kind = kind;
    it.pub.cx = pose.x;
    it.pub.cy = pose.y;
    it.pub.yaw = std::remainder(pose.yaw, 2 * M_PI);
    it.pub.length = length;
    it.pub.width = width;
    it.pub.z0 = 1e9;
    it.pub.z1 = -1e9;
    it.pub.faces_item = -1;
    it.pub.on_item = -1;
    it.group = group;
    r_.items.push_back(it);
    poses_.push_back(pose);
    return static_cast<int>(r_.items.size() - 1);
}

void Builder::box(int it, double lx, double ly, double z0, double z1, double sx, double sy, double lyaw,
                  int glossy) {
    const Pose2 &pose = poses_[static_cast<size_t>(it)];
    afm_synth_prim_t p{};
    p.type = AFM_PRIM_BOX;
    pose.apply(lx, ly, p.center[0], p.center[1]);
    p.center[2] = (z0 + z1) / 2;
    p.size[0] = sx;
    p.size[1] = sy;
    p.size[2] = z1 - z0;
    p.yaw = std::remainder(pose.yaw + lyaw, 2 * M_PI);
    p.item = it;
    p.glossy = glossy;
    r_.prims.push_back(p);
    Item &item = at(it);
    item.pub.z0 = std::min(item.pub.z0, z0);
    item.pub.z1 = std::max(item.pub.z1, z1);
}

void Builder::cyl(int it, double lx, double ly, double z0, double z1, double rad) {
    const Pose2 &pose = poses_[static_cast<size_t>(it)];
    afm_synth_prim_t p{};
    p.type = AFM_PRIM_CYLINDER;
    pose.apply(lx, ly, p.center[0], p.center[1]);
    p.center[2] = (z0 + z1) / 2;
    p.size[0] = p.size[1] = rad;
    p.size[2] = z1 - z0;
    p.item = it;
    r_.prims.push_back(p);
    Item &item = at(it);
    item.pub.z0 = std::min(item.pub.z0, z0);
    item.pub.z1 = std::max(item.pub.z1, z1);
}

void Builder::keepout(int group, const Pose2 &pose, double x0, double x1, double y0, double y1) {
    Keepout k{};
    k.group = group;
    k.box.type = AFM_PRIM_BOX;
    pose.apply((x0 + x1) / 2, (y0 + y1) / 2, k.box.center[0], k.box.center[1]);
    k.box.center[2] = 1.0;
    k.box.size[0] = x1 - x0;
    k.box.size[1] = y1 - y0;
    k.box.size[2] = 2.0;
    k.box.yaw = pose.yaw;
    k.box.item = -1;
    r_.keepouts.push_back(k);
}

bool Builder::inside_room(const afm_synth_prim_t &p) const {
    double c[4][2];
    prim_corners(p, c);
    const double eps = 1e-6;
    for (auto &q : c)
        if (q[0] < -eps || q[1] < -eps || q[0] > r_.info.size_x + eps || q[1] > r_.info.size_y + eps)
            return false;
    return true;
}

bool Builder::valid_since(const Mark &m) const {
    const auto &P = r_.prims;
    const auto &K = r_.keepouts;
    auto group_of = [&](const afm_synth_prim_t &p) { return p.item < 0 ? -1 : r_.items[static_cast<size_t>(p.item)].group; };
    for (size_t i = m.prims; i < P.size(); ++i) {
        if (!inside_room(P[i]))
            return false;
        for (size_t j = 0; j < P.size(); ++j) {
            if (j >= m.prims && j >= i)
                break; // each new pair once
            if (P[j].item == P[i].item)
                continue; // an item's own parts touch and overlap by design
            if (prims_overlap(P[i], P[j]))
                return false;
        }
        for (size_t k = 0; k < m.keepouts; ++k)
            if (K[k].group != group_of(P[i]) && prims_overlap(P[i], K[k].box))
                return false;
    }
    for (size_t k = m.keepouts; k < K.size(); ++k) {
        if (!inside_room(K[k].box))
            return false;
        for (size_t j = 0; j < m.prims; ++j)
            if (P[j].item >= 0 && group_of(P[j]) != K[k].group && prims_overlap(P[j], K[k].box))
                return false;
    }
    return true;
}

void Builder::rollback(const Mark &m) {
    r_.items.resize(m.items);
    poses_.resize(m.items);
    r_.prims.resize(m.prims);
    r_.keepouts.resize(m.keepouts);
}

bool Builder::commit_or_rollback(const Mark &m) {
    if (valid_since(m))
        return true;
    rollback(m);
    return false;
}

} // namespace synth
} // namespace afm
