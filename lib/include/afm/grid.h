/* afm/grid.h — a 2D grid of floats over the floor plane: the common currency
 * of the affordance map (likelihood grids), path planning (occupancy, social
 * cost) and object search (viewpoint likelihood).
 *
 * Cell (ix, iy) covers [origin_x + ix·resolution, origin_x + (ix+1)·resolution)
 * × [origin_y + iy·resolution, …) in the map frame (metres), and is stored at
 * cells[iy·nx + ix] (rows of constant y, x fastest). Its centre is at
 * origin + (i + ½)·resolution.
 *
 * An afm_grid_t is a plain view: whoever fills it says who owns cells.
 * Grids the library returns (afm_grid_create) are freed with afm_grid_free.
 *
 * Thread contract: plain data; reading from many threads is safe.
 */
#ifndef AFM_GRID_H
#define AFM_GRID_H

#include <stddef.h>

#include "afm/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int nx, ny;          /* cells along x and y, each >= 1 */
    double resolution;   /* cell edge, metres, > 0 */
    double origin_x;     /* map-frame corner of cell (0, 0), metres */
    double origin_y;
    float *cells;        /* nx·ny values, row-major (x fastest) */
} afm_grid_t;

/* Allocates g->cells for nx·ny cells filled with value and sets the
 * geometry. Returns 0, AFM_EINVAL (bad size or resolution, or more than
 * 2^28 cells) or AFM_ENOMEM. */
AFM_API int afm_grid_create(afm_grid_t *g, int nx, int ny, double resolution, double origin_x, double origin_y,
                            float value);

/* Frees cells allocated by afm_grid_create (or by a function documented to
 * allocate them) and zeroes g. A no-op on NULL. */
AFM_API void afm_grid_free(afm_grid_t *g);

/* The cell holding the map-frame point (x, y): returns 0 and sets *ix, *iy,
 * or AFM_ERANGE when the point is outside the grid (or not finite). */
AFM_API int afm_grid_cell_of(const afm_grid_t *g, double x, double y, int *ix, int *iy);

/* Returns 0 when g is well formed (sizes, finite geometry, cells set),
 * AFM_EINVAL otherwise (afm_error_detail() says what is wrong). */
AFM_API int afm_grid_check(const afm_grid_t *g);

#ifdef __cplusplus
}
#endif

#endif /* AFM_GRID_H */
