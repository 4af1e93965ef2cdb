// The feature vector of a pose (thesis §3.2.7.2–3): joint distances, joint
// collisions and the normal cube, read from the scene's voxels.
#include "features/pose_kernel.h"

#include "common/internal.h"

#include <algorithm>
#include <cmath>

namespace afm {
namespace features {
namespace {

int offset(double delta, double v, double res) { return static_cast<int>(std::floor((delta + v) / res + 0.5)); }

std::array<int, 3> rotated_offset(const double q[3], double c, double s, const double delta[3], double res) {
    const double x = c * q[0] - s * q[1];
    const double y = s * q[0] + c * q[1];
    return {offset(delta[0], x, res), offset(delta[1], y, res), offset(delta[2], q[2], res)};
}

inline size_t clamped_index(const afm_scene &s, const int t[3], const std::array<int, 3> &o) {
    int i = std::min(std::max(t[0] + o[0], 0), s.info.nx - 1);
    int j = std::min(std::max(t[1] + o[1], 0), s.info.ny - 1);
    int k = std::min(std::max(t[2] + o[2], 0), s.info.nz - 1);
    return s.index(i, j, k);
}

} // namespace

namespace {

// The derived fields of a layout with the given inputs.
afm_feature_layout_t derived(int cube_cells, float cube_cell_size, int squares) {
    afm_feature_layout_t l{};
    const int j = AFM_JOINT_COUNT, c3 = cube_cells * cube_cells * cube_cells;
    l.version = AFM_FEATURE_LAYOUT_VERSION;
    l.n_joints = j;
    l.cube_cells = cube_cells;
    l.cube_cell_size = cube_cell_size;
    l.squares = squares;
    l.offset_distance = 0;
    l.offset_collision = j;
    l.offset_distance_squared = squares ? 2 * j : -1;
    l.offset_normals = squares ? 3 * j : 2 * j;
    l.cell_features = squares ? 6 : 3;
    l.n_features = l.offset_normals + l.cell_features * c3;
    return l;
}

} // namespace

void check_layout(const afm_feature_layout_t &l) {
    if (l.version != AFM_FEATURE_LAYOUT_VERSION)
        fail(AFM_EMISMATCH, "feature layout version %d, this library computes version %d", l.version,
             AFM_FEATURE_LAYOUT_VERSION);
    if (l.n_joints != AFM_JOINT_COUNT)
        fail(AFM_EMISMATCH, "feature layout has %d joints, skeletons have %d", l.n_joints, AFM_JOINT_COUNT);
    if (l.cube_cells < 1 || l.cube_cells > 32 || !(l.cube_cell_size >= 0.01f && l.cube_cell_size <= 1.0f))
        fail(AFM_EMISMATCH, "feature layout cube %d cells of %g m is outside the supported range", l.cube_cells,
             static_cast<double>(l.cube_cell_size));
    if (l.squares != 0 && l.squares != 1)
        fail(AFM_EMISMATCH, "feature layout squares is %d, not 0 or 1", l.squares);
    const afm_feature_layout_t d = derived(l.cube_cells, l.cube_cell_size, l.squares);
    if (l.offset_distance != d.offset_distance || l.offset_collision != d.offset_collision ||
        l.offset_distance_squared != d.offset_distance_squared || l.offset_normals != d.offset_normals ||
        l.cell_features != d.cell_features || l.n_features != d.n_features)
        fail(AFM_EMISMATCH, "feature layout offsets or size are inconsistent (n_features %d)", l.n_features);
}

PoseKernel make_kernel(const afm_skeleton_t &sk, const afm_feature_layout_t &l, double theta,
                       const double delta[3], const afm_scene &scene) {
    const double res = scene.info.resolution;
    PoseKernel k;
    const double c = std::cos(theta), s = std::sin(theta);
    k.cos_t = static_cast<float>(c);
    k.sin_t = static_cast<float>(s);
    k.joints.reserve(AFM_JOINT_COUNT);
    for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
        const double q[3] = {sk.joints[j][0], sk.joints[j][1], sk.joints[j][2]};
        k.joints.push_back(rotated_offset(q, c, s, delta, res));
    }
    const int n = l.cube_cells;
    // Cell centres on voxel centres (features.h): an axis-aligned cell is
    // then exactly one voxel, never a rounding-dependent choice between two.
    const double e = l.cube_cell_size;
    const int m = (n - 1) / 2;
    k.cells.reserve(static_cast<size_t>(n) * n * n);
    for (int kz = 0; kz < n; ++kz)
        for (int jy = 0; jy < n; ++jy)
            for (int ix = 0; ix < n; ++ix) {
                const double q[3] = {(ix - m) * e, (jy - m) * e, (kz - m) * e};
                k.cells.push_back(rotated_offset(q, c, s, delta, res));
            }
    for (int a = 0; a < 3; ++a) {
        k.lo[a] = 0;
        k.hi[a] = 0;
    }
    const long nx = scene.info.nx, nxy = nx * scene.info.ny;
    auto steps = [&](const std::vector<std::array<int, 3>> &offs, std::vector<long> &out) {
        out.reserve(offs.size());
        for (const auto &o : offs) {
            for (int a = 0; a < 3; ++a) {
                k.lo[a] = std::min(k.lo[a], o[a]);
                k.hi[a] = std::max(k.hi[a], o[a]);
            }
            out.push_back(o[0] + nx * o[1] + nxy * o[2]);
        }
    };
    steps(k.joints, k.joint_steps);
    steps(k.cells, k.cell_steps);
    return k;
}

// Writes the features, finding voxel i of the kernel with index(i).
template <typename JointIndex, typename CellIndex>
inline void gather_with(const afm_scene &s, const PoseKernel &k, const afm_feature_layout_t &l, JointIndex joint,
                        CellIndex cell, float *out) {
    const int nj = l.n_joints;
    for (int j = 0; j < nj; ++j) {
        size_t v = joint(j);
        const float d = s.distance[v];
        out[l.offset_distance + j] = d;
        out[l.offset_collision + j] = s.occupancy[v] ? 1.0f : 0.0f;
        if (l.squares)
            out[l.offset_distance_squared + j] = d * d;
    }
    // Normals into the skeleton frame: n_s = R_z(−θ)·n_w.
    const float c = k.cos_t, sn = k.sin_t;
    const float *normals = s.normals.data();
    float *o = out + l.offset_normals;
    const size_t nc = k.cells.size(), stride = static_cast<size_t>(l.cell_features);
    for (size_t i = 0; i < nc; ++i, o += stride) {
        const float *n = normals + 3 * cell(i);
        o[0] = c * n[0] + sn * n[1];
        o[1] = -sn * n[0] + c * n[1];
        o[2] = n[2];
        if (l.squares) {
            o[3] = o[0] * o[0];
            o[4] = o[1] * o[1];
            o[5] = o[2] * o[2];
        }
    }
}

void gather(const afm_scene &s, const int t[3], const PoseKernel &k, const afm_feature_layout_t &l, float *out) {
    const int n[3] = {s.info.nx, s.info.ny, s.info.nz};
    bool inside = true;
    for (int a = 0; a < 3; ++a)
        inside = inside && t[a] + k.lo[a] >= 0 && t[a] + k.hi[a] < n[a];
    if (inside) {
        const long base = static_cast<long>(s.index(t[0], t[1], t[2]));
        gather_with(
            s, k, l, [&](int j) { return static_cast<size_t>(base + k.joint_steps[j]); },
            [&](size_t i) { return static_cast<size_t>(base + k.cell_steps[i]); }, out);
    } else {
        gather_with(
            s, k, l, [&](int j) { return clamped_index(s, t, k.joints[j]); },
            [&](size_t i) { return clamped_index(s, t, k.cells[i]); }, out);
    }
}

} // namespace features
} // namespace afm

using afm::fail;

extern "C" {

void afm_feature_layout_default(afm_feature_layout_t *l) {
    if (l)
        afm_feature_layout_init(l, 10, 0.10f);
}

int afm_feature_layout_init(afm_feature_layout_t *l, int cube_cells, float cube_cell_size) {
    return afm::guard([&] {
        if (!l)
            fail(AFM_EINVAL, "afm_feature_layout_init: layout is NULL");
        if (cube_cells < 1 || cube_cells > 32)
            fail(AFM_EINVAL, "feature layout: cube_cells %d is outside [1, 32]", cube_cells);
        if (!(cube_cell_size >= 0.01f && cube_cell_size <= 1.0f))
            fail(AFM_EINVAL, "feature layout: cube_cell_size %g m is outside [0.01, 1]",
                 static_cast<double>(cube_cell_size));
        *l = afm::features::derived(cube_cells, cube_cell_size, 0);
    });
}

int afm_feature_layout_set_squares(afm_feature_layout_t *l, int squares) {
    return afm::guard([&] {
        if (!l)
            fail(AFM_EINVAL, "afm_feature_layout_set_squares: layout is NULL");
        if (squares != 0 && squares != 1)
            fail(AFM_EINVAL, "afm_feature_layout_set_squares: squares is %d, not 0 or 1", squares);
        afm::features::check_layout(*l);
        *l = afm::features::derived(l->cube_cells, l->cube_cell_size, squares);
    });
}

int afm_feature_layout_check(const afm_feature_layout_t *l) {
    return afm::guard([&] {
        if (!l)
            fail(AFM_EINVAL, "afm_feature_layout_check: layout is NULL");
        afm::features::check_layout(*l);
    });
}

int afm_features_compute(const afm_scene_t *scene, const afm_skeleton_t *skeleton,
                         const afm_feature_layout_t *layout, const afm_pose_t *pose, float *out) {
    return afm::guard([&] {
        if (!scene || !skeleton || !pose || !out)
            fail(AFM_EINVAL, "afm_features_compute: NULL argument");
        if (!std::isfinite(pose->x) || !std::isfinite(pose->y) || !std::isfinite(pose->z) ||
            !std::isfinite(pose->theta))
            fail(AFM_EINVAL, "afm_features_compute: pose (%g, %g, %g, %g) is not finite", pose->x, pose->y, pose->z,
                 pose->theta);
        afm_feature_layout_t l;
        afm_feature_layout_default(&l);
        if (layout)
            l = *layout;
        afm::features::check_layout(l);
        const double p[3] = {pose->x, pose->y, pose->z};
        int t[3];
        double delta[3];
        for (int a = 0; a < 3; ++a) {
            double c = std::floor((p[a] - scene->info.origin[a]) / scene->info.resolution);
            // Voxel offsets are ints; a pose a million voxels away from the
            // scene is a caller's bug, not a pose.
            if (std::abs(c) > 1e6)
                fail(AFM_EINVAL, "afm_features_compute: pose (%g, %g, %g) is far outside the scene", p[0], p[1], p[2]);
            t[a] = static_cast<int>(c);
            delta[a] = p[a] - scene->centre(t[a], a);
        }
        afm::features::PoseKernel k =
            afm::features::make_kernel(*skeleton, l, pose->theta, delta, *scene);
        afm::features::gather(*scene, t, k, l, out);
    });
}

} // extern "C"
