/* afm/search.h — active object search with the affordance map (thesis
 * chapter 6): where a robot should stand, and which way it should look, to
 * see an object that people use, such as a computer monitor in front of a
 * person sitting and working; the best such viewpoints; and a tour that
 * visits them.
 *
 * The view model (§6.2.1.2). The robot pose y = (x, y, θ) that sees the
 * object best is a Gaussian in the frame of a skeleton that uses it
 * (eq. 6.1): R_s ~ N(μ_s, Σ_s), x ahead of the torso, y to its left,
 * θ relative to the skeleton's heading. For skeleton k at (x_k, y_k, θ_k)
 * it becomes R_k ~ N(x_k + B_k·μ_s, B_k·Σ_s·B_kᵀ) in the map frame
 * (eq. 6.2), B_k the rotation by θ_k about z (eq. 6.3). The likelihood of
 * seeing the object from y (eq. 6.4) is
 *     P(z | y) ∝ Σ_k P(a_k | x_k) · N(y; η_k),
 * over the skeletons of the skeleton map, each weighted by its affordance
 * probability. afm drops the z row of eq. 6.2–6.3: a ground robot's camera
 * height is fixed, so the pose is (x, y, θ). Headings are compared as the
 * wrapped difference in [−π, π) (the Gaussian on the circle is then exact
 * to within e^(−π²/(2σ_θ²)), negligible for σ_θ below 1 rad).
 *
 * Grids are afm_grid_t (afm/grid.h), map frame, metres; obstacle grids as
 * in afm/plan.h (free: a finite value in [0, 0.5)).
 *
 * Thread contract: reentrant. afm_search_tour uses a planner, which one
 * thread at a time may use.
 */
#ifndef AFM_SEARCH_H
#define AFM_SEARCH_H

#include <stddef.h>

#include "afm/common.h"
#include "afm/grid.h"
#include "afm/map.h"
#include "afm/plan.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The view model and how eq. 6.4 is evaluated. */
typedef struct {
    /* μ_s: the robot's pose in the skeleton's frame: metres ahead of the
     * torso, metres to its left, heading relative to the skeleton's in
     * radians. */
    double mu[3];
    /* Σ_s: the covariance of (x, y, θ), row-major 3 × 3 (m², m·rad, rad²);
     * symmetric positive definite. */
    double cov[9];
    /* Headings sampled per cell for the best θ: 2π·i/n_theta, i = 0 …
     * n_theta − 1. Default 72 (5°). Range [1, 3600]. */
    int n_theta;
    /* A skeleton's term is dropped beyond this Mahalanobis distance (the
     * thesis: "only close-by skeletons … contribute", §6.2.1.2); the terms
     * dropped are below e^(−cutoff²/2) of the peak. Default 4. Range
     * (0, 20]. */
    double cutoff;
    /* Skeletons whose probability is below this are ignored. Default 0. */
    double min_probability;
} afm_search_params_t;

/* Fills p with the defaults, the view model for computer monitors seen
 * from a sitting-working skeleton map (§6.2.2). The thesis gives no
 * numbers for μ_s and Σ_s, only that the robot stood near the work benches
 * with its camera towards them (Figs. 6.5–6.6). afm's are derived from the
 * desk geometry afm/synth.h models (docs/synth.md): the torso of a seated
 * worker is 0.32–0.42 m from the desk's edge and the monitors 0.7–1.1 m
 * ahead of it, so a robot 0.9 m behind the torso, facing the same way
 * (μ_s = (−0.9, 0, 0)), clears the chair's base (0.3 m) plus its own radius
 * and sees the desk's width 1.6–2 m away inside a 58° camera; σ = 0.25 m
 * along, 0.30 m across and 0.30 rad in heading (Σ_s diagonal) lets it stand
 * where the room leaves space. n_theta 72, cutoff 4, min_probability 0. */
AFM_API void afm_search_params_default(afm_search_params_t *p);

/* The view model for a kind of object by name: "monitor" (the defaults
 * above). Returns 0, AFM_EINVAL (NULL) or AFM_ENOTFOUND (no model for
 * that object). */
AFM_API int afm_search_params_for_object(const char *object, afm_search_params_t *p);

/* The viewpoint likelihood of eq. 6.4 over the free cells of `obstacles`
 * (its geometry; blocked cells get 0): for each cell centre (x, y),
 *     likelihood = max over the sampled θ of Σ_k P_k · N((x, y, θ); η_k),
 * a density in m⁻²·rad⁻¹, and heading the θ of that maximum (radians in
 * [0, 2π); 0 where the likelihood is 0). skeletons are map-frame poses
 * (x, y, theta and probability are used), e.g. afm_map_skeletons of the
 * sitting-working affordance. params NULL means the defaults. Allocates
 * likelihood->cells and, when heading is not NULL, heading->cells (free
 * with afm_grid_free()). Returns 0, AFM_EINVAL (bad grid, params, a
 * covariance that is not positive definite, a skeleton with a non-finite
 * pose or probability) or AFM_ENOMEM; outputs untouched on failure. */
AFM_API int afm_search_likelihood(const afm_map_skeleton_t *skeletons, size_t n, const afm_grid_t *obstacles,
                                  const afm_search_params_t *params, afm_grid_t *likelihood, afm_grid_t *heading);

/* Which poses of an affordance map eq. 6.4 sums over
 * (afm_search_poses_from_map). The thesis sums over "the skeletons in the
 * map"; the skeleton map keeps one pose per nms_radius (0.5 m), so a desk
 * the suppression thinned contributes one term however many poses there
 * scored. */
enum {
    AFM_SEARCH_POSES_SKELETONS = 0, /* the skeleton map (after suppression) */
    AFM_SEARCH_POSES_POSITIVES = 1, /* every (x, y, θ) pose above the model's threshold */
    AFM_SEARCH_POSES_LIKELIHOOD = 2 /* every cell of the likelihood layer with P(a | x) >= min_probability,
                                       at its best pose (the θ and z layers) */
};

/* The poses of affordance a of map that `source` names (above), as a
 * malloc'd array *out of *n entries (free() it; NULL when *n is 0), to pass
 * to afm_search_likelihood. For AFM_SEARCH_POSES_LIKELIHOOD, min_probability
 * in [0, 1] chooses the cells (0: every cell with P > 0; the others ignore
 * it). Returns 0, AFM_EINVAL (NULL, a out of range, another source, a bad
 * min_probability) or AFM_ENOMEM; outputs untouched on failure. */
AFM_API int afm_search_poses_from_map(const afm_map_t *map, size_t a, int source, double min_probability,
                                      afm_map_skeleton_t **out, size_t *n);

/* A viewpoint: where to stand and which way to look. */
typedef struct {
    double x, y;    /* cell centre, map frame, metres */
    double theta;   /* camera heading, radians in [0, 2π) */
    double value;   /* the likelihood there (m⁻²·rad⁻¹) */
} afm_viewpoint_t;

typedef struct {
    /* Most viewpoints to pick. Default 20. Range [1, 100000]. */
    size_t max_count;
    /* Least distance between two picked viewpoints, metres (the
     * suppression radius). Default 1.0. Range [0, 1000]. */
    double radius;
    /* Cells below this share of the best cell's likelihood are never
     * picked. Default 0.05. Range [0, 1]. */
    double min_relative;
} afm_viewpoint_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_viewpoint_params_default(afm_viewpoint_params_t *p);

/* Picks viewpoints from a likelihood grid by non-maximum suppression: the
 * best cell, then the best cell farther than radius from every one picked,
 * and so on (ties: lower cell index first), up to max_count cells with a
 * likelihood > 0 and >= min_relative times the best. Each picked cell is
 * thus the maximum of the cells within radius that were not suppressed.
 * heading (same geometry, or NULL for 0) gives each viewpoint's theta.
 * out must hold params->max_count entries; *n receives the number picked
 * (0 when the grid is all zero), best first. params NULL means the
 * defaults. Returns 0, AFM_EINVAL or AFM_EMISMATCH (heading of another
 * geometry). */
AFM_API int afm_search_viewpoints(const afm_grid_t *likelihood, const afm_grid_t *heading,
                                  const afm_viewpoint_params_t *params, afm_viewpoint_t *out, size_t *n);

/* How the visiting order is found. */
typedef struct {
    /* Instances with at most this many nodes (start included) are solved
     * exactly by Held–Karp dynamic programming. Default 12. Range [0, 20]
     * (0: always the heuristic). */
    size_t exact_max;
    /* 1: improve the nearest-neighbour order by 2-opt and Or-opt moves until
     * none shortens it; 0: nearest neighbour only (the thesis, §6.2.2).
     * Default 1. */
    int improve;
} afm_tour_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_tour_params_default(afm_tour_params_t *p);

/* A visiting order over n nodes from a cost matrix: cost[i·n + j] is the
 * cost from node i to node j (finite, >= 0; need not be symmetric). The
 * tour starts at node 0, visits every node once and ends anywhere (the
 * robot need not come back). order[0..n−1] receives the nodes in visiting
 * order (order[0] = 0) and *total the sum of the costs along it. Exact for
 * n <= exact_max; otherwise nearest neighbour, then (improve) 2-opt
 * (segment reversals, costed in the direction travelled) and Or-opt
 * (moving a run of 1–3 nodes) until neither shortens the tour: never longer
 * than the nearest-neighbour tour, not always optimal. params NULL means
 * the defaults. Returns 0 or AFM_EINVAL (n = 0, NULL, a cost that is
 * negative or not finite). */
AFM_API int afm_search_tour_order(const double *cost, size_t n, const afm_tour_params_t *params, size_t *order,
                                  double *total);

/* A tour from start through viewpoints vp[0..n−1] on the planner's grid:
 * the matrix of path costs C (afm/plan.h, weight w, the planner's reading,
 * directed for AFM_PLAN_COST_CELL; w = 0: path lengths in metres) between
 * start and every viewpoint, by one Dijkstra search per
 * node, then afm_search_tour_order. Viewpoints in blocked cells, outside the
 * grid or unreachable from start are left out. order receives the indices
 * into vp of the viewpoints visited, in visiting order, and *n_order their
 * number (0 when none can be reached); *total the tour's cost. Returns 0,
 * AFM_EINVAL (NULL, bad w or params), AFM_ERANGE / AFM_EINVAL (start
 * outside the grid / in a blocked cell) or AFM_ENOMEM. */
AFM_API int afm_search_tour(afm_planner_t *planner, const double start[2], const afm_viewpoint_t *vp, size_t n,
                            double w, const afm_tour_params_t *params, size_t *order, size_t *n_order,
                            double *total);

#ifdef __cplusplus
}
#endif

#endif /* AFM_SEARCH_H */
