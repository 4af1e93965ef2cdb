// The iterator over every pose (x, y, z, θ) of a scene or a region of it
// (thesis §3.2.6), computing features on the fly: the voxel offsets of every
// θ are computed once, so a pose costs a gather of J + C³ voxels.
#include "features/pose_iter_impl.h"

#include "common/internal.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

using afm::fail;

namespace {

// The voxel columns whose centres lie in [lo, hi] along axis a, clipped to
// the grid; sets n = 0 when there are none.
void columns(const afm_scene &s, int a, double lo, double hi, int &first, int &n) {
    const int size = a == 0 ? s.info.nx : s.info.ny;
    const double r = s.info.resolution, o = s.info.origin[a];
    double f = std::ceil((lo - o) / r - 0.5), l = std::floor((hi - o) / r - 0.5);
    f = std::max(f, 0.0);
    l = std::min(l, static_cast<double>(size - 1));
    first = static_cast<int>(f);
    n = l >= f ? static_cast<int>(l - f) + 1 : 0;
}

afm_pose_t pose_at(const afm_pose_iter &it, uint64_t index) {
    const int nt = it.dims[3], nz = it.dims[2], nx = it.dims[0];
    const int itheta = static_cast<int>(index % nt);
    index /= nt;
    const int iz = static_cast<int>(index % nz);
    index /= nz;
    const int ix = static_cast<int>(index % nx);
    const int iy = static_cast<int>(index / nx);
    const afm_scene &s = *it.scene;
    return afm_pose_t{s.centre(it.first[0] + ix, 0), s.centre(it.first[1] + iy, 1), s.centre(it.z_cells[iz], 2),
                      it.theta[itheta]};
}

void features_at(const afm_pose_iter &it, uint64_t index, float *out) {
    const int nt = it.dims[3], nz = it.dims[2], nx = it.dims[0];
    const int itheta = static_cast<int>(index % nt);
    index /= nt;
    const int t[3] = {it.first[0] + static_cast<int>((index / nz) % nx), it.first[1] + static_cast<int>(index / nz / nx),
                      it.z_cells[index % nz]};
    afm::features::gather(*it.scene, t, it.kernels[itheta], it.layout, out);
}

// Seat levels (afm_pose_grid_t.seat_levels): for an upright seated template
// (thighs about level, head not behind the torso: a reclined one needs a
// backrest, which stools and benches lack, and its band already covers
// sofas and armchairs) each raised seat of the scene gets the torso level
// that puts the mean of its hip joints 0.00-0.10 m above the seat (the
// voxel holding seat + kHipsOverSeat: a hip joint is inside the body, above
// what it sits on; the labels take hips from 0.02 under a seat to 0.20 over
// it), unless the band already holds it. The seats of largest area choose
// first.
constexpr double kSeatedThighs = 0.15; // metres between mean hip and mean knee height
constexpr double kUprightHead = -0.10; // metres: the head's x in the template frame (forward +x) at least this
constexpr double kHipsOverSeat = 0.05; // metres
constexpr size_t kMaxSeatLevels = 4;

void add_seat_levels(const afm_scene &s, const afm_skeleton_t &sk, std::vector<int> &cells) {
    const double hips = (sk.joints[AFM_JOINT_LEFT_HIP][2] + sk.joints[AFM_JOINT_RIGHT_HIP][2]) / 2.0;
    const double knees = (sk.joints[AFM_JOINT_LEFT_KNEE][2] + sk.joints[AFM_JOINT_RIGHT_KNEE][2]) / 2.0;
    if (!(std::abs(hips - knees) <= kSeatedThighs) || !(sk.joints[AFM_JOINT_HEAD][0] >= kUprightHead) ||
        s.seats.empty())
        return;
    std::vector<afm_seat_t> by_area = s.seats;
    std::stable_sort(by_area.begin(), by_area.end(),
                     [](const afm_seat_t &a, const afm_seat_t &b) { return a.area > b.area; });
    const size_t band = cells.size();
    for (const afm_seat_t &seat : by_area) {
        if (cells.size() - band >= kMaxSeatLevels)
            break;
        const int z = s.cell_of(s.info.floor_z + seat.height + kHipsOverSeat - hips, 2);
        if (z < 0 || z >= s.info.nz || std::find(cells.begin(), cells.end(), z) != cells.end())
            continue;
        cells.push_back(z);
    }
    std::sort(cells.begin(), cells.end());
}

} // namespace

afm_pose_iter *afm::features::create_iter(const afm_scene_t *scene, const afm_skeleton_t *skeleton,
                                          const afm_feature_layout_t *layout, const afm_pose_grid_t *grid,
                                          const afm_pose_iter *reuse) {
    if (!scene || !skeleton)
        fail(AFM_EINVAL, "afm_pose_iter_create: scene or skeleton is NULL");
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    if (grid)
        g = *grid;
    if (g.theta_steps < 1 || g.theta_steps > 3600)
        fail(AFM_EINVAL, "pose grid: theta_steps %d is outside [1, 3600]", g.theta_steps);
    if (g.z_levels < 0 || g.z_levels > 50)
        fail(AFM_EINVAL, "pose grid: z_levels %d is outside [0, 50]", g.z_levels);
    if (g.seat_levels != 0 && g.seat_levels != 1)
        fail(AFM_EINVAL, "pose grid: seat_levels %d is neither 0 nor 1", g.seat_levels);
    if (!std::isfinite(skeleton->torso_height))
        fail(AFM_EINVAL, "pose grid: skeleton '%.*s' has a non-finite torso height", AFM_SKELETON_NAME_MAX,
             skeleton->name);
    auto it = std::make_unique<afm_pose_iter>();
    it->scene = scene;
    it->skeleton = *skeleton;
    afm_feature_layout_default(&it->layout);
    if (layout)
        it->layout = *layout;
    afm::features::check_layout(it->layout);

    const afm_scene_info_t &info = scene->info;
    bool any_nan = false;
    for (int a = 0; a < 2; ++a)
        any_nan = any_nan || std::isnan(g.region_min[a]) || std::isnan(g.region_max[a]);
    double lo[2], hi[2];
    for (int a = 0; a < 2; ++a) {
        lo[a] = any_nan ? info.bounds_min[a] : g.region_min[a];
        hi[a] = any_nan ? info.bounds_max[a] : g.region_max[a];
        if (!any_nan && (std::isinf(lo[a]) || std::isinf(hi[a])))
            fail(AFM_EINVAL, "pose grid: region bounds must be finite or NaN");
    }
    columns(*scene, 0, lo[0], hi[0], it->first[0], it->dims[0]);
    columns(*scene, 1, lo[1], hi[1], it->first[1], it->dims[1]);

    // z: the voxel holding floor + torso height, ± z_levels, on the grid.
    const double target = info.floor_z + skeleton->torso_height;
    const int centre = scene->cell_of(target, 2);
    const int zlo = std::max(centre - g.z_levels, 0), zhi = std::min(centre + g.z_levels, info.nz - 1);
    for (int z = zlo; z <= zhi; ++z)
        it->z_cells.push_back(z);
    if (g.seat_levels)
        add_seat_levels(*scene, *skeleton, it->z_cells);
    it->first[2] = it->z_cells.empty() ? zlo : it->z_cells.front();
    it->dims[2] = static_cast<int>(it->z_cells.size());
    it->dims[3] = g.theta_steps;

    const double zero[3] = {0, 0, 0};
    it->kernel_resolution = info.resolution;
    it->kernel_nx = info.nx;
    it->kernel_ny = info.ny;
    const bool same_kernels = reuse && reuse->dims[3] == g.theta_steps &&
                              reuse->kernel_resolution == info.resolution && reuse->kernel_nx == info.nx &&
                              reuse->kernel_ny == info.ny &&
                              std::memcmp(&reuse->skeleton, skeleton, sizeof *skeleton) == 0 &&
                              std::memcmp(&reuse->layout, &it->layout, sizeof it->layout) == 0;
    for (int k = 0; k < g.theta_steps; ++k)
        it->theta.push_back(2.0 * M_PI * k / g.theta_steps);
    if (same_kernels)
        it->kernels = reuse->kernels;
    else
        for (int k = 0; k < g.theta_steps; ++k)
            it->kernels.push_back(afm::features::make_kernel(it->skeleton, it->layout, it->theta[k], zero, *scene));
    it->count = static_cast<uint64_t>(it->dims[0]) * it->dims[1] * it->dims[2] * it->dims[3];
    return it.release();
}

extern "C" {

void afm_pose_grid_default(afm_pose_grid_t *g) {
    if (!g)
        return;
    g->theta_steps = 63;
    g->z_levels = 1;
    g->seat_levels = 1;
    g->region_min[0] = g->region_min[1] = NAN;
    g->region_max[0] = g->region_max[1] = NAN;
}

afm_pose_iter_t *afm_pose_iter_create(const afm_scene_t *scene, const afm_skeleton_t *skeleton,
                                      const afm_feature_layout_t *layout, const afm_pose_grid_t *grid) {
    return afm::guard_ptr<afm_pose_iter_t>(
        [&]() -> afm_pose_iter_t * { return afm::features::create_iter(scene, skeleton, layout, grid, nullptr); });
}

void afm_pose_iter_destroy(afm_pose_iter_t *it) { delete it; }

uint64_t afm_pose_iter_count(const afm_pose_iter_t *it) { return it ? it->count : 0; }

void afm_pose_iter_dims(const afm_pose_iter_t *it, int dims[4], int first[3]) {
    if (!it)
        return;
    if (dims)
        std::copy(it->dims, it->dims + 4, dims);
    if (first)
        std::copy(it->first, it->first + 3, first);
}

const int *afm_pose_iter_z_cells(const afm_pose_iter_t *it) { return it ? it->z_cells.data() : nullptr; }

const afm_feature_layout_t *afm_pose_iter_layout(const afm_pose_iter_t *it) { return it ? &it->layout : nullptr; }

int afm_pose_iter_get(const afm_pose_iter_t *it, uint64_t index, afm_pose_t *pose, float *features) {
    if (!it)
        return AFM_EINVAL;
    if (index >= it->count)
        return AFM_ERANGE;
    if (pose)
        *pose = pose_at(*it, index);
    if (features)
        features_at(*it, index, features);
    return AFM_OK;
}

int afm_pose_iter_index_of(const afm_pose_iter_t *it, const afm_pose_t *pose, uint64_t *index) {
    if (!it || !pose || !index)
        return AFM_EINVAL;
    const afm_scene &s = *it->scene;
    const double r = s.info.resolution, p[3] = {pose->x, pose->y, pose->z};
    int cell[3];
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(p[a]))
            return AFM_EINVAL;
        const double c = std::round((p[a] - s.info.origin[a]) / r - 0.5);
        if (std::abs(p[a] - (s.info.origin[a] + (c + 0.5) * r)) > 1e-3)
            return AFM_ENOTFOUND;
        if (a == 2) {
            const auto z = std::find(it->z_cells.begin(), it->z_cells.end(), static_cast<int>(c));
            if (z == it->z_cells.end())
                return AFM_ENOTFOUND;
            cell[2] = static_cast<int>(z - it->z_cells.begin());
            continue;
        }
        if (c - it->first[a] < 0 || c - it->first[a] >= it->dims[a])
            return AFM_ENOTFOUND;
        cell[a] = static_cast<int>(c) - it->first[a];
    }
    if (!std::isfinite(pose->theta))
        return AFM_EINVAL;
    const int nt = it->dims[3];
    const double k = std::round(pose->theta / (2.0 * M_PI) * nt);
    if (std::abs(pose->theta - 2.0 * M_PI * k / nt) > 1e-6)
        return AFM_ENOTFOUND;
    const int t = static_cast<int>(((static_cast<long long>(k) % nt) + nt) % nt);
    *index = ((static_cast<uint64_t>(cell[1]) * it->dims[0] + cell[0]) * it->dims[2] + cell[2]) * nt + t;
    return AFM_OK;
}

size_t afm_pose_iter_next(afm_pose_iter_t *it, size_t max, afm_pose_t *poses, float *features) {
    if (!it)
        return 0;
    size_t n = 0;
    const size_t nf = static_cast<size_t>(it->layout.n_features);
    for (; n < max && it->cursor < it->count; ++n, ++it->cursor) {
        if (poses)
            poses[n] = pose_at(*it, it->cursor);
        if (features)
            features_at(*it, it->cursor, features + n * nf);
    }
    return n;
}

void afm_pose_iter_reset(afm_pose_iter_t *it) {
    if (it)
        it->cursor = 0;
}

} // extern "C"
