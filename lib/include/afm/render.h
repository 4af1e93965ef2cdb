/* afm/render.h — pictures of scenes for people (PNG, drawn with OpenCV),
 * and the line plots of the learning figures.
 *
 * Plan views look down the z axis with +x to the right and +y up, one
 * voxel column per `pixels_per_voxel`² block of pixels, with a 1 m scale
 * bar and a colour legend.
 *
 * Thread contract: reentrant.
 */
#ifndef AFM_RENDER_H
#define AFM_RENDER_H

#include <stddef.h>

#include "afm/common.h"
#include "afm/labels.h"
#include "afm/map.h"
#include "afm/scene.h"
#include "afm/search.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    /* Height above the floor of the highest occupied voxel of each column
     * (up to max_height, so that a ceiling does not hide the room). */
    AFM_VIEW_HEIGHT = 0,
    /* The distance transform DT on the horizontal slice at `height` above
     * the floor, up to 1 m; occupied voxels black. */
    AFM_VIEW_DISTANCE = 1,
    /* The normal of the highest occupied voxel of each column (up to
     * max_height) as a colour: red = +x, green = +y, blue = +z. */
    AFM_VIEW_NORMALS = 2
} afm_scene_view_t;

typedef struct {
    /* Pixels per voxel side. Default 6. Range [1, 64]. */
    int pixels_per_voxel;
    /* AFM_VIEW_DISTANCE: the slice's height above the floor, metres.
     * Default 0.6 (a seated person's torso). */
    double height;
    /* AFM_VIEW_HEIGHT and _NORMALS: ignore voxels higher than this above the
     * floor, metres. Default 2.0. */
    double max_height;
} afm_render_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_render_params_default(afm_render_params_t *p);

/* Draws a plan view of the scene and writes it as a PNG file (atomically:
 * a temporary file renamed into place). view is an afm_scene_view_t (an int
 * so that a bad value from C is an error, not undefined behaviour in C++).
 * params NULL means the defaults.
 * Returns 0, AFM_EINVAL (bad argument or parameter), AFM_ERANGE (the picture
 * would exceed 16384 pixels a side) or AFM_EIO (cannot write path). */
AFM_API int afm_render_scene_png(const afm_scene_t *scene, int view, const afm_render_params_t *params,
                                 const char *path);

/* Draws labels over a plan view of the scene (the thesis's Fig. 3.8b): the
 * height view in greys; each region label's hips region (thick outline), feet
 * region (thin) and work surface (dashed) in its affordance's colour; and
 * every expanded positive pose as a circle at the torso with a stroke along
 * its heading (poses differing only in z are drawn once). Colours:
 * sitting-relaxing blue, sitting-working red, standing-working green, other
 * affordances from a fixed palette. Same returns as afm_render_scene_png. */
AFM_API int afm_render_labels_png(const afm_scene_t *scene, const afm_labels_t *labels,
                                  const afm_render_params_t *params, const char *path);

/* Pictures of an affordance map (afm_render_map_png's view). */
enum {
    /* The skeleton map over the height view in greys: each skeleton's torso
     * as a circle with a stroke along its heading, in its affordance's
     * colour, filled when it is the more probable (thesis Figs. 3.9, 5.3).
     * Skeletons flagged by the 3D check are drawn crossed. */
    AFM_MAP_VIEW_SKELETONS = 0,
    /* One affordance's decision function (its best score over θ and z per
     * cell) as a heat map over the height view, with the decision boundary
     * (score = threshold) as a thick contour and two more levels above it as
     * thin ones (thesis Figs. 3.10, 5.4). */
    AFM_MAP_VIEW_SCORE = 1,
    /* One affordance's likelihood grid, P(a | best pose), 0 to 1. */
    AFM_MAP_VIEW_LIKELIHOOD = 2
};

/* Draws the map of the scene as a PNG (atomically). affordance is the map's
 * affordance index, or -1 for every affordance (AFM_MAP_VIEW_SKELETONS
 * only). The map must have been inferred on this scene's grid. Returns 0,
 * AFM_EINVAL, AFM_EMISMATCH, AFM_ERANGE or AFM_EIO. */
AFM_API int afm_render_map_png(const afm_scene_t *scene, const afm_map_t *map, int affordance, int view,
                               const afm_render_params_t *params, const char *path);

/* ---- plan views with overlays (afm-plan, afm-search; lib/src/render/plan_view.cpp) */

/* A polyline: 2·n doubles x0, y0, x1, … (map frame, metres), its colour,
 * width in pixels (0: 2) and legend entry (NULL: none). */
typedef struct {
    const double *xy;
    size_t n;
    unsigned char rgb[3];
    int width;
    const char *label;
} afm_render_line_t;

/* What afm_render_plan_png draws over the height view in greys, bottom up.
 * Zero-initialise it and set what is wanted; every member may stay 0/NULL. */
typedef struct {
    const char *title;
    const afm_grid_t *blocked;  /* an obstacle grid (afm/plan.h): blocked cells darker */
    const char *blocked_label;  /* its legend entry */
    const afm_grid_t *heat;     /* a heat map of any geometry: finite values > heat_lo */
    double heat_lo, heat_hi;    /* coloured (inferno) over [heat_lo, heat_hi], lo < hi,
                                   fading out over the lowest 15 % of the range */
    const char *heat_label;     /* the colour bar's unit */
    const afm_render_line_t *lines;
    size_t n_lines;
    const afm_map_skeleton_t *skeletons; /* circles and heading strokes, filled when P >= 0.5 */
    size_t n_skeletons;
    const char *skeleton_affordance;     /* their colour and legend entry */
    const afm_viewpoint_t *viewpoints;   /* markers with heading arrows, numbered 1… in this order */
    size_t n_viewpoints;
    const double *start, *goal;          /* markers (2 doubles each), or NULL */
    const char *skeleton_label;          /* the skeletons' legend entry (NULL: "<affordance> skeletons (n)") */
} afm_render_overlay_t;

/* Draws a plan view of the scene with the overlay and a legend beside it,
 * and writes it as a PNG (atomically). Returns 0, AFM_EINVAL (bad argument,
 * grid or overlay), AFM_ERANGE or AFM_EIO. */
AFM_API int afm_render_plan_png(const afm_scene_t *scene, const afm_render_overlay_t *overlay,
                                const afm_render_params_t *params, const char *path);

/* ---- line plots (learning figures: imbalance sweeps, training curves) ----
 *
 * Axes with tick marks at round numbers, tick labels, axis labels and a
 * title; one polyline per series with optional point markers; a legend.
 * White ground, dark ink, like the plan views. */

/* Where the legend goes. */
typedef enum {
    AFM_PLOT_LEGEND_AUTO = 0, /* the corner of the plotting area whose box covers
                               * the fewest points of the lines (ties: top right first) */
    AFM_PLOT_LEGEND_TOP_RIGHT = 1,
    AFM_PLOT_LEGEND_BOTTOM_RIGHT = 2,
    AFM_PLOT_LEGEND_TOP_LEFT = 3,
    AFM_PLOT_LEGEND_BOTTOM_LEFT = 4,
    AFM_PLOT_LEGEND_NONE = 5
} afm_plot_legend_t;

/* One line of a plot. */
typedef struct {
    const char *name;        /* legend entry; NULL or "": not listed */
    const double *x, *y;     /* n points; a non-finite y breaks the line */
    size_t n;
    int use_rgb;             /* 1: drawn in rgb; 0 (default): in the palette's
                              * colour for the series' index (afm_plot_palette) */
    unsigned char rgb[3];
    int thickness;           /* line width, pixels; default 2, range [1, 20] */
    int markers;             /* 1 (default): a small filled circle at every point */
} afm_plot_series_t;

/* One plot. */
typedef struct {
    const char *title, *xlabel, *ylabel; /* NULL: none */
    const afm_plot_series_t *series;
    size_t n_series;
    /* Axis ranges; NaN (the default) extends the data's range to round
     * ticks; a finite value is used exactly. */
    double xmin, xmax, ymin, ymax;
    int log_y;               /* 1: logarithmic y axis (base 10), only positive y drawn */
    int width, height;       /* pixels; default 640 × 420, at least 160 × 120 */
    int legend;              /* an afm_plot_legend_t; default AFM_PLOT_LEGEND_AUTO */
} afm_plot_t;

/* Fill s and p with the defaults above (no points, no series). */
AFM_API void afm_plot_series_default(afm_plot_series_t *s);
AFM_API void afm_plot_default(afm_plot_t *p);

/* The palette's colour i (Tableau 10: ten distinct colours, then repeats). */
AFM_API void afm_plot_palette(size_t i, unsigned char rgb[3]);

/* Draws plots[0..n) one above the other, centred on a white ground (the
 * widest sets the width), and writes them as a PNG (atomically). Returns 0,
 * AFM_EINVAL (NULL argument, n == 0, a series without its arrays, a bad
 * thickness, size or legend) or AFM_EIO. */
AFM_API int afm_render_plots_png(const afm_plot_t *plots, size_t n, const char *path);

#ifdef __cplusplus
}
#endif

#endif /* AFM_RENDER_H */
