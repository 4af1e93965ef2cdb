// Region labels and the labelling rule of thesis §3.3.2 (afm/labels.h).
#include "labels/labels_impl.h"

#include "common/internal.h"
#include "scene/scene_impl.h"

#include <cmath>
#include <cstring>
#include <memory>

using afm::fail;

namespace afm {
namespace labels {
namespace {

void check_region(const afm_region_t &r, const std::string &where) {
    const double v[] = {r.cx, r.cy, r.length, r.width, r.yaw, r.zmin, r.zmax};
    for (double x : v)
        if (!std::isfinite(x))
            fail(AFM_EINVAL, "%s: a value is not finite", where.c_str());
    if (!(r.length > 0 && r.width > 0))
        fail(AFM_EINVAL, "%s: size %g x %g must be positive", where.c_str(), r.length, r.width);
    if (!(r.zmin < r.zmax))
        fail(AFM_EINVAL, "%s: z band [%g, %g] is empty", where.c_str(), r.zmin, r.zmax);
}

bool name_ok(const char *s, size_t max) { return std::memchr(s, '\0', max) != nullptr; }

} // namespace

void check_region_label(const afm_region_label_t &l, const std::string &where) {
    if (!name_ok(l.affordance, sizeof l.affordance) || l.affordance[0] == '\0')
        fail(AFM_EINVAL, "%s: affordance name is empty or not terminated", where.c_str());
    if (!name_ok(l.source, sizeof l.source))
        fail(AFM_EINVAL, "%s: source name is not terminated", where.c_str());
    check_region(l.hips, where + ".hips");
    check_region(l.feet, where + ".feet");
    if (l.has_work_surface != 0 && l.has_work_surface != 1)
        fail(AFM_EINVAL, "%s: has_work_surface must be 0 or 1", where.c_str());
    if (l.dont_care != 0 && l.dont_care != 1)
        fail(AFM_EINVAL, "%s: dont_care must be 0 or 1", where.c_str());
    if (l.has_work_surface)
        check_region(l.work_surface, where + ".work_surface");
}

} // namespace labels
} // namespace afm

namespace {

bool contains(const afm_region_t &r, double x, double y, double z) {
    const double dx = x - r.cx, dy = y - r.cy;
    const double c = std::cos(r.yaw), s = std::sin(r.yaw);
    const double u = c * dx + s * dy, v = -s * dx + c * dy;
    return std::abs(u) <= r.length / 2 && std::abs(v) <= r.width / 2 && z >= r.zmin && z <= r.zmax;
}

bool contains(const afm_region_t &r, const float p[3]) { return contains(r, p[0], p[1], p[2]); }

bool occupied(const afm_scene &s, const float p[3]) {
    const int ijk[3] = {s.cell_of(p[0], 0), s.cell_of(p[1], 1), s.cell_of(p[2], 2)};
    return s.inside(ijk[0], ijk[1], ijk[2]) && s.occupancy[s.index(ijk[0], ijk[1], ijk[2])];
}

} // namespace

extern "C" {

afm_labels_t *afm_labels_create(void) {
    return afm::guard_ptr<afm_labels_t>([] { return new afm_labels(); });
}

void afm_labels_destroy(afm_labels_t *labels) { delete labels; }

int afm_region_contains(const afm_region_t *r, const double p[3]) {
    return r && p && contains(*r, p[0], p[1], p[2]) ? 1 : 0;
}

int afm_region_label_check(const afm_region_label_t *label) {
    return afm::guard([&] {
        if (!label)
            fail(AFM_EINVAL, "region label is NULL");
        afm::labels::check_region_label(*label, "region label");
    });
}

int afm_labels_add_region(afm_labels_t *labels, const afm_region_label_t *label) {
    return afm::guard([&] {
        if (!labels || !label)
            fail(AFM_EINVAL, "afm_labels_add_region: NULL argument");
        afm::labels::check_region_label(*label, afm::format("region %zu", labels->regions.size()));
        labels->regions.push_back(*label);
    });
}

size_t afm_labels_region_count(const afm_labels_t *labels) { return labels ? labels->regions.size() : 0; }

int afm_labels_region(const afm_labels_t *labels, size_t i, afm_region_label_t *out) {
    if (!labels || !out || i >= labels->regions.size())
        return AFM_EINVAL;
    *out = labels->regions[i];
    return AFM_OK;
}

int afm_label_accepts(const afm_region_label_t *label, const afm_scene_t *scene, const afm_skeleton_t *sk,
                      const afm_pose_t *pose) {
    if (!label || !scene || !sk || !pose)
        return AFM_EINVAL;
    float j[AFM_JOINT_COUNT][3];
    afm_skeleton_place(sk, pose, j);
    if (!contains(label->hips, j[AFM_JOINT_LEFT_HIP]) || !contains(label->hips, j[AFM_JOINT_RIGHT_HIP]))
        return 0;
    if (!contains(label->feet, j[AFM_JOINT_LEFT_FOOT]) || !contains(label->feet, j[AFM_JOINT_RIGHT_FOOT]))
        return 0;
    const bool work = label->has_work_surface != 0;
    if (work && !contains(label->work_surface, j[AFM_JOINT_LEFT_HAND]) &&
        !contains(label->work_surface, j[AFM_JOINT_RIGHT_HAND]))
        return 0;
    for (int k = 0; k < AFM_JOINT_COUNT; ++k) {
        const bool held = k == AFM_JOINT_LEFT_HIP || k == AFM_JOINT_RIGHT_HIP || k == AFM_JOINT_LEFT_FOOT ||
                          k == AFM_JOINT_RIGHT_FOOT ||
                          (work && (k == AFM_JOINT_LEFT_HAND || k == AFM_JOINT_RIGHT_HAND));
        if (!held && occupied(*scene, j[k]))
            return 0;
    }
    return 1;
}

} // extern "C"
