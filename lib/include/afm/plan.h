/* afm/plan.h — context-aware path planning on the floor plane (thesis
 * chapter 7): a 2D obstacle grid from the scene, inflated by the robot's
 * radius; a social cost g_S from the affordance map (eq. 7.1), optionally
 * spread over a disc, or from predicted people (a proxemic Gaussian); A*
 * with the cost of eq. 7.2 in either of its two readings; and the
 * context-aware strategy of Alg. 3.
 *
 * Grids are afm_grid_t (afm/grid.h), map frame, metres.
 *  - An obstacle grid holds 0 where the robot's centre may be and 1 where it
 *    may not. Any grid can serve as one: a cell is free when its value is
 *    finite and in [0, 0.5), blocked otherwise (so NaN, ROS's −1 "unknown"
 *    and 1 are blocked).
 *  - A social cost grid holds g_S in [0, AFM_PLAN_SOCIAL_MAX] and has the
 *    geometry (size, resolution, origin) of the obstacle grid it goes with.
 *
 * The path cost. Eq. 7.2 writes the priority F(x) = g(x) + w·g_S(x) + h(x);
 * afm reads it as A* on a path cost that accumulates the social cost along
 * the path, so that the search minimises a well-defined quantity. Two
 * readings (afm_planner_set_reading), ℓ(u, v) = resolution (4-neighbours)
 * or √2·resolution (diagonals):
 *  - AFM_PLAN_COST_LINE (the default):
 *        C(P) = Σ over steps u→v of ℓ(u, v) · (1 + w · (g_S(u) + g_S(v)) / 2),
 *    the line integral of (1 + w·g_S) with g_S linear along each step (the
 *    trapezoid rule): g_S is a cost per metre, C is the same both ways and
 *    does not change with the grid's resolution.
 *  - AFM_PLAN_COST_CELL:
 *        C(P) = Σ over steps u→v of (ℓ(u, v) + w · g_S(v)),
 *    each step adding w·g_S of the cell it enters, the usual grid A* with a
 *    cost map: g_S is a cost per cell, about 1/resolution times stronger
 *    than in the line reading at the same w (20 times at 0.05 m), and C
 *    differs between the two directions by w·(g_S(goal) − g_S(start)).
 * g(x) is C of the best path found to x, h(x) 31/32 of the octile distance
 * to the goal in metres — admissible and consistent because every step
 * costs at least its length (g_S ≥ 0, w ≥ 0); the 1/32 off lets the open
 * list be buckets without a heap — and A* returns a path of minimal C. With
 * w > 0 the search runs from both ends (bidirectional A*, the same minimal
 * C). w = 0 gives the shortest path (§7.5: "set to 0 if just the shortest
 * path is required"), w = 1 the thesis's minimum-distraction path (§7.5:
 * "set to 1").
 * Moves are 8-connected; a diagonal move is allowed only when both cells it
 * passes between are free (no corner cutting).
 *
 * Thread contract: the grid functions are reentrant. A planner or navigator
 * is not thread-safe: one thread at a time may use it (it reuses its search
 * buffers); separate handles may run concurrently.
 */
#ifndef AFM_PLAN_H
#define AFM_PLAN_H

#include <stddef.h>

#include "afm/common.h"
#include "afm/grid.h"
#include "afm/map.h"
#include "afm/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The largest social cost: eq. 7.1's g_S spans [0, 10] (§7.5). */
#define AFM_PLAN_SOCIAL_MAX 10.0

/* ---- obstacles ------------------------------------------------------------ */

/* Tunables of the obstacle grid made from a scene. */
typedef struct {
    /* The robot's height band above the floor, metres: a floor cell is
     * blocked when the scene has an occupied voxel above it whose vertical
     * span meets [floor_z + z_min, floor_z + z_max], other than the floor's
     * own voxels (see floor_tolerance). Defaults 0.05 and 1.5 (a wheeled
     * base up to a shoulder-high sensor mast). Range 0 <= z_min < z_max <= 10. */
    double z_min, z_max;
    /* The floor's voxels are those whose span meets [floor_z − t, floor_z + t],
     * t = floor_tolerance metres: they hold the floor's points (a floor on a
     * voxel boundary fills the voxels on both sides) and never block, so
     * the band effectively starts at their top. Default 0.03. Range [0, 1]. */
    double floor_tolerance;
    /* 1: a column where the scan saw no floor (no occupied floor voxel) is
     * blocked — outside the walls, under furniture, holes in the scan.
     * 0: such cells are free unless the band holds something. Default 1. */
    int unknown_is_obstacle;
} afm_plan_occupancy_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_plan_occupancy_params_default(afm_plan_occupancy_params_t *p);

/* The obstacle grid of a scene: one cell per voxel column of the scene's
 * grid (same nx, ny, resolution and x, y origin), 1 = blocked, 0 = free, as
 * afm_plan_occupancy_params_t says. params NULL means the defaults.
 * Allocates out->cells; the caller frees them with afm_grid_free(). Returns
 * 0, AFM_EINVAL (NULL, bad params) or AFM_ENOMEM; out is untouched on
 * failure. */
AFM_API int afm_plan_occupancy(const afm_scene_t *scene, const afm_plan_occupancy_params_t *params,
                               afm_grid_t *out);

/* Inflates an obstacle grid by the robot's radius (metres, >= 0): a cell is
 * blocked in *out when it is blocked in obstacles or its centre lies within
 * radius (inclusive) of the centre of a blocked cell, by the exact
 * Euclidean distance transform. out gets obstacles' geometry and the values
 * 0 / 1. Allocates out->cells (free with afm_grid_free()). out may not
 * alias obstacles. Returns 0, AFM_EINVAL (bad grid, radius negative or not
 * finite), AFM_ERANGE (a grid too large for the distance transform) or
 * AFM_ENOMEM. */
AFM_API int afm_plan_inflate(const afm_grid_t *obstacles, double radius, afm_grid_t *out);

/* ---- social cost ----------------------------------------------------------- */

/* How afm_plan_social_cost merges several likelihood grids. */
enum {
    AFM_PLAN_COMBINE_MAX = 0, /* g_S = scale · max_a P(a | x) */
    AFM_PLAN_COMBINE_SUM = 1  /* g_S = scale · Σ_a P(a | x) */
};

/* The social cost of eq. 7.1 on the geometry of `geometry` (an obstacle
 * grid, usually): g_S(x) = clamp(scale · combine_a P(a | x), 0,
 * AFM_PLAN_SOCIAL_MAX), where P(a | x) is the value of likelihood grid a
 * (e.g. afm_map_layer(..., AFM_MAP_LIKELIHOOD, ...)) at the cell holding x's
 * centre, 0 where x lies outside it or the value is not finite. The
 * likelihood grids may have any geometry. combine is AFM_PLAN_COMBINE_MAX or
 * _SUM; scale >= 0 (the thesis: 10, so P = 1 costs the most). n may be 0
 * (a zero cost). Allocates out->cells (free with afm_grid_free()). Returns
 * 0, AFM_EINVAL or AFM_ENOMEM. */
AFM_API int afm_plan_social_cost(const afm_grid_t *likelihoods, size_t n, int combine, double scale,
                                 const afm_grid_t *geometry, afm_grid_t *out);

/* As afm_plan_social_cost, with the likelihood layers of the named
 * affordances of map (names NULL or n_names 0: "sitting-working", the
 * office affordance of §7.4). Returns AFM_ENOTFOUND when a name is not in
 * the map, else as afm_plan_social_cost. */
AFM_API int afm_plan_social_from_map(const afm_map_t *map, const char *const *names, size_t n_names, int combine,
                                     double scale, const afm_grid_t *geometry, afm_grid_t *out);

/* A social cost spread over a disc: out(x) = the highest value of social
 * at the cells whose centres lie within radius metres of x's centre
 * (inclusive, to 1e-9 relative), a grey-scale dilation; non-finite and
 * negative values count as 0, as in afm_plan_social_cost. Eq. 7.1's cost
 * holds P(a | x) at the torso's cell, which the chair blocks; spread over a
 * person's personal space (radius 1.2 m) it reaches the cells the robot
 * passes: in synthetic offices (afm-sim nav, docs/planning.md) its GPMD
 * at w = 1 spends 29 % less path in personal space than the shortest path
 * for 10 % more length, where eq. 7.1's own cost changes nothing. out gets social's
 * geometry; radius 0 copies it. Allocates out->cells (free with
 * afm_grid_free()). Returns 0, AFM_EINVAL (bad grid, radius negative, not
 * finite or over 1000) or AFM_ENOMEM. */
AFM_API int afm_plan_social_spread(const afm_grid_t *social, double radius, afm_grid_t *out);

/* A proxemic cost around people, shaped like the proxemic layer of ROS's
 * social_navigation_layers (Lu, Hershberger & Smart 2014): for a person at
 * (x_k, y_k) facing θ_k and a cell at offset d, with (f, s) the components
 * of d along and across the facing direction,
 *     c_k = A · p_k · exp(−f² / (2σ_f²) − s² / (2σ_s²)),
 * where σ_f = sigma_front when f >= 0 and sigma_back otherwise (so the
 * Gaussian is longer in front), p_k the skeleton's probability (1 when
 * use_probability is 0); the grid holds max_k c_k, clamped to
 * AFM_PLAN_SOCIAL_MAX, and 0 beyond cutoff standard deviations.
 * In synthetic offices this serves better than eq. 7.1's cost (afm-sim nav,
 * docs/planning.md: at w = 1 about a fifth less path inside personal space
 * for some 7 % more length, where eq. 7.1 changes nothing at any w): the likelihood
 * layer holds P at the torso's cell, the chair, which the robot cannot enter
 * anyway, while this spreads the cost over the cells around the person. */
typedef struct {
    double amplitude;     /* A, cost at the person. Default 10. Range [0, 10]. */
    double sigma_front;   /* metres, along the facing direction in front. Default 0.8 */
    double sigma_back;    /* metres, along it behind. Default 0.5 */
    double sigma_side;    /* metres, across it. Default 0.5 */
    double cutoff;        /* standard deviations beyond which the cost is 0. Default 3 */
    int use_probability;  /* 1: scale by each skeleton's probability. Default 1 */
} afm_plan_proxemic_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_plan_proxemic_params_default(afm_plan_proxemic_params_t *p);

/* The proxemic cost of n skeletons (map frame; x, y and theta are used) on
 * the geometry of `geometry`. params NULL means the defaults. Allocates
 * out->cells (free with afm_grid_free()). Returns 0, AFM_EINVAL (bad
 * params, a skeleton with a non-finite pose) or AFM_ENOMEM. */
AFM_API int afm_plan_proxemic_cost(const afm_map_skeleton_t *skeletons, size_t n,
                                   const afm_plan_proxemic_params_t *params, const afm_grid_t *geometry,
                                   afm_grid_t *out);

/* ---- paths and the planner ------------------------------------------------- */

/* A planned path: cell centres from the start's cell to the goal's, map
 * frame, metres. */
typedef struct {
    double *xy;     /* 2·n doubles: x0, y0, x1, y1, …; malloc'd */
    size_t n;       /* points, >= 1 (1 when start and goal share a cell) */
    double length;  /* Σ ℓ over the steps, metres */
    double social;  /* Σ ℓ·(g_S(u) + g_S(v))/2 over the steps: the social cost met, cost·metres
                     * (in either reading) */
    double cost;    /* C(P) as minimised: length + w·social (line reading) or length +
                     * w·Σ g_S(v) over the cells entered (cell reading) */
} afm_path_t;

/* Frees path->xy and zeroes *path. A no-op on NULL. */
AFM_API void afm_path_free(afm_path_t *path);

typedef struct afm_planner afm_planner_t;

/* Creates a planner over a copy of an obstacle grid (already inflated) and,
 * optionally, a social cost grid of the same geometry (NULL: zero cost).
 * Returns a new planner owned by the caller (free with
 * afm_planner_destroy()), or NULL: a bad grid, a social grid of another
 * geometry or with values outside [0, AFM_PLAN_SOCIAL_MAX] (NaN included),
 * more than 2^31 cells, or out of memory (afm_error_detail() says which). */
AFM_API afm_planner_t *afm_planner_create(const afm_grid_t *obstacles, const afm_grid_t *social);

/* Frees a planner. A no-op on NULL. */
AFM_API void afm_planner_destroy(afm_planner_t *planner);

/* Replaces the planner's social cost (NULL: zero everywhere). Same checks
 * as afm_planner_create. Returns 0, AFM_EINVAL or AFM_EMISMATCH (another
 * geometry); the planner is unchanged on failure. */
AFM_API int afm_planner_set_social(afm_planner_t *planner, const afm_grid_t *social);

/* The two readings of eq. 7.2's social term (the path cost above). */
enum {
    AFM_PLAN_COST_LINE = 0, /* ℓ·(1 + w·mean g_S) per step: g_S per metre (the default) */
    AFM_PLAN_COST_CELL = 1  /* ℓ + w·g_S(v) per step into v: g_S per cell entered */
};

/* Sets how the planner's path cost charges the social cost:
 * AFM_PLAN_COST_LINE or AFM_PLAN_COST_CELL. It applies to every later
 * afm_planner_plan, afm_planner_costs and afm_search_tour on this planner
 * (the cell reading's costs are directed: afm_planner_costs gives the cost
 * from start to each target). Returns 0 or AFM_EINVAL (NULL, another
 * value); the planner is unchanged on failure. */
AFM_API int afm_planner_set_reading(afm_planner_t *planner, int reading);

/* The planner's reading (AFM_PLAN_COST_LINE for a new planner), or −1 for
 * NULL. */
AFM_API int afm_planner_reading(const afm_planner_t *planner);

/* The planner's grids, as views owned by the planner (valid until it is
 * changed or destroyed; do not afm_grid_free them): the obstacle grid (0/1)
 * and the social cost. Returns 0 or AFM_EINVAL. */
AFM_API int afm_planner_grids(const afm_planner_t *planner, afm_grid_t *obstacles, afm_grid_t *social);

/* Plans the path of minimal C (see above) from the cell holding start to
 * the cell holding goal (map frame, metres) with social weight w >= 0.
 * Writes the path to *out (the caller frees it with afm_path_free()).
 * Returns 0; AFM_ERANGE when start or goal is outside the grid (or not
 * finite); AFM_EINVAL when either lies in a blocked cell, w is negative or
 * not finite, or an argument is NULL; AFM_ENOTFOUND when no path joins
 * them; AFM_ENOMEM. afm_error_detail() names the point and the cell. out is
 * untouched on failure. */
AFM_API int afm_planner_plan(afm_planner_t *planner, const double start[2], const double goal[2], double w,
                             afm_path_t *out);

/* The minimal cost C from start to each of n targets (map frame, metres,
 * 2·n doubles) with social weight w, into costs[n]: one Dijkstra search
 * that stops when every target is settled, so it equals afm_planner_plan's
 * cost for every target (w = 0: path lengths). A target that cannot be
 * reached gets INFINITY. Returns 0, or as afm_planner_plan for a bad start,
 * w or target (AFM_ERANGE: outside; AFM_EINVAL: blocked). */
AFM_API int afm_planner_costs(afm_planner_t *planner, const double start[2], const double *targets, size_t n,
                              double w, double *costs);

/* Cells expanded (taken off the open list) by the last afm_planner_plan or
 * afm_planner_costs on this planner; 0 before the first. */
AFM_API size_t afm_planner_expanded(const afm_planner_t *planner);

/* ---- the context-aware strategy (Alg. 3) ----------------------------------- */

/* What the navigator is following. */
enum {
    AFM_NAV_GPMD = 0,    /* the Global Path with Minimal Distractions, P_A */
    AFM_NAV_SHORTEST = 1 /* the shortest path P_S, replanned on detections */
};

typedef struct {
    /* Social weight of the GPMD, and of replanned shortest paths on the
     * costs revealed by detections. Default 1 (§7.5). Range [0, 1e6]. */
    double w;
    /* T_p of Alg. 3: the GPMD is followed when (len(P_A) − len(P_S)) /
     * len(P_S) <= path_threshold. Default 0.25 (the thesis gives no value;
     * §7.4.3: set it by the task's urgency). Range [0, 1e6]. */
    double path_threshold;
    /* The human detector's range, metres: a detection reveals the social
     * cost of every cell whose centre lies within this distance of the
     * detection centre (Alg. 3, line 10). Default 3.0 (an RGB-D person
     * detector; the Kinect-class camera of afm/synth.h sees 4 m). Range
     * (0, 1e3]. */
    double sensor_range;
    /* How the GPMD and the replanned paths charge g_S: AFM_PLAN_COST_LINE
     * or AFM_PLAN_COST_CELL (the path cost above; the cell reading is
     * about 1/resolution times stronger at the same w). Default
     * AFM_PLAN_COST_LINE. */
    int reading;
} afm_navigator_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_navigator_params_default(afm_navigator_params_t *p);

typedef struct afm_navigator afm_navigator_t;

/* Creates a navigator over copies of an (inflated) obstacle grid and the
 * affordance social cost g_S (same geometry; NULL is a zero cost). params
 * NULL means the defaults. Returns a new navigator owned by the caller
 * (free with afm_navigator_destroy()), or NULL on bad input (as
 * afm_planner_create) or out of memory. */
AFM_API afm_navigator_t *afm_navigator_create(const afm_grid_t *obstacles, const afm_grid_t *social,
                                              const afm_navigator_params_t *params);

/* Frees a navigator. A no-op on NULL. */
AFM_API void afm_navigator_destroy(afm_navigator_t *nav);

/* Copies the navigator's parameters to *out. Returns 0 or AFM_EINVAL. */
AFM_API int afm_navigator_get_params(const afm_navigator_t *nav, afm_navigator_params_t *out);

/* Alg. 3, lines 1–6, for a new task: forgets earlier detections, plans P_S
 * (w = 0) and P_A (the GPMD: weight params.w on g_S), and chooses. *mode
 * receives AFM_NAV_GPMD or AFM_NAV_SHORTEST and *path the path to follow
 * (the caller frees it with afm_path_free()). shortest and gpmd, when not
 * NULL, receive P_S and P_A too (caller frees). Errors as
 * afm_planner_plan; outputs untouched on failure. */
AFM_API int afm_navigator_start(afm_navigator_t *nav, const double start[2], const double goal[2], int *mode,
                                afm_path_t *path, afm_path_t *shortest, afm_path_t *gpmd);

/* Alg. 3, lines 10–12: a human was detected while the robot stands at
 * robot (map frame, metres). Every cell within sensor_range of center
 * (the thesis: the robot's own position, the detector's range; a caller
 * may pass the person's position instead; NULL means robot) gets its
 * affordance cost g_S in the navigator's cost map, which starts at zero;
 * the path from robot to the task's goal is replanned with weight w on
 * that map and written to *path (caller frees). In AFM_NAV_GPMD mode the
 * whole g_S is already known, so the replanned path is the GPMD from robot.
 * Returns 0, AFM_EINVAL (no task started, or as afm_planner_plan),
 * AFM_ERANGE, AFM_ENOTFOUND or AFM_ENOMEM. */
AFM_API int afm_navigator_detect(afm_navigator_t *nav, const double robot[2], const double center[2],
                                 afm_path_t *path);

/* afm_navigator_detect with this detection's sensor range in metres instead
 * of params.sensor_range (range <= 0: params.sensor_range), for detectors
 * whose range varies (afmd's human_detection_t.sensor_range). A NaN or a
 * range over 1000 m is AFM_EINVAL. */
AFM_API int afm_navigator_detect_within(afm_navigator_t *nav, const double robot[2], const double center[2],
                                        double range, afm_path_t *path);

/* The navigator's current cost map (the g_S revealed so far in
 * AFM_NAV_SHORTEST mode, the whole g_S in AFM_NAV_GPMD mode, zero before
 * a task), as a view owned by the navigator, valid until its next call.
 * Returns 0 or AFM_EINVAL. */
AFM_API int afm_navigator_cost(const afm_navigator_t *nav, afm_grid_t *out);

#ifdef __cplusplus
}
#endif

#endif /* AFM_PLAN_H */
