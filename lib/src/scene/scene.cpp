// afm_scene_*: building a scene from a cloud and reading it back.
#include "scene/scene_impl.h"

#include "afm/edt.h"
#include "common/internal.h"
#include "io/cloud_impl.h"

#include <cmath>
#include <memory>

using afm::fail;

namespace {

void check_params(const afm_scene_params_t &p) {
    if (!(p.resolution >= 0.01 && p.resolution <= 1))
        fail(AFM_EINVAL, "scene: resolution %g m is outside [0.01, 1]", p.resolution);
    if (!(p.margin >= 0 && p.margin <= 10))
        fail(AFM_EINVAL, "scene: margin %g m is outside [0, 10]", p.margin);
    if (p.min_points < 1)
        fail(AFM_EINVAL, "scene: min_points %d must be at least 1", p.min_points);
    if (!(p.floor_min_share > 0 && p.floor_min_share <= 1))
        fail(AFM_EINVAL, "scene: floor_min_share %g is outside (0, 1]", p.floor_min_share);
    if (std::isinf(p.floor_z))
        fail(AFM_EINVAL, "scene: floor_z is infinite (use NaN to estimate it)");
    if (p.unseen_unknown != 0 && p.unseen_unknown != 1)
        fail(AFM_EINVAL, "scene: unseen_unknown %d is not 0 or 1", p.unseen_unknown);
    if (!(p.bounds_quantum >= 0 && p.bounds_quantum <= 100))
        fail(AFM_EINVAL, "scene: bounds_quantum %g m is outside [0, 100]", p.bounds_quantum);
    if (p.max_voxels < 1)
        fail(AFM_EINVAL, "scene: max_voxels must be at least 1");
}

} // namespace

namespace afm {
namespace scene {

afm_scene *create_scene(const afm_cloud &cloud, const afm_scene_params_t &p, PcaMemo *memo) {
    if (cloud.xyz.empty())
        fail(AFM_EEMPTY, "scene: the cloud has no points");
    check_params(p);
    auto s = std::make_unique<afm_scene>();
    size_grid(cloud, p, *s);
    std::vector<FineCell> cells = build_fine_cells(cloud, *s);
    fill_occupancy(cells, p.min_points, *s);
    keep_surface(cells, *s);
    if (s->info.n_occupied == 0)
        fail(AFM_EEMPTY, "scene: no voxel holds min_points = %d points", p.min_points);
    // A new memo is filled beside the old one and replaces it at the end,
    // so that a failure leaves the old one whole.
    PcaMemo next;
    const bool memoise = memo && cloud.normals.empty();
    compute_normals(cloud, cells, *s, p.nthreads, memoise ? memo : nullptr, memoise ? &next : nullptr);
    s->info.normals_from_cloud = cloud.normals.empty() ? 0 : 1;
    if (std::isnan(p.floor_z)) {
        s->info.floor_z = estimate_floor(cloud, cells, *s, p.floor_min_share);
        s->info.floor_estimated = 1;
    } else {
        s->info.floor_z = p.floor_z;
        s->info.floor_estimated = 0;
    }
    s->seats = find_seats(*s);
    if (p.unseen_unknown && cloud.has_origin)
        mark_unseen(cloud, *s);
    s->distance.resize(s->occupancy.size());
    int rc = afm_edt_compute(s->occupancy.data(), s->info.nx, s->info.ny, s->info.nz,
                             static_cast<float>(s->info.resolution), p.nthreads, s->distance.data());
    if (rc != AFM_OK)
        fail(rc, "scene: distance transform failed: %s", afm_error_detail());
    afm::log(AFM_LOG_INFO, "scene: %llu points -> %d x %d x %d voxels at %.3f m, %llu occupied, floor %.3f m",
             static_cast<unsigned long long>(s->info.n_points), s->info.nx, s->info.ny, s->info.nz,
             s->info.resolution, static_cast<unsigned long long>(s->info.n_occupied), s->info.floor_z);
    if (memo) {
        if (memoise)
            next.cells = std::move(cells);
        *memo = std::move(next); // a cloud with normals leaves an empty memo: no PCA to keep
    }
    return s.release();
}

} // namespace scene
} // namespace afm

extern "C" {

void afm_scene_params_default(afm_scene_params_t *p) {
    if (!p)
        return;
    p->resolution = 0.10;
    p->margin = 1.0;
    p->min_points = 1;
    p->floor_z = NAN;
    p->floor_min_share = 0.3;
    p->max_voxels = 200000000ull;
    p->nthreads = 0;
    p->bounds_quantum = 0;
    p->unseen_unknown = 1;
}

afm_scene_t *afm_scene_create(const afm_cloud_t *cloud, const afm_scene_params_t *params) {
    return afm::guard_ptr<afm_scene_t>([&]() -> afm_scene_t * {
        if (!cloud)
            fail(AFM_EINVAL, "scene: cloud is NULL");
        afm_scene_params_t p;
        afm_scene_params_default(&p);
        if (params)
            p = *params;
        return afm::scene::create_scene(*cloud, p, nullptr);
    });
}

void afm_scene_destroy(afm_scene_t *scene) { delete scene; }

int afm_scene_info(const afm_scene_t *scene, afm_scene_info_t *out) {
    return afm::guard([&] {
        if (!scene || !out)
            fail(AFM_EINVAL, "afm_scene_info: NULL argument");
        *out = scene->info;
    });
}

const uint8_t *afm_scene_occupancy(const afm_scene_t *scene) { return scene ? scene->occupancy.data() : nullptr; }

const float *afm_scene_normals(const afm_scene_t *scene) { return scene ? scene->normals.data() : nullptr; }

const float *afm_scene_distance(const afm_scene_t *scene) { return scene ? scene->distance.data() : nullptr; }

const uint8_t *afm_scene_unseen(const afm_scene_t *scene) {
    return scene && !scene->unseen.empty() ? scene->unseen.data() : nullptr;
}

int afm_scene_voxel_of(const afm_scene_t *scene, const double p[3], int ijk[3]) {
    if (!scene || !p || !ijk || !std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        return AFM_EINVAL;
    const int n[3] = {scene->info.nx, scene->info.ny, scene->info.nz};
    int rc = AFM_OK;
    for (int a = 0; a < 3; ++a) {
        double c = std::floor((p[a] - scene->info.origin[a]) / scene->info.resolution);
        if (c < 0 || c >= n[a])
            rc = AFM_ERANGE;
        ijk[a] = static_cast<int>(std::min(std::max(c, 0.0), static_cast<double>(n[a] - 1)));
    }
    return rc;
}

} // extern "C"
