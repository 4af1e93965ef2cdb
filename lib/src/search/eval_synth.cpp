// What views see in a synthetic room (afm/search_eval.h): a pinhole camera's
// frustum and depth range, the object's face turned towards it, and a ray to
// each sample of the face that meets the object before anything else.
#include "afm/search_eval.h"

#include "common/internal.h"
#include "search/search_impl.h"
#include "synth/raycast.h"

#include <cmath>
#include <cstring>
#include <vector>

extern "C" void afm_camera_params_default(afm_camera_params_t *p) {
    if (!p)
        return;
    p->height = 1.2;
    p->pitch = 0.1;
    p->fov_h = 1.01;
    p->fov_v = 0.79;
    p->range_min = 0.5;
    p->range_max = 4.0;
    p->max_incidence = 1.05;
    p->samples = 3;
    p->min_visible = 0.5;
}

namespace afm {
namespace search {

void check_camera(const afm_camera_params_t &c) {
    if (!(c.height >= 0.1) || !(c.height <= 3))
        fail(AFM_EINVAL, "camera: height %g m, expected [0.1, 3]", c.height);
    if (!(c.pitch >= -1.5) || !(c.pitch <= 1.5))
        fail(AFM_EINVAL, "camera: pitch %g rad, expected [-1.5, 1.5]", c.pitch);
    if (!(c.fov_h > 0) || !(c.fov_h < 3.1) || !(c.fov_v > 0) || !(c.fov_v < 3.1))
        fail(AFM_EINVAL, "camera: field of view %g x %g rad, expected each in (0, 3.1)", c.fov_h, c.fov_v);
    if (!(c.range_min >= 0) || !(c.range_max > c.range_min) || !(c.range_max <= 100))
        fail(AFM_EINVAL, "camera: depth range [%g, %g] m, expected 0 <= min < max <= 100", c.range_min,
             c.range_max);
    if (!(c.max_incidence > 0) || !(c.max_incidence <= M_PI))
        fail(AFM_EINVAL, "camera: max_incidence %g rad, expected (0, pi]", c.max_incidence);
    if (c.samples < 1 || c.samples > 50)
        fail(AFM_EINVAL, "camera: samples %d, expected 1..50", c.samples);
    if (!(c.min_visible > 0) || !(c.min_visible <= 1))
        fail(AFM_EINVAL, "camera: min_visible %g, expected (0, 1]", c.min_visible);
}

} // namespace search
} // namespace afm

namespace {

struct Face {
    int item;
    double n[3];                  // outward front normal
    std::vector<double> points;   // 3 per sample, just outside the face
};

// The face of item j: its screen (glossy primitive) or its largest
// primitive, on the side that looks most along the item's front.
Face make_face(const std::vector<afm_synth_prim_t> &prims, const afm_synth_item_t &it, int j, int samples) {
    int best = -1;
    double best_vol = -1;
    for (size_t i = 0; i < prims.size(); ++i) {
        const afm_synth_prim_t &p = prims[i];
        if (p.item != j)
            continue;
        const double vol = p.size[0] * p.size[1] * p.size[2] + (p.glossy ? 1e9 : 0.0);
        if (vol > best_vol) {
            best_vol = vol;
            best = int(i);
        }
    }
    Face f;
    f.item = j;
    const double fx = std::cos(it.yaw), fy = std::sin(it.yaw);
    f.n[0] = fx;
    f.n[1] = fy;
    f.n[2] = 0;
    if (best < 0)
        return f;
    const afm_synth_prim_t &p = prims[size_t(best)];
    double ax[2][2], half[2], depth_half;
    if (p.type == AFM_PRIM_BOX) {
        const double c = std::cos(p.yaw), s = std::sin(p.yaw);
        const double ex[2] = {c, s}, ey[2] = {-s, c};
        // Of ±ex, ±ey, the side facing the front.
        const double dx = ex[0] * fx + ex[1] * fy, dy = ey[0] * fx + ey[1] * fy;
        if (std::fabs(dx) >= std::fabs(dy)) {
            const double sg = dx >= 0 ? 1 : -1;
            ax[0][0] = sg * ex[0], ax[0][1] = sg * ex[1];
            ax[1][0] = ey[0], ax[1][1] = ey[1];
            depth_half = p.size[0] / 2, half[1] = p.size[1] / 2;
        } else {
            const double sg = dy >= 0 ? 1 : -1;
            ax[0][0] = sg * ey[0], ax[0][1] = sg * ey[1];
            ax[1][0] = ex[0], ax[1][1] = ex[1];
            depth_half = p.size[1] / 2, half[1] = p.size[0] / 2;
        }
    } else {
        ax[0][0] = fx, ax[0][1] = fy;
        ax[1][0] = -fy, ax[1][1] = fx;
        depth_half = p.size[0], half[1] = p.size[0];
    }
    half[0] = p.size[2] / 2;
    f.n[0] = ax[0][0];
    f.n[1] = ax[0][1];
    for (int a = 0; a < samples; ++a)
        for (int b = 0; b < samples; ++b) {
            // Inset to 80 % of the face so that samples are not on its edges.
            const double u = samples == 1 ? 0 : 0.8 * (2.0 * a / (samples - 1) - 1);
            const double v = samples == 1 ? 0 : 0.8 * (2.0 * b / (samples - 1) - 1);
            const double out = depth_half + 1e-4;
            f.points.push_back(p.center[0] + out * ax[0][0] + u * half[1] * ax[1][0]);
            f.points.push_back(p.center[1] + out * ax[0][1] + u * half[1] * ax[1][1]);
            f.points.push_back(p.center[2] + v * half[0]);
        }
    return f;
}

} // namespace

extern "C" int afm_search_eval_synth(const afm_synth_room_t *room, int item_kind, const afm_viewpoint_t *views,
                                     size_t n_views, const afm_camera_params_t *cam, afm_search_eval_t *out,
                                     unsigned char *seen) {
    return afm::guard([&] {
        if (!room || !out || (n_views > 0 && !views))
            afm::fail(AFM_EINVAL, "afm_search_eval_synth: NULL argument");
        if (!afm_synth_item_kind_name(item_kind))
            afm::fail(AFM_EINVAL, "afm_search_eval_synth: item kind %d is not an afm_item_kind_t", item_kind);
        afm_camera_params_t c;
        afm_camera_params_default(&c);
        if (cam)
            c = *cam;
        afm::search::check_camera(c);
        afm_synth_info_t info;
        afm_synth_room_info(room, &info);
        std::vector<afm_synth_prim_t> prims(info.n_prims);
        for (size_t i = 0; i < info.n_prims; ++i)
            afm_synth_room_prim(room, i, &prims[i]);
        std::vector<Face> faces;
        for (size_t j = 0; j < info.n_items; ++j) {
            afm_synth_item_t it;
            afm_synth_room_item(room, j, &it);
            if (int(it.kind) == item_kind)
                faces.push_back(make_face(prims, it, int(j), c.samples));
        }
        const afm::synth::Bvh bvh(prims);
        const double th = std::tan(c.fov_h / 2), tv = std::tan(c.fov_v / 2), cos_inc = std::cos(c.max_incidence);
        const size_t nf = faces.size();
        std::vector<unsigned char> vis(n_views * nf, 0);
        for (size_t i = 0; i < n_views; ++i) {
            const afm_viewpoint_t &v = views[i];
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.theta))
                afm::fail(AFM_EINVAL, "afm_search_eval_synth: view %zu is not finite", i);
            const double o[3] = {v.x, v.y, c.height};
            const double ct = std::cos(v.theta), st = std::sin(v.theta), cp = std::cos(c.pitch),
                         sp = std::sin(c.pitch);
            const double fw[3] = {ct * cp, st * cp, -sp}, lf[3] = {-st, ct, 0}, up[3] = {ct * sp, st * sp, cp};
            for (size_t j = 0; j < nf; ++j) {
                const Face &f = faces[j];
                const size_t ns = f.points.size() / 3;
                size_t ok = 0;
                for (size_t s = 0; s < ns; ++s) {
                    const double *p = &f.points[3 * s];
                    double d[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
                    const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                    if (!(dist >= c.range_min && dist <= c.range_max))
                        continue;
                    const double xc = d[0] * fw[0] + d[1] * fw[1] + d[2] * fw[2];
                    const double yc = d[0] * lf[0] + d[1] * lf[1];
                    const double zc = d[0] * up[0] + d[1] * up[1] + d[2] * up[2];
                    if (!(xc > 0) || std::fabs(yc) > xc * th || std::fabs(zc) > xc * tv)
                        continue;
                    if (-(d[0] * f.n[0] + d[1] * f.n[1] + d[2] * f.n[2]) / dist < cos_inc)
                        continue; // the face turns away
                    for (double &x : d)
                        x /= dist;
                    afm::synth::Hit hit;
                    if (bvh.cast(o, d, 1e-6, dist + 1e-3, hit) && prims[size_t(hit.prim)].item == f.item)
                        ++ok;
                }
                vis[i * nf + j] = ns > 0 && double(ok) >= c.min_visible * double(ns) ? 1 : 0;
            }
        }
        afm_search_eval_t r{};
        r.n_objects = nf;
        r.n_views = n_views;
        for (size_t i = 0; i < n_views; ++i) {
            bool any = false;
            for (size_t j = 0; j < nf; ++j)
                any = any || vis[i * nf + j];
            r.views_with_object += any;
        }
        for (size_t j = 0; j < nf; ++j) {
            bool any = false;
            for (size_t i = 0; i < n_views; ++i)
                any = any || vis[i * nf + j];
            r.objects_seen += any;
        }
        if (seen && !vis.empty())
            std::memcpy(seen, vis.data(), vis.size());
        *out = r;
    });
}
