// Small synthetic point clouds for scene and feature tests: sampled planes and
// boxes whose geometry is known exactly.
#ifndef AFM_TESTS_UNIT_SCENE_FIXTURES_H
#define AFM_TESTS_UNIT_SCENE_FIXTURES_H

#include "afm/cloud.h"
#include "afm/scene.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace fixtures {

struct CloudDeleter {
    void operator()(afm_cloud_t *c) const { afm_cloud_destroy(c); }
};
struct SceneDeleter {
    void operator()(afm_scene_t *s) const { afm_scene_destroy(s); }
};
using Cloud = std::unique_ptr<afm_cloud_t, CloudDeleter>;
using Scene = std::unique_ptr<afm_scene_t, SceneDeleter>;

// Points on the axis-aligned rectangle spanned by varying two coordinates.
// axis is the fixed coordinate (0 = x, 1 = y, 2 = z) at value `at`; the other
// two run over [lo, hi] in steps of `step` (inclusive of both ends).
inline void add_plane(std::vector<float> &xyz, int axis, double at, const double lo[2], const double hi[2],
                      double step) {
    const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
    for (double a = lo[0]; a <= hi[0] + 1e-9; a += step)
        for (double b = lo[1]; b <= hi[1] + 1e-9; b += step) {
            float p[3];
            p[axis] = static_cast<float>(at);
            p[u] = static_cast<float>(a);
            p[v] = static_cast<float>(b);
            xyz.insert(xyz.end(), p, p + 3);
        }
}

// The five visible faces (top and four sides) of a box [x0,x1]×[y0,y1]×[z0,z1].
inline void add_box(std::vector<float> &xyz, double x0, double y0, double z0, double x1, double y1, double z1,
                    double step) {
    const double top_lo[2] = {x0, y0}, top_hi[2] = {x1, y1};
    add_plane(xyz, 2, z1, top_lo, top_hi, step);
    const double xs_lo[2] = {y0, z0}, xs_hi[2] = {y1, z1};
    add_plane(xyz, 0, x0, xs_lo, xs_hi, step);
    add_plane(xyz, 0, x1, xs_lo, xs_hi, step);
    const double ys_lo[2] = {x0, z0}, ys_hi[2] = {x1, z1};
    add_plane(xyz, 1, y0, ys_lo, ys_hi, step);
    add_plane(xyz, 1, y1, ys_lo, ys_hi, step);
}

inline Cloud make_cloud(const std::vector<float> &xyz, const std::vector<float> *normals = nullptr) {
    afm_cloud_t *c = afm_cloud_create(xyz.data(), normals ? normals->data() : nullptr, xyz.size() / 3);
    EXPECT_NE(c, nullptr) << afm_error_detail();
    return Cloud(c);
}

inline Scene make_scene(const afm_cloud_t *cloud, double resolution = 0.1, double margin = 1.0) {
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    p.resolution = resolution;
    p.margin = margin;
    afm_scene_t *s = afm_scene_create(cloud, &p);
    EXPECT_NE(s, nullptr) << afm_error_detail();
    return Scene(s);
}

// A 4 m × 3 m room: floor at z = 0.02, walls 2.5 m high on all four sides, a
// 1.6 m × 0.8 m table at 0.76 m. Points every 2 cm. Coordinates stay off
// voxel boundaries (multiples of 0.1 m) so that tests do not depend on how a
// point exactly on a boundary rounds.
inline std::vector<float> small_room() {
    std::vector<float> xyz;
    const double f_lo[2] = {0.02, 0.02}, f_hi[2] = {3.98, 2.98};
    add_plane(xyz, 2, 0.02, f_lo, f_hi, 0.02);
    const double wx_lo[2] = {0.02, 0.02}, wx_hi[2] = {2.98, 2.5};
    add_plane(xyz, 0, 0.02, wx_lo, wx_hi, 0.02);
    add_plane(xyz, 0, 3.98, wx_lo, wx_hi, 0.02);
    const double wy_lo[2] = {0.02, 0.02}, wy_hi[2] = {3.98, 2.5};
    add_plane(xyz, 1, 0.02, wy_lo, wy_hi, 0.02);
    add_plane(xyz, 1, 2.98, wy_lo, wy_hi, 0.02);
    const double t_lo[2] = {1.22, 1.12}, t_hi[2] = {2.78, 1.88};
    add_plane(xyz, 2, 0.76, t_lo, t_hi, 0.02);
    return xyz;
}

// small_room with a bar stool: a 0.36 m box whose top is 0.82 m high (0.80 m
// over the floor), in the room's free corner. The table (1.2 m²) is no seat;
// the stool is (afm_scene_seats), high enough that the seated torso level
// it adds leaves a gap above the template's band.
inline std::vector<float> stool_room() {
    std::vector<float> xyz = small_room();
    add_box(xyz, 0.52, 0.42, 0.02, 0.88, 0.78, 0.82, 0.02);
    return xyz;
}

} // namespace fixtures

#endif
