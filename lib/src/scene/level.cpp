// Levelling a tilted scan (afm/level.h): the floor plane by RANSAC over a
// fixed subsample, refined by total least squares on its inliers, and the
// rotation that turns its normal onto +z.
//
// Written here rather than taken from a library: PCL, whose
// SACSegmentation does this, is not one of afm's dependencies, and the
// floor needs a score of its own (points under a plane count against it)
// that a generic plane fit does not have.
#include "afm/level.h"
#include "scene/level_impl.h"

#include "common/internal.h"
#include "common/splitmix64.h"
#include "io/cloud_impl.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

using afm::fail;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr size_t kSample = 20000;   // points the candidates are scored on
constexpr int kRefinements = 3;     // least-squares rounds on the inliers
constexpr double kColumn = 0.25;    // metres: candidates come from each column's lowest point
constexpr uint64_t kSeed = 0x6166'6d5f'6c65'7665ull; // "afm_leve": fixed, so the result is too

struct Plane {
    Eigen::Vector3d n; // unit, n.z() > 0
    double d;          // n · p + d = 0 on the plane
    double distance(const Eigen::Vector3d &p) const { return n.dot(p) + d; }
};

Eigen::Vector3d point(const afm_cloud &c, size_t i) {
    return Eigen::Vector3d(c.xyz[3 * i], c.xyz[3 * i + 1], c.xyz[3 * i + 2]);
}

void check(const afm_level_params_t &p) {
    if (!(p.max_tilt > 0 && p.max_tilt <= 45))
        fail(AFM_EINVAL, "levelling: max_tilt = %g degrees, expected (0, 45]", p.max_tilt);
    if (!(p.inlier > 0 && p.inlier <= 1))
        fail(AFM_EINVAL, "levelling: inlier = %g m, expected (0, 1]", p.inlier);
    if (!(p.below > 0 && p.below <= 10))
        fail(AFM_EINVAL, "levelling: below = %g m, expected (0, 10]", p.below);
    if (p.iterations < 1 || p.iterations > 1000000)
        fail(AFM_EINVAL, "levelling: iterations = %d, expected 1..1000000", p.iterations);
    if (!(p.min_share > 0 && p.min_share <= 1))
        fail(AFM_EINVAL, "levelling: min_share = %g, expected (0, 1]", p.min_share);
    if (!(p.max_under >= 0 && p.max_under <= 1))
        fail(AFM_EINVAL, "levelling: max_under = %g, expected [0, 1]", p.max_under);
}

// The best RANSAC candidate over the subsample, and its score's parts.
struct Candidate {
    Plane plane{Eigen::Vector3d::UnitZ(), 0};
    long score = 0;
    size_t inliers = 0, under = 0;
    bool found = false;
};

// The lowest point of every kColumn × kColumn column of the cloud, in
// column order. Where the floor shows, a column's lowest point is on it,
// tilted or not: three of them make a floor candidate far more often than
// three points of the whole cloud, of which the floor may be a tenth.
std::vector<Eigen::Vector3d> lowest_per_column(const afm_cloud &c) {
    const size_t n = c.xyz.size() / 3;
    double lo[2] = {INFINITY, INFINITY};
    for (size_t i = 0; i < n; ++i)
        for (int a = 0; a < 2; ++a)
            lo[a] = std::min(lo[a], static_cast<double>(c.xyz[3 * i + a]));
    std::unordered_map<uint64_t, size_t> low; // column → its lowest point
    low.reserve(n / 8 + 1);
    for (size_t i = 0; i < n; ++i) {
        const double fx = std::floor((c.xyz[3 * i] - lo[0]) / kColumn), fy = std::floor((c.xyz[3 * i + 1] - lo[1]) / kColumn);
        if (!(fx >= 0 && fy >= 0 && fx < 4e9 && fy < 4e9) || !std::isfinite(c.xyz[3 * i + 2]))
            continue; // not finite, or a cloud kilometres across: skip the point
        const auto r = low.emplace((static_cast<uint64_t>(fy) << 32) | static_cast<uint64_t>(fx), i);
        if (!r.second && c.xyz[3 * i + 2] < c.xyz[3 * r.first->second + 2])
            r.first->second = i;
    }
    // In column order, so that the candidates do not depend on the hash.
    std::vector<std::pair<uint64_t, size_t>> cells(low.begin(), low.end());
    std::sort(cells.begin(), cells.end());
    std::vector<Eigen::Vector3d> out;
    out.reserve(cells.size());
    for (const auto &cell : cells)
        out.push_back(point(c, cell.second));
    return out;
}

// A sensor stands at least this high over its floor (a camera on a robot
// or in a hand); a plane with the sensor under it is a wall or a ceiling.
constexpr double kSensorAbove = 0.2; // metres
// A candidate whose inliers fit a plane this many degrees steeper than
// max_tilt is a slice through a steeper surface.
constexpr double kSteeper = 10;

// Candidates from three of `from`, scored on the subsample s. When the
// cloud has a sensor origin (`sensor`, else NULL), only planes under it.
Candidate ransac(const std::vector<Eigen::Vector3d> &from, const std::vector<Eigen::Vector3d> &s,
                 const afm_level_params_t &p, const Eigen::Vector3d *sensor) {
    const double cos_max = std::cos(p.max_tilt * kPi / 180);
    afm::SplitMix64 rng{kSeed};
    Candidate best;
    for (int it = 0; it < p.iterations; ++it) {
        const Eigen::Vector3d &a = from[rng.below(from.size())], &b = from[rng.below(from.size())],
                              &c = from[rng.below(from.size())];
        Eigen::Vector3d n = (b - a).cross(c - a);
        const double len = n.norm();
        if (!(len > 1e-12))
            continue; // coincident or collinear points
        n /= len;
        if (n.z() < 0)
            n = -n;
        if (n.z() < cos_max)
            continue; // too steep to be a floor
        const Plane pl{n, -n.dot(a)};
        if (sensor && pl.distance(*sensor) < kSensorAbove)
            continue;
        size_t in = 0, under = 0;
        for (const Eigen::Vector3d &q : s) {
            const double dist = pl.distance(q);
            in += std::fabs(dist) <= p.inlier;
            under += dist < -p.below;
        }
        const long score = static_cast<long>(in) - 2 * static_cast<long>(under);
        if (!best.found || score > best.score) {
            best.plane = pl;
            best.score = score;
            best.inliers = in;
            best.under = under;
            best.found = true;
        }
    }
    return best;
}

// Total least squares on the cloud's points within `inlier` of pl: the
// normal is the covariance's smallest eigenvector. Returns the centroid.
Eigen::Vector3d refine(const afm_cloud &c, double inlier, Plane &pl, size_t &count) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    count = 0;
    const size_t n = c.xyz.size() / 3;
    for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d q = point(c, i);
        if (std::fabs(pl.distance(q)) > inlier)
            continue;
        sum += q;
        outer += q * q.transpose();
        ++count;
    }
    if (count < 3)
        return Eigen::Vector3d::Zero();
    const Eigen::Vector3d mean = sum / static_cast<double>(count);
    const Eigen::Matrix3d cov = outer / static_cast<double>(count) - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d nn = eig.eigenvectors().col(0); // eigenvalues ascending
    if (nn.z() < 0)
        nn = -nn;
    pl = Plane{nn.normalized(), 0};
    pl.d = -pl.n.dot(mean);
    return mean;
}

// The rotation turning unit vector n onto +z (Rodrigues).
Eigen::Matrix3d onto_z(const Eigen::Vector3d &n) {
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d axis = n.cross(z);
    const double s = axis.norm(), c = n.dot(z);
    if (s < 1e-15)
        return Eigen::Matrix3d::Identity();
    return Eigen::AngleAxisd(std::atan2(s, c), axis / s).toRotationMatrix();
}

} // namespace

namespace afm {
namespace level {

void estimate(const afm_cloud &c, const afm_level_params_t &p, afm_level_t &out) {
    const size_t n = c.xyz.size() / 3;
    if (n < 3)
        fail(AFM_ENOTFOUND, "levelling: the cloud has %zu points, a floor needs at least 3", n);
    // An even subsample (every point when there are few): the candidates'
    // cost does not grow with the cloud.
    std::vector<Eigen::Vector3d> s;
    const size_t m = std::min(n, kSample);
    s.reserve(m);
    for (size_t k = 0; k < m; ++k)
        s.push_back(point(c, static_cast<size_t>(static_cast<unsigned long long>(k) * n / m)));
    const std::vector<Eigen::Vector3d> from = lowest_per_column(c);
    if (from.size() < 3)
        fail(AFM_ENOTFOUND, "levelling: the cloud's points stand in %zu columns of %.2f m, a floor needs 3",
             from.size(), kColumn);
    const Eigen::Vector3d origin(c.origin[0], c.origin[1], c.origin[2]);
    Candidate best = ransac(from, s, p, c.has_origin ? &origin : nullptr);
    const double need = p.min_share * static_cast<double>(m);
    if (!best.found || static_cast<double>(best.inliers) < need)
        fail(AFM_ENOTFOUND,
             "levelling: no plane within %g degrees of horizontal holds %.0f%% of the points (the best held %zu of "
             "%zu sampled)",
             p.max_tilt, 100 * p.min_share, best.found ? best.inliers : 0, m);
    // A floor has the room above it. A plane with much of the cloud under
    // it is a wall seen from inside (a camera's frame, z forward, has its
    // far wall at the bottom) or a table top, not a floor.
    if (static_cast<double>(best.under) > p.max_under * static_cast<double>(m))
        fail(AFM_ENOTFOUND,
             "levelling: no floor within %g degrees of horizontal: the best plane (%zu of %zu sampled points) has "
             "%.0f%% of them more than %.2f m under it, a floor at most %.0f%%",
             p.max_tilt, best.inliers, m, 100.0 * static_cast<double>(best.under) / static_cast<double>(m), p.below,
             100 * p.max_under);
    // Each round fits the inliers of the last plane; a fit steeper than
    // max_tilt (a floor of a few points beside a ramp) is not taken.
    const double cos_max = std::cos(p.max_tilt * kPi / 180);
    Plane pl = best.plane;
    Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
    size_t count = 0;
    for (int r = 0; r < kRefinements; ++r) {
        Plane next = pl;
        size_t cnt = 0;
        const Eigen::Vector3d mean = refine(c, p.inlier, next, cnt);
        if (cnt < 3)
            break;
        pivot = mean; // the centroid of pl's inliers: on pl within `inlier`
        count = cnt;
        // The first fit far steeper than any floor allowed: the candidate
        // was a slice through a steeper surface (a camera's floor seen
        // along its optical axis, a wall), not a floor.
        if (r == 0 && !(next.n.z() >= std::cos((p.max_tilt + kSteeper) * kPi / 180)))
            fail(AFM_ENOTFOUND,
                 "levelling: no floor within %g degrees of horizontal: the best plane's points lie on a surface "
                 "%.0f degrees off it",
                 p.max_tilt, std::acos(std::min(1.0, std::fabs(next.n.z()))) * 180 / kPi);
        if (!(next.n.z() >= cos_max))
            break;
        pl = next;
    }
    if (count < 3)
        fail(AFM_ENOTFOUND, "levelling: the floor plane kept fewer than 3 points");
    if (!pl.n.allFinite() || !pivot.allFinite())
        fail(AFM_ENOTFOUND, "levelling: the floor plane is not finite (coordinates too large to fit one)");
    const Eigen::Matrix3d R = onto_z(pl.n);
    const Eigen::Vector3d t = pivot - R * pivot;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            out.transform[4 * i + j] = R(i, j);
        out.transform[4 * i + 3] = t(i);
        out.normal[i] = pl.n(i);
        out.pivot[i] = pivot(i);
    }
    out.transform[12] = out.transform[13] = out.transform[14] = 0;
    out.transform[15] = 1;
    out.tilt = std::acos(std::min(1.0, pl.n.z())) * 180 / kPi;
    out.floor_z = pivot.z();
    out.inliers = count;
}

} // namespace level
} // namespace afm

namespace {

void transform(afm_cloud &c, const double *T) {
    if (!T)
        fail(AFM_EINVAL, "afm_cloud_transform: NULL transform");
    for (int i = 0; i < 16; ++i)
        if (!std::isfinite(T[i]))
            fail(AFM_EINVAL, "afm_cloud_transform: entry %d is not finite", i);
    if (T[12] != 0 || T[13] != 0 || T[14] != 0 || T[15] != 1)
        fail(AFM_EINVAL, "afm_cloud_transform: the last row is not 0 0 0 1");
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            R(i, j) = T[4 * i + j];
        t(i) = T[4 * i + 3];
    }
    if (!((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-6) || !(R.determinant() > 0))
        fail(AFM_EINVAL, "afm_cloud_transform: the rotation part is not a rotation (orthonormal, determinant 1)");
    // Into a copy first: a point the transform takes out of float range
    // leaves the cloud as it was.
    const size_t n = c.xyz.size() / 3;
    std::vector<float> moved(c.xyz.size());
    for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d q = R * point(c, i) + t;
        for (int a = 0; a < 3; ++a) {
            // Checked before the cast: a double beyond float's range does
            // not convert (undefined behaviour, not infinity).
            if (!(std::fabs(q(a)) <= static_cast<double>(std::numeric_limits<float>::max())))
                fail(AFM_EINVAL, "afm_cloud_transform: point %zu leaves the range of float", i);
            moved[3 * i + a] = static_cast<float>(q(a));
        }
    }
    c.xyz.swap(moved);
    for (size_t i = 0; i + 2 < c.normals.size(); i += 3) {
        const Eigen::Vector3d q = R * Eigen::Vector3d(c.normals[i], c.normals[i + 1], c.normals[i + 2]);
        for (int a = 0; a < 3; ++a)
            c.normals[i + a] = static_cast<float>(q(a));
    }
    if (c.has_origin) {
        const Eigen::Vector3d o = R * Eigen::Vector3d(c.origin[0], c.origin[1], c.origin[2]) + t;
        for (int a = 0; a < 3; ++a)
            c.origin[a] = o(a);
    }
}

} // namespace

namespace afm {
namespace level {

afm_level_params_t checked(const afm_level_params_t *params) {
    afm_level_params_t p;
    afm_level_params_default(&p);
    if (params)
        p = *params;
    check(p);
    return p;
}

} // namespace level
} // namespace afm

using afm::level::checked;
using afm::level::estimate;

extern "C" {

void afm_level_params_default(afm_level_params_t *p) {
    if (!p)
        return;
    p->max_tilt = 20;
    p->inlier = 0.03;
    p->below = 0.10;
    p->iterations = 2000;
    p->min_share = 0.05;
    p->max_under = 0.10;
}

int afm_level_estimate(const afm_cloud_t *cloud, const afm_level_params_t *params, afm_level_t *out) {
    return afm::guard([&] {
        if (!cloud || !out)
            fail(AFM_EINVAL, "afm_level_estimate: NULL argument");
        afm_level_t r{};
        estimate(*cloud, checked(params), r);
        *out = r;
    });
}

int afm_cloud_transform(afm_cloud_t *cloud, const double transform_[16]) {
    return afm::guard([&] {
        if (!cloud)
            fail(AFM_EINVAL, "afm_cloud_transform: NULL cloud");
        transform(*cloud, transform_);
    });
}

int afm_cloud_level(afm_cloud_t *cloud, const afm_level_params_t *params, afm_level_t *out) {
    return afm::guard([&] {
        if (!cloud)
            fail(AFM_EINVAL, "afm_cloud_level: NULL cloud");
        afm_level_t r{};
        estimate(*cloud, checked(params), r);
        transform(*cloud, r.transform);
        if (out)
            *out = r;
    });
}

} // extern "C"
