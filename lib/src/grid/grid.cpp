// afm_grid_t: allocation, lookup and validation of 2D float grids.
#include "afm/grid.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "common/internal.h"

namespace {

constexpr long long kMaxCells = 1LL << 28;

void check_geometry(int nx, int ny, double resolution, double ox, double oy) {
    if (nx < 1 || ny < 1)
        afm::fail(AFM_EINVAL, "grid: size %d x %d, expected at least 1 x 1", nx, ny);
    if ((long long)nx * ny > kMaxCells)
        afm::fail(AFM_EINVAL, "grid: %d x %d cells exceeds the limit of %lld", nx, ny, kMaxCells);
    if (!(resolution > 0) || !std::isfinite(resolution))
        afm::fail(AFM_EINVAL, "grid: resolution %g, expected a finite value > 0", resolution);
    if (!std::isfinite(ox) || !std::isfinite(oy))
        afm::fail(AFM_EINVAL, "grid: origin (%g, %g) is not finite", ox, oy);
}

} // namespace

extern "C" int afm_grid_create(afm_grid_t *g, int nx, int ny, double resolution, double origin_x, double origin_y,
                               float value) {
    return afm::guard([&] {
        if (!g) afm::fail(AFM_EINVAL, "afm_grid_create: g is NULL");
        check_geometry(nx, ny, resolution, origin_x, origin_y);
        size_t n = (size_t)nx * (size_t)ny;
        float *cells = static_cast<float *>(std::malloc(n * sizeof(float)));
        if (!cells) throw std::bad_alloc();
        for (size_t i = 0; i < n; i++) cells[i] = value;
        g->nx = nx;
        g->ny = ny;
        g->resolution = resolution;
        g->origin_x = origin_x;
        g->origin_y = origin_y;
        g->cells = cells;
    });
}

extern "C" void afm_grid_free(afm_grid_t *g) {
    if (!g) return;
    std::free(g->cells);
    std::memset(g, 0, sizeof *g);
}

extern "C" int afm_grid_cell_of(const afm_grid_t *g, double x, double y, int *ix, int *iy) {
    if (!g || !ix || !iy || !(g->resolution > 0)) return AFM_EINVAL;
    if (!std::isfinite(x) || !std::isfinite(y)) return AFM_ERANGE;
    double fx = std::floor((x - g->origin_x) / g->resolution);
    double fy = std::floor((y - g->origin_y) / g->resolution);
    if (fx < 0 || fy < 0 || fx >= g->nx || fy >= g->ny) return AFM_ERANGE;
    *ix = (int)fx;
    *iy = (int)fy;
    return AFM_OK;
}

extern "C" int afm_grid_check(const afm_grid_t *g) {
    return afm::guard([&] {
        if (!g) afm::fail(AFM_EINVAL, "grid is NULL");
        check_geometry(g->nx, g->ny, g->resolution, g->origin_x, g->origin_y);
        if (!g->cells) afm::fail(AFM_EINVAL, "grid: cells is NULL");
    });
}
