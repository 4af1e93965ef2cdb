// The measures of human-aware navigation on a path among people (thesis
// §7.5; afm/navsim.h): length, length and time inside personal space, and
// the least distance to a person, computed exactly on the polyline.
#include "afm/navsim.h"

#include "common/internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

extern "C" void afm_nav_measure_params_default(afm_nav_measure_params_t *p) {
    if (!p)
        return;
    p->personal_radius = 1.2;
    p->speed = 0.5;
}

namespace {

// Distance from c to the segment a–b.
double point_segment(const double a[2], const double b[2], const double c[2]) {
    const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / l2 : 0.0;
    t = std::min(1.0, std::max(0.0, t));
    return std::hypot(a[0] + t * dx - c[0], a[1] + t * dy - c[1]);
}

} // namespace

extern "C" int afm_nav_measure(const afm_path_t *path, const afm_map_skeleton_t *people, size_t n,
                               const afm_nav_measure_params_t *params, afm_nav_measures_t *out) {
    return afm::guard([&] {
        if (!path || !out || !path->xy || path->n == 0 || (n > 0 && !people))
            afm::fail(AFM_EINVAL, "afm_nav_measure: NULL argument or empty path");
        afm_nav_measure_params_t p;
        afm_nav_measure_params_default(&p);
        if (params)
            p = *params;
        if (!(p.personal_radius > 0) || !(p.personal_radius <= 100))
            afm::fail(AFM_EINVAL, "nav measures: personal_radius = %g m, expected (0, 100]", p.personal_radius);
        if (!(p.speed > 0) || !(p.speed <= 100))
            afm::fail(AFM_EINVAL, "nav measures: speed = %g m/s, expected (0, 100]", p.speed);
        for (size_t i = 0; i < 2 * path->n; ++i)
            if (!std::isfinite(path->xy[i]))
                afm::fail(AFM_EINVAL, "nav measures: path point %zu is not finite", i / 2);
        for (size_t k = 0; k < n; ++k)
            if (!std::isfinite(people[k].x) || !std::isfinite(people[k].y))
                afm::fail(AFM_EINVAL, "nav measures: person %zu is not at a finite position", k);
        const double r2 = p.personal_radius * p.personal_radius;
        afm_nav_measures_t m{};
        m.min_distance = std::numeric_limits<double>::infinity();
        std::vector<std::pair<double, double>> iv;
        for (size_t k = 0; k < n; ++k) {
            const double c[2] = {people[k].x, people[k].y};
            m.min_distance = std::min(m.min_distance, std::hypot(path->xy[0] - c[0], path->xy[1] - c[1]));
        }
        for (size_t i = 1; i < path->n; ++i) {
            const double *a = &path->xy[2 * i - 2], *b = &path->xy[2 * i];
            const double L = std::hypot(b[0] - a[0], b[1] - a[1]);
            m.length += L;
            if (L <= 0)
                continue;
            const double ux = (b[0] - a[0]) / L, uy = (b[1] - a[1]) / L;
            iv.clear();
            for (size_t k = 0; k < n; ++k) {
                const double c[2] = {people[k].x, people[k].y};
                m.min_distance = std::min(m.min_distance, point_segment(a, b, c));
                // |a + t·u − c|² <= r², t in [0, L].
                const double ex = c[0] - a[0], ey = c[1] - a[1];
                const double proj = ex * ux + ey * uy;
                const double disc = proj * proj - (ex * ex + ey * ey - r2);
                if (disc <= 0)
                    continue;
                const double s = std::sqrt(disc);
                const double t0 = std::max(0.0, proj - s), t1 = std::min(L, proj + s);
                if (t1 > t0)
                    iv.push_back({t0, t1});
            }
            std::sort(iv.begin(), iv.end());
            double covered = 0, lo = 0, hi = -1;
            for (const auto &q : iv) {
                if (q.first > hi) {
                    if (hi > lo)
                        covered += hi - lo;
                    lo = q.first;
                    hi = q.second;
                } else {
                    hi = std::max(hi, q.second);
                }
            }
            if (hi > lo)
                covered += hi - lo;
            m.personal_length += covered;
        }
        m.personal_time = m.personal_length / p.speed;
        *out = m;
    });
}
