// The simulated scan: a person walks a loop through the room's free space
// with an RGB-D camera (1.2–1.7 m high, pitched down, looking around at each
// stop); every pixel's ray is cast against the primitives, its depth gets
// Kinect-like noise (σ grows with depth², Nguyen et al. 2012), glossy and
// thin parts mostly return nothing, and the merged points are thinned to one
// per voxel as a reconstruction would. What no viewpoint sees — under tables,
// behind sofas, under seats — is simply missing, as in real scans.
#include "common/internal.h"
#include "io/cloud_impl.h"
#include "synth/raycast.h"
#include "synth/rng.h"
#include "synth/room_impl.h"

#include <algorithm>
#include <cmath>

namespace afm {
namespace synth {
namespace {

constexpr double kCell = 0.10;        // free-space grid for the path, metres
constexpr double kPersonRadius = 0.30; // how far the walker keeps from furniture

// Distance in the plane from (x, y) to primitive p's footprint.
double footprint_distance(const afm_synth_prim_t &p, double x, double y) {
    const double dx = x - p.center[0], dy = y - p.center[1];
    if (p.type == AFM_PRIM_CYLINDER)
        return std::max(0.0, std::hypot(dx, dy) - p.size[0]);
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    const double lx = std::fabs(c * dx + s * dy) - p.size[0] / 2, ly = std::fabs(-s * dx + c * dy) - p.size[1] / 2;
    return std::hypot(std::max(lx, 0.0), std::max(ly, 0.0));
}

// Cells a walker may stand in: inside the room, clear of every piece of
// furniture that reaches below head height.
struct FreeGrid {
    int nx, ny;
    std::vector<uint8_t> free;
    bool at(int i, int j) const { return i >= 0 && j >= 0 && i < nx && j < ny && free[static_cast<size_t>(j * nx + i)]; }
};

FreeGrid free_grid(const afm_synth_room &r) {
    FreeGrid g;
    g.nx = static_cast<int>(r.info.size_x / kCell);
    g.ny = static_cast<int>(r.info.size_y / kCell);
    g.free.assign(static_cast<size_t>(g.nx * g.ny), 0);
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const double x = (i + 0.5) * kCell, y = (j + 0.5) * kCell;
            if (x < kPersonRadius || y < kPersonRadius || x > r.info.size_x - kPersonRadius ||
                y > r.info.size_y - kPersonRadius)
                continue;
            bool ok = true;
            for (const auto &p : r.prims)
                if (p.item >= 0 && p.center[2] - p.size[2] / 2 < 1.9 && footprint_distance(p, x, y) < kPersonRadius) {
                    ok = false;
                    break;
                }
            g.free[static_cast<size_t>(j * g.nx + i)] = ok;
        }
    return g;
}

// The free cell nearest to (x, y) within `reach` metres, as its centre.
bool nearest_free(const FreeGrid &g, double x, double y, double reach, double &fx, double &fy) {
    const int ci = static_cast<int>(x / kCell), cj = static_cast<int>(y / kCell), R = static_cast<int>(reach / kCell);
    double best = 1e300;
    for (int dj = -R; dj <= R; ++dj)
        for (int di = -R; di <= R; ++di) {
            const double d2 = di * di + dj * dj;
            if (d2 < best && g.at(ci + di, cj + dj)) {
                best = d2;
                fx = (ci + di + 0.5) * kCell;
                fy = (cj + dj + 0.5) * kCell;
            }
        }
    return best < 1e300;
}

// Stops along a loop inset from the walls, each moved to the nearest free
// cell, starting by the first door.
std::vector<std::array<double, 2>> plan_path(const afm_synth_room &r) {
    const FreeGrid g = free_grid(r);
    const double sx = r.info.size_x, sy = r.info.size_y, m = std::min(1.0, 0.3 * std::min(sx, sy));
    const double per = 2 * (sx - 2 * m) + 2 * (sy - 2 * m);
    const int n = std::max(4, static_cast<int>(per / r.params.view_spacing));
    std::vector<std::array<double, 2>> stops;
    for (int k = 0; k < n; ++k) {
        double s = per * k / n, x, y;
        const double a = sx - 2 * m, b = sy - 2 * m;
        if (s < a)
            x = m + s, y = m;
        else if ((s -= a) < b)
            x = sx - m, y = m + s;
        else if ((s -= b) < a)
            x = sx - m - s, y = sy - m;
        else
            x = m, y = sy - m - (s - a);
        double fx, fy;
        if (!nearest_free(g, x, y, 1.0, fx, fy))
            continue;
        if (!stops.empty() && std::hypot(fx - stops.back()[0], fy - stops.back()[1]) < 0.25)
            continue;
        stops.push_back({fx, fy});
    }
    if (stops.empty()) { // a crammed room: stand wherever is free, else the middle
        double fx = sx / 2, fy = sy / 2;
        nearest_free(g, sx / 2, sy / 2, std::max(sx, sy), fx, fy);
        stops.push_back({fx, fy});
    }
    if (!r.doors.empty()) {
        const double dx = (r.doors[0][0] + r.doors[0][2]) / 2, dy = (r.doors[0][1] + r.doors[0][3]) / 2;
        size_t first = 0;
        for (size_t i = 1; i < stops.size(); ++i)
            if (std::hypot(stops[i][0] - dx, stops[i][1] - dy) < std::hypot(stops[first][0] - dx, stops[first][1] - dy))
                first = i;
        std::rotate(stops.begin(), stops.begin() + static_cast<long>(first), stops.end());
    }
    return stops;
}

bool is_thin(const afm_synth_prim_t &p) {
    return p.type == AFM_PRIM_BOX ? std::min(p.size[0], p.size[1]) <= 0.0301 : 2 * p.size[0] <= 0.0301;
}

// Whether the patch of a glossy or thin primitive holding world point hp
// returns nothing. Such surfaces fail by material and angle, the same way
// from every viewpoint, so the choice is per 5 cm patch of the surface (a
// hash of seed, primitive and patch), not per ray: per-ray dropout would be
// filled in by the next frame, and screens would come out whole.
bool patch_missing(const afm_synth_prim_t &prim, uint64_t index, const double hp[3], uint64_t seed, double p) {
    const double dx = hp[0] - prim.center[0], dy = hp[1] - prim.center[1];
    const double c = std::cos(prim.yaw), s = std::sin(prim.yaw);
    const double local[3] = {c * dx + s * dy, -s * dx + c * dy, hp[2] - prim.center[2]};
    uint64_t h = seed ^ (index * 0x9e3779b97f4a7c15ull);
    for (double v : local)
        h = afm::splitmix64_mix(h) ^ static_cast<uint64_t>(static_cast<int64_t>(std::floor(v / 0.05)));
    return afm::unit53(afm::splitmix64_mix(h)) < p;
}

// One camera frame: appends the returns of every pixel to out.
void cast_frame(const afm_synth_room &r, const Bvh &bvh, const double eye[3], double yaw, double pitch, Rng &rng,
                std::vector<float> &out, uint64_t &rays, uint64_t &returns) {
    const afm_synth_params_t &p = r.params;
    const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
    const double f[3] = {cy * cp, sy * cp, -sp};  // optical axis, pitched down
    const double rt[3] = {sy, -cy, 0};            // image right
    const double up[3] = {cy * sp, sy * sp, cp};  // image up = right × forward
    const double tx = std::tan(p.fov_h / 2), ty = tx * p.image_height / p.image_width;
    for (int j = 0; j < p.image_height; ++j)
        for (int i = 0; i < p.image_width; ++i) {
            const double a = (2.0 * (i + 0.5) / p.image_width - 1) * tx, b = (1 - 2.0 * (j + 0.5) / p.image_height) * ty;
            // Unnormalised, with unit component along the axis: t is the
            // depth a depth camera reports.
            const double d[3] = {f[0] + a * rt[0] + b * up[0], f[1] + a * rt[1] + b * up[1],
                                 f[2] + a * rt[2] + b * up[2]};
            ++rays;
            Hit h;
            if (!bvh.cast(eye, d, 1e-6, p.range_max, h) || h.t < p.range_min)
                continue;
            const afm_synth_prim_t &prim = r.prims[static_cast<size_t>(h.prim)];
            const double u = rng.uniform(), n = rng.normal(); // drawn always: the stream never depends on a branch
            if (u < p.dropout)
                continue;
            if (prim.glossy || is_thin(prim)) {
                const double hp[3] = {eye[0] + h.t * d[0], eye[1] + h.t * d[1], eye[2] + h.t * d[2]};
                if (patch_missing(prim, static_cast<uint64_t>(h.prim), hp, p.seed,
                                  prim.glossy ? p.glossy_dropout : p.thin_dropout))
                    continue;
            }
            const double t = h.t + (p.noise_a + p.noise_b * (h.t - 0.4) * (h.t - 0.4)) * n;
            for (int k = 0; k < 3; ++k)
                out.push_back(static_cast<float>(eye[k] + t * d[k]));
            ++returns;
        }
}

// One point per voxel seen at least min_returns times: the mean of the
// returns in it, in voxel order.
std::vector<float> thin(const std::vector<float> &pts, double voxel, int min_returns) {
    struct Key {
        uint64_t key;
        uint32_t seq;
    };
    const size_t n = pts.size() / 3;
    std::vector<Key> keys(n);
    for (size_t i = 0; i < n; ++i) {
        uint64_t k = 0;
        for (int a = 0; a < 3; ++a) {
            // z is shifted by half a voxel so that the floor (z = 0) lies in
            // the middle of a layer, not on a boundary: its noisy points would
            // otherwise fill two layers where a reconstruction has one.
            const double v = std::floor((pts[3 * i + static_cast<size_t>(a)] + 4.0 + (a == 2 ? voxel / 2 : 0)) / voxel);
            const uint64_t c = static_cast<uint64_t>(std::min(std::max(v, 0.0), 2097151.0));
            k |= c << (21 * a);
        }
        keys[i] = {k, static_cast<uint32_t>(i)};
    }
    std::sort(keys.begin(), keys.end(),
              [](const Key &a, const Key &b) { return a.key < b.key || (a.key == b.key && a.seq < b.seq); });
    std::vector<float> out;
    for (size_t i = 0; i < n;) {
        size_t j = i;
        double s[3] = {0, 0, 0};
        for (; j < n && keys[j].key == keys[i].key; ++j)
            for (int a = 0; a < 3; ++a)
                s[a] += pts[3 * keys[j].seq + static_cast<size_t>(a)];
        if (j - i >= static_cast<size_t>(min_returns))
            for (int a = 0; a < 3; ++a)
                out.push_back(static_cast<float>(s[a] / static_cast<double>(j - i)));
        i = j;
    }
    return out;
}

// A uniformly random `keep` of the points, in their order (selection
// sampling, Knuth's Algorithm S: one pass, exactly `keep`, no index array).
std::vector<float> subsample(const std::vector<float> &pts, size_t keep, uint64_t seed) {
    Rng rng(seed, 7); // its own stream: the scan's draws stay as they were
    const size_t n = pts.size() / 3;
    std::vector<float> out;
    out.reserve(3 * keep);
    size_t chosen = 0;
    for (size_t i = 0; i < n && chosen < keep; ++i)
        if (static_cast<double>(n - i) * rng.uniform() < static_cast<double>(keep - chosen)) {
            out.insert(out.end(), pts.begin() + static_cast<long>(3 * i), pts.begin() + static_cast<long>(3 * i + 3));
            ++chosen;
        }
    return out;
}

} // namespace

void scan_room(afm_synth_room &r) {
    const afm_synth_params_t &p = r.params;
    Rng rng(p.seed, 2);
    const auto stops = plan_path(r);
    const double walker = rng.uniform(p.cam_height_min, p.cam_height_max);
    const Bvh bvh(r.prims);
    std::vector<float> raw;
    uint64_t rays = 0, returns = 0;
    size_t frame = 0;
    for (const auto &s : stops) {
        const double h = std::min(std::max(walker + rng.uniform(-0.04, 0.04), p.cam_height_min), p.cam_height_max);
        const double eye[3] = {s[0], s[1], h};
        r.path.insert(r.path.end(), eye, eye + 3);
        const double yaw0 = rng.uniform(0, 2 * M_PI);
        const size_t stop_first = raw.size();
        for (int v = 0; v < p.views_per_stop; ++v) {
            const double yaw = yaw0 + 2 * M_PI * v / p.views_per_stop + rng.uniform(-0.1, 0.1);
            const double pitch = rng.uniform(p.pitch_min, p.pitch_max);
            Rng pix(p.seed, 1000 + frame); // per frame: frames could be cast in any order
            if (p.single_view < 0 || static_cast<size_t>(p.single_view) == frame) {
                cast_frame(r, bvh, eye, yaw, pitch, pix, raw, rays, returns);
                if (p.single_view >= 0) {
                    std::copy(eye, eye + 3, r.view_eye);
                    r.view_yaw = yaw;
                    r.view_pitch = pitch;
                }
            }
            ++frame;
        }
        if (p.keep_stop_scans)
            r.stop_scans.push_back(thin(std::vector<float>(raw.begin() + static_cast<long>(stop_first), raw.end()),
                                        p.voxel, 1));
    }
    if (p.single_view >= 0 && static_cast<size_t>(p.single_view) >= frame)
        fail(AFM_ERANGE, "afm_synth_room_create: single_view %d, but the walk has frames 0-%zu", p.single_view,
             frame - 1);
    // One frame sees each surface once: every return counts.
    std::vector<float> pts = thin(raw, p.voxel, p.single_view >= 0 ? 1 : p.min_returns);
    if (p.max_points > 0 && pts.size() / 3 > p.max_points)
        pts = subsample(pts, static_cast<size_t>(p.max_points), p.seed);
    r.info.n_viewpoints = p.single_view >= 0 ? 1 : frame;
    r.info.n_rays = rays;
    r.info.n_returns = returns;
    r.info.n_points = pts.size() / 3;
    if (pts.empty())
        fail(AFM_EEMPTY, "afm_synth_room_create: the simulated scan returned no points");
    r.cloud = afm_cloud_create(pts.data(), nullptr, pts.size() / 3);
    if (!r.cloud || (p.single_view >= 0 && afm_cloud_set_sensor_origin(r.cloud, r.view_eye) != AFM_OK))
        fail(AFM_ENOMEM, "afm_synth_room_create: cannot make the cloud");
}

} // namespace synth
} // namespace afm
