// afmctl's pictures: an affordance grid as received from afmd, its walls
// and furniture (the obstacle grid of the same update) in grey, with a path
// or viewpoints over it (the thesis's Figs. 7.3-7.6 and 6.5-6.7).
#ifndef AFMCTL_PICTURE_H
#define AFMCTL_PICTURE_H

#include <lcmtypes/afm.hpp>

#include <string>

namespace afmctl {

// Writes grid (likelihood, inferno colours), the blocked cells of obstacles
// (may be NULL: none drawn) in grey, and the reply's path (for an AUTO
// plan, the path to follow) to png. Returns false with a message on stderr
// when the PNG cannot be written.
bool draw_plan(const afm::affordance_grid_t &grid, const afm::obstacle_grid_t *obstacles, const afm::plan_reply_t &r,
               const double start[2], const double goal[2], const std::string &png);

// The grid and obstacles with the viewpoints (circle and heading) and the
// tour joining them in visiting order from start.
bool draw_search(const afm::affordance_grid_t &grid, const afm::obstacle_grid_t *obstacles,
                 const afm::search_reply_t &r, const double start[2], const std::string &png);

} // namespace afmctl

#endif
