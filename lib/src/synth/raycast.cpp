// Ray–primitive intersection and the BVH over the room's primitives.
#include "synth/raycast.h"

#include "synth/room_impl.h"

#include <algorithm>
#include <cmath>

namespace afm {
namespace synth {

double intersect(const afm_synth_prim_t &p, const double o[3], const double d[3], double tmin, double tmax) {
    const double ox = o[0] - p.center[0], oy = o[1] - p.center[1], oz = o[2] - p.center[2];
    const double hz = p.size[2] / 2;
    if (p.type == AFM_PRIM_BOX) {
        // Into the box's frame (yaw only), then the slab test.
        const double c = std::cos(p.yaw), s = std::sin(p.yaw);
        const double lo[3] = {c * ox + s * oy, -s * ox + c * oy, oz};
        const double ld[3] = {c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]};
        const double h[3] = {p.size[0] / 2, p.size[1] / 2, hz};
        double t0 = tmin, t1 = tmax;
        for (int a = 0; a < 3; ++a) {
            if (std::fabs(ld[a]) < 1e-15) {
                if (lo[a] < -h[a] || lo[a] > h[a])
                    return -1;
                continue;
            }
            double ta = (-h[a] - lo[a]) / ld[a], tb = (h[a] - lo[a]) / ld[a];
            if (ta > tb)
                std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            if (t0 > t1)
                return -1;
        }
        return t0 > tmin ? t0 : -1; // a ray starting inside sees nothing of it
    }
    // Vertical cylinder: the side (a quadratic in x, y), then the two caps.
    const double r = p.size[0];
    double best = -1;
    const double A = d[0] * d[0] + d[1] * d[1];
    if (A > 1e-15) {
        const double B = 2 * (ox * d[0] + oy * d[1]), C = ox * ox + oy * oy - r * r;
        const double disc = B * B - 4 * A * C;
        if (disc >= 0) {
            const double t = (-B - std::sqrt(disc)) / (2 * A);
            if (t > tmin && t < tmax && std::fabs(oz + t * d[2]) <= hz)
                best = t;
        }
    }
    if (std::fabs(d[2]) > 1e-15)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            const double t = (sgn * hz - oz) / d[2];
            if (t > tmin && t < tmax && (best < 0 || t < best)) {
                const double x = ox + t * d[0], y = oy + t * d[1];
                if (x * x + y * y <= r * r)
                    best = t;
            }
        }
    return best;
}

namespace {

bool box_hit(const float lo[3], const float hi[3], const double o[3], const double inv[3], double tmax) {
    double t0 = 0, t1 = tmax;
    for (int a = 0; a < 3; ++a) {
        double ta = (lo[a] - o[a]) * inv[a], tb = (hi[a] - o[a]) * inv[a];
        if (ta > tb)
            std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1)
            return false;
    }
    return true;
}

} // namespace

Bvh::Bvh(const std::vector<afm_synth_prim_t> &prims) : prims_(prims) {
    boxes_.resize(prims.size());
    for (size_t i = 0; i < prims.size(); ++i) {
        double c[4][2];
        prim_corners(prims[i], c);
        auto &b = boxes_[i];
        b = {1e300, 1e300, prims[i].center[2] - prims[i].size[2] / 2, -1e300, -1e300,
             prims[i].center[2] + prims[i].size[2] / 2};
        for (auto &q : c) {
            b[0] = std::min(b[0], q[0]), b[1] = std::min(b[1], q[1]);
            b[3] = std::max(b[3], q[0]), b[4] = std::max(b[4], q[1]);
        }
    }
    order_.resize(prims.size());
    for (size_t i = 0; i < order_.size(); ++i)
        order_[i] = static_cast<int>(i);
    if (!prims.empty())
        build(0, static_cast<int>(prims.size()));
}

int Bvh::build(int first, int count) {
    Node n{};
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (int i = first; i < first + count; ++i)
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], boxes_[static_cast<size_t>(order_[static_cast<size_t>(i)])][static_cast<size_t>(a)]);
            hi[a] = std::max(hi[a], boxes_[static_cast<size_t>(order_[static_cast<size_t>(i)])][static_cast<size_t>(a + 3)]);
        }
    for (int a = 0; a < 3; ++a) {
        // Rounded outwards so that float boxes never clip a primitive.
        n.lo[a] = std::nextafter(static_cast<float>(lo[a]), -1e30f);
        n.hi[a] = std::nextafter(static_cast<float>(hi[a]), 1e30f);
    }
    const int idx = static_cast<int>(nodes_.size());
    nodes_.push_back(n);
    if (count <= 4) {
        nodes_[static_cast<size_t>(idx)].left = -1;
        nodes_[static_cast<size_t>(idx)].first = first;
        nodes_[static_cast<size_t>(idx)].count = count;
        return idx;
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (hi[a] - lo[a] > hi[axis] - lo[axis])
            axis = a;
    auto centre = [&](int i) {
        const auto &b = boxes_[static_cast<size_t>(i)];
        return b[static_cast<size_t>(axis)] + b[static_cast<size_t>(axis + 3)];
    };
    const int mid = first + count / 2;
    // Ties broken by index: the tree, and so every hit, is the same everywhere.
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count, [&](int a, int b) {
        const double ca = centre(a), cb = centre(b);
        return ca < cb || (ca == cb && a < b);
    });
    const int l = build(first, mid - first);
    const int r = build(mid, first + count - mid);
    nodes_[static_cast<size_t>(idx)].left = l;
    nodes_[static_cast<size_t>(idx)].right = r;
    return idx;
}

bool Bvh::cast(const double o[3], const double d[3], double tmin, double tmax, Hit &hit) const {
    if (nodes_.empty())
        return false;
    double inv[3];
    for (int a = 0; a < 3; ++a)
        inv[a] = 1.0 / (std::fabs(d[a]) > 1e-300 ? d[a] : 1e-300);
    int stack[64], sp = 0;
    stack[sp++] = 0;
    bool found = false;
    double best = tmax;
    while (sp > 0) {
        const Node &n = nodes_[static_cast<size_t>(stack[--sp])];
        if (!box_hit(n.lo, n.hi, o, inv, best))
            continue;
        if (n.left < 0) {
            for (int i = n.first; i < n.first + n.count; ++i) {
                const int pi = order_[static_cast<size_t>(i)];
                const double t = intersect(prims_[static_cast<size_t>(pi)], o, d, tmin, best);
                // Equal t: the lower index wins, whatever the traversal order.
                if (t > 0 && (t < best || (t == best && found && pi < hit.prim))) {
                    best = t;
                    hit = {t, pi};
                    found = true;
                }
            }
        } else if (sp < 62) {
            stack[sp++] = n.left;
            stack[sp++] = n.right;
        }
    }
    return found;
}

} // namespace synth
} // namespace afm
