// Library types ↔ LCM messages (convert.h).
#include "convert.h"

#include <cctype>
#include <cmath>

namespace afmd {

std::string scan_from_message(const afm::scan_t &m, const ScanLimits &lim, Scan &out, int64_t *bad_points) {
    if (m.frame != lim.frame)
        return "frame '" + m.frame + "' is not the map frame '" + lim.frame + "'";
    if (m.npoints <= 0)
        return "no points";
    if (m.npoints > lim.max_points)
        return std::to_string(m.npoints) + " points, more than the limit of " + std::to_string(lim.max_points);
    const size_t n = static_cast<size_t>(m.npoints);
    if (m.x.size() != n || m.y.size() != n || m.z.size() != n)
        return "x, y, z do not hold npoints values each";
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(m.sensor_position[i]))
            return "sensor_position is not finite";
    for (int i = 0; i < 4; ++i)
        if (!std::isfinite(m.sensor_orientation[i]))
            return "sensor_orientation is not finite";
    if (!std::isfinite(m.max_range))
        return "max_range is not finite";
    for (int i = 0; i < 3; ++i)
        if (std::fabs(m.sensor_position[i]) > lim.max_extent)
            return "sensor_position is more than " + std::to_string(lim.max_extent) +
                   " m from the map's origin (--max-extent)";
    Scan s;
    s.utime = m.utime;
    for (int i = 0; i < 3; ++i)
        s.origin[i] = m.sensor_position[i];
    s.max_range = m.max_range > 0 ? std::min<double>(m.max_range, lim.max_range) : lim.max_range;
    const double r2 = s.max_range * s.max_range;
    s.xyz.reserve(3 * n);
    int64_t bad = 0;
    for (size_t i = 0; i < n; ++i) {
        const double dx = m.x[i] - s.origin[0], dy = m.y[i] - s.origin[1], dz = m.z[i] - s.origin[2];
        if (!std::isfinite(m.x[i]) || !std::isfinite(m.y[i]) || !std::isfinite(m.z[i]) ||
            !(dx * dx + dy * dy + dz * dz <= r2)) {
            ++bad; // NaN, infinite or out of range: dropped, counted
            continue;
        }
        s.xyz.push_back(m.x[i]);
        s.xyz.push_back(m.y[i]);
        s.xyz.push_back(m.z[i]);
    }
    if (bad_points)
        *bad_points = bad;
    if (s.xyz.empty())
        return "no finite point";
    out = std::move(s);
    return "";
}

afm::affordance_grid_t grid_message(const afm_map_t *map, size_t a, int64_t utime, const std::string &frame) {
    afm_grid_t like, theta;
    afm_map_layer(map, a, AFM_MAP_LIKELIHOOD, &like);
    afm_map_layer(map, a, AFM_MAP_THETA, &theta);
    afm::affordance_grid_t m;
    m.utime = utime;
    m.frame = frame;
    m.affordance = afm_map_name(map, a);
    m.resolution = like.resolution;
    m.origin_x = like.origin_x;
    m.origin_y = like.origin_y;
    m.nx = like.nx;
    m.ny = like.ny;
    m.likelihood.assign(static_cast<size_t>(like.ny), std::vector<int16_t>(static_cast<size_t>(like.nx)));
    m.theta.assign(static_cast<size_t>(like.ny), std::vector<int16_t>(static_cast<size_t>(like.nx)));
    for (int iy = 0; iy < like.ny; ++iy)
        for (int ix = 0; ix < like.nx; ++ix) {
            const size_t c = static_cast<size_t>(iy) * like.nx + ix;
            const float p = like.cells[c], t = theta.cells[c];
            m.likelihood[iy][ix] = std::isfinite(p)
                                       ? static_cast<int16_t>(std::lround(std::clamp(p, 0.0f, 1.0f) *
                                                                          afm::affordance_grid_t::LIKELIHOOD_SCALE))
                                       : afm::affordance_grid_t::LIKELIHOOD_NONE;
            m.theta[iy][ix] = std::isfinite(t) ? static_cast<int16_t>(std::lround(
                                                     t * afm::affordance_grid_t::THETA_SCALE))
                                               : afm::affordance_grid_t::THETA_NONE;
        }
    return m;
}

afm::obstacle_grid_t obstacle_message(const afm_grid_t &g, double band_min, double band_max, int64_t utime,
                                      const std::string &frame) {
    afm::obstacle_grid_t m;
    m.utime = utime;
    m.frame = frame;
    m.resolution = g.resolution;
    m.origin_x = g.origin_x;
    m.origin_y = g.origin_y;
    m.band_min = band_min;
    m.band_max = band_max;
    m.nx = g.nx;
    m.ny = g.ny;
    m.cells.assign(static_cast<size_t>(g.ny), std::vector<int8_t>(static_cast<size_t>(g.nx)));
    for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix)
            m.cells[iy][ix] = g.cells[static_cast<size_t>(iy) * g.nx + ix] >= 0.5f
                                  ? int8_t(afm::obstacle_grid_t::BLOCKED)
                                  : int8_t(afm::obstacle_grid_t::FREE);
    return m;
}

afm::skeleton_map_t skeleton_message(const afm_map_t *map, int64_t utime, const std::string &frame) {
    afm::skeleton_map_t m;
    m.utime = utime;
    m.frame = frame;
    m.naffordances = static_cast<int16_t>(afm_map_count(map));
    for (size_t a = 0; a < afm_map_count(map); ++a) {
        m.affordances.push_back(afm_map_name(map, a));
        const afm_map_skeleton_t *s;
        size_t n;
        afm_map_skeletons(map, a, &s, &n);
        for (size_t i = 0; i < n; ++i) {
            m.affordance.push_back(static_cast<int16_t>(a));
            m.x.push_back(s[i].x);
            m.y.push_back(s[i].y);
            m.z.push_back(s[i].z);
            m.theta.push_back(s[i].theta);
            m.score.push_back(s[i].score);
            m.probability.push_back(s[i].probability);
            m.collides.push_back(static_cast<int8_t>(s[i].collides));
        }
    }
    m.nskeletons = static_cast<int32_t>(m.x.size());
    return m;
}

std::string grid_channel(const std::string &prefix, const std::string &name) {
    std::string c = prefix + "GRID_";
    for (char ch : name)
        c += ch == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return c;
}

} // namespace afmd
