// Furniture geometry (surfaces.h).
#include "surfaces.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace scan2cad {

double wrap(double a) {
    a = std::remainder(a, 2 * kPi);
    return a <= -kPi ? a + 2 * kPi : a;
}

double quantile(std::vector<double> &v, double q) {
    const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

bool dominant_surface(const std::vector<Sample> &pts, double zlo, double zhi, double &z, Layer layer,
                      double share) {
    const double bin = 0.01;
    const int nb = static_cast<int>(std::ceil((zhi - zlo) / bin));
    if (nb <= 0)
        return false;
    std::vector<double> h(static_cast<size_t>(nb) + 2, 0.0);
    for (const Sample &s : pts)
        if (s.horizontal && s.z >= zlo && s.z < zhi)
            h[std::min(static_cast<size_t>((s.z - zlo) / bin), static_cast<size_t>(nb - 1)) + 1] += 1;
    std::vector<double> smooth(h.size(), 0.0);
    int best = -1;
    double best_v = 0;
    for (int i = 1; i <= nb; ++i) {
        smooth[static_cast<size_t>(i)] = h[static_cast<size_t>(i - 1)] + 2 * h[static_cast<size_t>(i)] +
                                         h[static_cast<size_t>(i + 1)];
        if (smooth[static_cast<size_t>(i)] > best_v)
            best_v = smooth[static_cast<size_t>(i)], best = i;
    }
    if (best < 0)
        return false;
    const int peak_bin = best;
    if (layer == Layer::highest)
        for (int i = nb; i > peak_bin; --i)
            if (smooth[static_cast<size_t>(i)] >= share * best_v) {
                best = i;
                break;
            }
    if (layer == Layer::lowest)
        for (int i = 1; i < peak_bin; ++i)
            if (smooth[static_cast<size_t>(i)] >= share * best_v) {
                best = i;
                break;
            }
    const double peak = zlo + (best - 0.5) * bin;
    std::vector<double> near;
    for (const Sample &s : pts)
        if (s.horizontal && std::fabs(s.z - peak) <= 0.03)
            near.push_back(s.z);
    z = quantile(near, 0.5);
    return true;
}

std::vector<Sample> surface_at(const std::vector<Sample> &pts, double z) {
    std::vector<Sample> out;
    for (const Sample &s : pts)
        if (s.horizontal && std::fabs(s.z - z) <= 0.03)
            out.push_back(s);
    return out;
}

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

double nearest_on_rect(const Rect &r, double x, double y, double &nx, double &ny) {
    const double c = std::cos(r.yaw), s = std::sin(r.yaw);
    const double u = c * (x - r.cx) + s * (y - r.cy), v = -s * (x - r.cx) + c * (y - r.cy);
    const double cu = std::clamp(u, -r.length / 2, r.length / 2), cv = std::clamp(v, -r.width / 2, r.width / 2);
    nx = r.cx + c * cu - s * cv;
    ny = r.cy + s * cu + c * cv;
    return std::hypot(u - cu, v - cv);
}

double heading_to_rect(const Rect &r, double x, double y) {
    double nx, ny;
    if (nearest_on_rect(r, x, y, nx, ny) > 1e-9)
        return std::atan2(ny - y, nx - x);
    const double c = std::cos(r.yaw), s = std::sin(r.yaw);
    const double u = c * (x - r.cx) + s * (y - r.cy), v = -s * (x - r.cx) + c * (y - r.cy);
    if (r.length / 2 - std::fabs(u) < r.width / 2 - std::fabs(v))
        return wrap(r.yaw + (u > 0 ? kPi : 0.0));
    return wrap(r.yaw + (v > 0 ? -kPi / 2 : kPi / 2));
}

bool inside_rect(const Rect &r, double x, double y) {
    double nx, ny;
    return nearest_on_rect(r, x, y, nx, ny) <= 1e-9;
}

Rect grown(const Rect &r, double d) {
    Rect g = r;
    g.length = std::max(0.0, r.length + 2 * d);
    g.width = std::max(0.0, r.width + 2 * d);
    return g;
}

} // namespace scan2cad
