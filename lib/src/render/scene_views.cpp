// Plan views of a scene (afm/render.h): height, distance-transform slice,
// surface normals, each with a 1 m scale bar and a legend.
#include "afm/render.h"

#include "common/internal.h"
#include "io/cloud_impl.h"
#include "render/canvas.h"
#include "scene/scene_impl.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

using afm::fail;

namespace afm {
namespace render {
namespace {

// The highest occupied voxel of column (i, j) at most max_iz, or -1.
int top_voxel(const afm_scene &s, int i, int j, int max_iz) {
    for (int k = std::min(max_iz, s.info.nz - 1); k >= 0; --k)
        if (s.occupancy[s.index(i, j, k)])
            return k;
    return -1;
}

cv::Mat height_view(const afm_scene &s, const afm_render_params_t &p, Legend &legend) {
    legend = Legend{"height above floor", 0, p.max_height, "m", cv::COLORMAP_VIRIDIS};
    return height_plan(s, p.max_height, cv::COLORMAP_VIRIDIS);
}

cv::Mat distance_view(const afm_scene &s, const afm_render_params_t &p, Legend &legend) {
    const double kMax = 1.0;
    cv::Mat img(s.info.ny, s.info.nx, CV_8UC3, cv::Scalar(0, 0, 0));
    int k = s.cell_of(s.info.floor_z + p.height, 2);
    k = std::min(std::max(k, 0), s.info.nz - 1);
    for (int j = 0; j < s.info.ny; ++j)
        for (int i = 0; i < s.info.nx; ++i) {
            size_t v = s.index(i, j, k);
            if (!s.occupancy[v])
                img.at<cv::Vec3b>(plan_row(s, j), i) = colormap(s.distance[v] / kMax, cv::COLORMAP_TURBO);
        }
    legend = Legend{format("distance at %.2f m above floor", p.height), 0, kMax, "m", cv::COLORMAP_TURBO};
    return img;
}

cv::Mat normals_view(const afm_scene &s, const afm_render_params_t &p, Legend &legend) {
    const int max_iz = s.cell_of(s.info.floor_z + p.max_height, 2);
    cv::Mat img(s.info.ny, s.info.nx, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int j = 0; j < s.info.ny; ++j)
        for (int i = 0; i < s.info.nx; ++i) {
            int k = top_voxel(s, i, j, max_iz);
            if (k < 0)
                continue;
            const float *n = &s.normals[3 * s.index(i, j, k)];
            auto c = [](float v) { return static_cast<uint8_t>(std::lround(std::min(std::max(v, -1.0f), 1.0f) * 127.5f + 127.5f)); };
            img.at<cv::Vec3b>(plan_row(s, j), i) = cv::Vec3b(c(n[2]), c(n[1]), c(n[0])); // BGR
        }
    legend = Legend{"top surface normal: R +x, G +y, B +z", 0, 0, "", -1};
    return img;
}

} // namespace
} // namespace render
} // namespace afm

extern "C" {

void afm_render_params_default(afm_render_params_t *p) {
    if (!p)
        return;
    p->pixels_per_voxel = 6;
    p->height = 0.6;
    p->max_height = 2.0;
}

int afm_render_scene_png(const afm_scene_t *scene, int view, const afm_render_params_t *params,
                         const char *path) {
    return afm::guard([&] {
        if (!scene || !path)
            fail(AFM_EINVAL, "afm_render_scene_png: scene or path is NULL");
        afm_render_params_t p;
        afm_render_params_default(&p);
        if (params)
            p = *params;
        if (p.pixels_per_voxel < 1 || p.pixels_per_voxel > 64)
            fail(AFM_EINVAL, "render: pixels_per_voxel %d is outside [1, 64]", p.pixels_per_voxel);
        if (!(p.max_height > 0) || !std::isfinite(p.max_height) || !std::isfinite(p.height))
            fail(AFM_EINVAL, "render: height and max_height must be finite, max_height > 0");
        afm::render::Legend legend;
        cv::Mat plan;
        switch (view) {
        case AFM_VIEW_HEIGHT: plan = afm::render::height_view(*scene, p, legend); break;
        case AFM_VIEW_DISTANCE: plan = afm::render::distance_view(*scene, p, legend); break;
        case AFM_VIEW_NORMALS: plan = afm::render::normals_view(*scene, p, legend); break;
        default: fail(AFM_EINVAL, "render: unknown view %d", view);
        }
        afm::render::write_png(afm::render::frame(plan, *scene, p.pixels_per_voxel, legend), path);
    });
}

} // extern "C"
