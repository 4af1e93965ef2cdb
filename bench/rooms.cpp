// Synthetic benchmark rooms (rooms.h).
#include "rooms.h"

#include "bench_util.h"

namespace afm_bench {
namespace {

void plane(std::vector<float> &xyz, int axis, double at, double u0, double v0, double u1, double v1) {
    const double step = 0.02;
    const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
    for (double a = u0; a <= u1; a += step)
        for (double b = v0; b <= v1; b += step) {
            float p[3];
            p[axis] = static_cast<float>(at);
            p[u] = static_cast<float>(a);
            p[v] = static_cast<float>(b);
            xyz.insert(xyz.end(), p, p + 3);
        }
}

} // namespace

void box_points(std::vector<float> &xyz, double x0, double y0, double z0, double x1, double y1, double z1) {
    plane(xyz, 2, z1, x0, y0, x1, y1);
    plane(xyz, 0, x0, y0, z0, y1, z1);
    plane(xyz, 0, x1, y0, z0, y1, z1);
    plane(xyz, 1, y0, x0, z0, x1, z1);
    plane(xyz, 1, y1, x0, z0, x1, z1);
}

std::vector<float> office_points(double w, double d) {
    std::vector<float> xyz;
    plane(xyz, 2, 0.01, 0.01, 0.01, w - 0.01, d - 0.01);
    plane(xyz, 0, 0.01, 0.01, 0.01, d - 0.01, 2.6);
    plane(xyz, 0, w - 0.01, 0.01, 0.01, d - 0.01, 2.6);
    plane(xyz, 1, 0.01, 0.01, 0.01, w - 0.01, 2.6);
    plane(xyz, 1, d - 0.01, 0.01, 0.01, w - 0.01, 2.6);
    for (double y = 0.3; y + 2.0 < d - 1.0; y += 2.2)
        for (double x = 0.5; x + 1.6 < w - 0.3; x += 2.0) {
            box_points(xyz, x, y, 0.70, x + 1.6, y + 0.8, 0.74);              // desk top
            box_points(xyz, x + 0.55, y + 1.1, 0.42, x + 1.0, y + 1.55, 0.46); // chair seat
        }
    box_points(xyz, 0.3, d - 0.8, 0.01, 1.5, d - 0.2, 1.2); // cabinet
    return xyz;
}

Room::Room(double w, double d, const std::vector<float> &extra) {
    std::vector<float> xyz = office_points(w, d);
    xyz.insert(xyz.end(), extra.begin(), extra.end());
    cloud = afm_cloud_create(xyz.data(), nullptr, xyz.size() / 3);
    if (!cloud)
        die("cloud: %s", afm_error_detail());
    scene = afm_scene_create(cloud, nullptr);
    if (!scene)
        die("scene: %s", afm_error_detail());
}

Room::~Room() {
    afm_scene_destroy(scene);
    afm_cloud_destroy(cloud);
}

} // namespace afm_bench
