// Camera frame to afm frame; see frame.h.
#include "frame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace frame {

World level(const cad60::Frame &f) {
    World w;
    for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
        w.p[j][0] = f.p[j][2] / 1000.0f;
        w.p[j][1] = f.p[j][0] / 1000.0f;
        w.p[j][2] = f.p[j][1] / 1000.0f;
    }
    return w;
}

Up estimate_up(const std::vector<World> &standing) {
    // Normal equations of the ridge-regularised least squares in (a, b).
    double sxx = 0, sxy = 0, syy = 0, tx = 0, ty = 0;
    for (const World &w : standing) {
        double lx = 0, ly = 0;
        for (auto pr : {std::make_pair(AFM_JOINT_LEFT_HIP, AFM_JOINT_RIGHT_HIP),
                        std::make_pair(AFM_JOINT_LEFT_SHOULDER, AFM_JOINT_RIGHT_SHOULDER)}) {
            lx += static_cast<double>(w.p[pr.first][0]) - w.p[pr.second][0];
            ly += static_cast<double>(w.p[pr.first][1]) - w.p[pr.second][1];
        }
        double ll = std::hypot(lx, ly);
        if (ll < 1e-3)
            continue;
        lx /= ll;
        ly /= ll;
        double v[3];
        for (int c = 0; c < 3; ++c)
            v[c] = w.p[AFM_JOINT_NECK][c] - 0.5 * (static_cast<double>(w.p[AFM_JOINT_LEFT_FOOT][c]) +
                                                   w.p[AFM_JOINT_RIGHT_FOOT][c]);
        double vn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (vn < 0.3) // feet and neck collapsed: not a standing skeleton
            continue;
        double t = (v[0] * lx + v[1] * ly) / v[2]; // tangent of the sideways tilt
        sxx += lx * lx;
        sxy += lx * ly;
        syy += ly * ly;
        tx += t * lx;
        ty += t * ly;
    }
    Up up;
    up.observed_a = sxx;
    up.observed_b = syy;
    double n = sxx + syy;
    if (n <= 0)
        throw std::runtime_error("no standing frames to measure the vertical from (use --pitch)");
    up.frames = static_cast<size_t>(std::lround(n));
    // Ridge of 1% of the frame count: a bias of about 1% on a well-observed
    // direction, and zero for one that no frame constrains.
    const double lambda = 0.01 * n;
    double a11 = sxx + lambda, a22 = syy + lambda, det = a11 * a22 - sxy * sxy;
    up.a = (a22 * tx - sxy * ty) / det;
    up.b = (a11 * ty - sxy * tx) / det;
    return up;
}

Leveller::Leveller(const Up &up) {
    // Rodrigues rotation taking u = (a, b, 1)/|.| onto +z, about u x z.
    double u[3] = {up.a, up.b, 1.0};
    double un = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double &c : u)
        c /= un;
    double k[3] = {u[1], -u[0], 0.0}; // u x (0, 0, 1)
    double s = std::hypot(k[0], k[1]), c = u[2];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r[i][j] = i == j ? 1.0 : 0.0;
    if (s < 1e-15)
        return;
    for (double &x : k)
        x /= s;
    const double K[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double kk = 0;
            for (int m = 0; m < 3; ++m)
                kk += K[i][m] * K[m][j];
            r[i][j] += s * K[i][j] + (1 - c) * kk;
        }
}

World Leveller::apply(const World &in) const {
    World w;
    for (int j = 0; j < AFM_JOINT_COUNT; ++j)
        for (int i = 0; i < 3; ++i)
            w.p[j][i] = static_cast<float>(r[i][0] * in.p[j][0] + r[i][1] * in.p[j][1] + r[i][2] * in.p[j][2]);
    return w;
}

double floor_z(std::vector<float> lower_foot) {
    if (lower_foot.empty())
        throw std::logic_error("floor_z of no frames");
    // Lower median: no averaging, so the value is one of the recorded ones.
    size_t mid = (lower_foot.size() - 1) / 2;
    std::nth_element(lower_foot.begin(), lower_foot.begin() + static_cast<long>(mid), lower_foot.end());
    return static_cast<double>(lower_foot[mid]) - kFootAboveFloor;
}

} // namespace frame
