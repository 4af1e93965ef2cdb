/* afm/navsim.h — measuring and simulating human-aware navigation (thesis
 * §7.5): the measures human-aware navigation is judged by, taken on a path
 * among people, and a run of the context-aware strategy of Alg. 3 in a
 * world where people sit at known places and a detector with a range finds
 * them.
 *
 * The measures (as in Kruse et al., "Human-aware robot navigation: a
 * survey", RAS 2013, and the proxemics of Hall 1966): the path's length,
 * the length and the time (at a given speed) it spends inside a person's
 * personal space (1.2 m), and its smallest distance to a person. Distances
 * are to a person's torso position (x, y), map frame, metres.
 *
 * Thread contract: afm_nav_measure is reentrant; afm_navigator_simulate
 * uses a navigator, which one thread at a time may use.
 */
#ifndef AFM_NAVSIM_H
#define AFM_NAVSIM_H

#include <stddef.h>

#include "afm/common.h"
#include "afm/map.h"
#include "afm/plan.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    /* Radius of a person's personal space, metres. Default 1.2 (Hall's
     * personal distance, far phase). Range (0, 100]. */
    double personal_radius;
    /* Robot speed, m/s, for the time inside personal space. Default 0.5.
     * Range (0, 100]. */
    double speed;
} afm_nav_measure_params_t;

/* Fills p with the documented defaults. */
AFM_API void afm_nav_measure_params_default(afm_nav_measure_params_t *p);

typedef struct {
    double length;          /* the polyline's length, metres */
    double personal_length; /* metres of it inside some person's personal space (the union, counted once) */
    double personal_time;   /* personal_length / speed, seconds */
    double min_distance;    /* least distance from the polyline to a person, metres; INFINITY without people */
} afm_nav_measures_t;

/* Measures a path (its polyline through path->xy) among n people (x and y
 * of each are used). Exact: the part of each segment inside a disc is an
 * interval, and the intervals' union is measured. params NULL means the
 * defaults. Returns 0 or AFM_EINVAL (NULL, a path without points, bad
 * params, a non-finite coordinate). */
AFM_API int afm_nav_measure(const afm_path_t *path, const afm_map_skeleton_t *people, size_t n,
                            const afm_nav_measure_params_t *params, afm_nav_measures_t *out);

/* Where a detection raises the cost (afm_navigator_simulate's reveal). */
enum {
    AFM_NAV_REVEAL_ROBOT = 0, /* within sensor range of the robot (the thesis, Alg. 3 line 10) */
    AFM_NAV_REVEAL_PERSON = 1 /* within sensor range of each person detected */
};

/* Runs Alg. 3 from start to goal among n seated people: afm_navigator_start
 * chooses the GPMD or the shortest path; in AFM_NAV_SHORTEST mode the robot
 * walks its path cell by cell and, at the first cell from which a person
 * not yet detected lies within the navigator's sensor_range (no line of
 * sight is required: the thesis's detector looks where the affordance map
 * says people sit), calls afm_navigator_detect from there — centred on the
 * robot (reveal AFM_NAV_REVEAL_ROBOT, the thesis) or on each person just
 * detected (AFM_NAV_REVEAL_PERSON) — and walks on along the new path.
 * Every person is detected once. *executed receives the path walked, start
 * to goal (caller frees with afm_path_free(); its length is the polyline's,
 * its social and cost fields are 0); *mode the mode chosen; *detections
 * (may be NULL) the number of replans. Returns 0, AFM_EINVAL (a bad
 * argument or reveal), or as afm_navigator_start and afm_navigator_detect;
 * outputs untouched on failure. */
AFM_API int afm_navigator_simulate(afm_navigator_t *nav, const double start[2], const double goal[2],
                                   const afm_map_skeleton_t *people, size_t n, int reveal, afm_path_t *executed,
                                   int *mode, size_t *detections);

#ifdef __cplusplus
}
#endif

#endif /* AFM_NAVSIM_H */
