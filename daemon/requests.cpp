// Planning, search and human detections answered from a View (requests.h).
#include "requests.h"

#include "afm/search.h"

#include <cmath>
#include <vector>

namespace afmd {

namespace {

using PlanReply = afm::plan_reply_t;
using SearchReply = afm::search_reply_t;

bool finite(double v) { return std::isfinite(v); }

// The social cost g_S for the named affordances (empty: sitting-working
// when the map has it, else every affordance): eq. 7.1 on their likelihood
// grids, or the proxemic cost round their skeletons.
int social_of(const View &v, const std::vector<std::string> &names, bool proxemic, int combine, afm_grid_t &out,
              std::string &unknown) {
    std::vector<size_t> which;
    if (names.empty()) {
        const int sw = v.find("sitting-working");
        for (size_t i = 0; i < v.names.size(); ++i)
            if (sw < 0 || static_cast<int>(i) == sw)
                which.push_back(i);
    }
    for (const std::string &n : names) {
        const int i = v.find(n);
        if (i < 0) {
            unknown = n;
            return AFM_ENOTFOUND;
        }
        which.push_back(static_cast<size_t>(i));
    }
    if (proxemic) {
        std::vector<afm_map_skeleton_t> people;
        for (size_t i : which)
            people.insert(people.end(), v.skeletons[i].begin(), v.skeletons[i].end());
        return afm_plan_proxemic_cost(people.data(), people.size(), nullptr, &v.obstacles.g, &out);
    }
    std::vector<afm_grid_t> grids;
    for (size_t i : which)
        grids.push_back(v.likelihood[i]->g);
    return afm_plan_social_cost(grids.data(), grids.size(), combine, AFM_PLAN_SOCIAL_MAX, &v.obstacles.g, &out);
}

// Where a point lies on the obstacle grid: 0 free, 1 outside, 2 blocked.
int place(const View &v, double x, double y) {
    int ix, iy;
    if (afm_grid_cell_of(&v.obstacles.g, x, y, &ix, &iy) != AFM_OK)
        return 1;
    return v.obstacles.g.cells[static_cast<size_t>(iy) * v.obstacles.g.nx + ix] >= 0.5f ? 2 : 0;
}

void fill_path(PlanReply &r, const afm_path_t &p) {
    r.npoints = static_cast<int32_t>(p.n);
    r.path_x.resize(p.n);
    r.path_y.resize(p.n);
    for (size_t i = 0; i < p.n; ++i) {
        r.path_x[i] = static_cast<float>(p.xy[2 * i]);
        r.path_y[i] = static_cast<float>(p.xy[2 * i + 1]);
    }
    r.length = static_cast<float>(p.length);
    r.social_cost = static_cast<float>(p.social);
    r.cost = static_cast<float>(p.cost);
}

struct Path {
    afm_path_t p{};
    ~Path() { afm_path_free(&p); }
};

struct Grid {
    afm_grid_t g{};
    ~Grid() { afm_grid_free(&g); }
};

} // namespace

Requests::~Requests() {
    for (Task &t : tasks_)
        afm_navigator_destroy(t.nav);
}

afm::plan_reply_t Requests::plan(const View *view, const afm::plan_request_t &q) {
    const int64_t id = q.request_id;
    if (id == 0)
        return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST, "request_id must not be 0");
    if (q.frame != frame_)
        return reply_for<PlanReply>(id, PlanReply::STATUS_WRONG_FRAME,
                                    "frame '" + q.frame + "' is not the map frame '" + frame_ + "'");
    if (!finite(q.start_x) || !finite(q.start_y) || !finite(q.goal_x) || !finite(q.goal_y) || !std::isfinite(q.w) ||
        !std::isfinite(q.path_threshold) || !std::isfinite(q.robot_radius))
        return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST, "a number is not finite");
    if (q.strategy < afm::plan_request_t::STRATEGY_AUTO || q.strategy > afm::plan_request_t::STRATEGY_MIN_DISTRACTION ||
        (q.combine != afm::plan_request_t::COMBINE_MAX && q.combine != afm::plan_request_t::COMBINE_SUM))
        return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST, "unknown strategy or combine");
    if (q.w > 1e6f || q.path_threshold > 1e6f)
        return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST, "w or path_threshold above 1e6");
    if (q.robot_radius >= 0 && view && std::fabs(q.robot_radius - view->robot_radius) > 1e-6)
        return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST,
                                    "robot_radius differs from afmd's --robot-radius; give -1 for it");
    if (!view)
        return reply_for<PlanReply>(id, PlanReply::STATUS_NO_MAP, "no map yet: no scan has been integrated");
    const int ps = place(*view, q.start_x, q.start_y), pg = place(*view, q.goal_x, q.goal_y);
    if (ps == 1)
        return reply_for<PlanReply>(id, PlanReply::STATUS_START_OUTSIDE, "start is outside the map");
    if (pg == 1)
        return reply_for<PlanReply>(id, PlanReply::STATUS_GOAL_OUTSIDE, "goal is outside the map");
    if (ps == 2)
        return reply_for<PlanReply>(id, PlanReply::STATUS_START_BLOCKED, "start is in an (inflated) obstacle");
    if (pg == 2)
        return reply_for<PlanReply>(id, PlanReply::STATUS_GOAL_BLOCKED, "goal is in an (inflated) obstacle");
    Grid social;
    std::string unknown;
    const std::vector<std::string> names(q.affordances.begin(), q.affordances.end());
    const int combine = q.combine == afm::plan_request_t::COMBINE_SUM ? AFM_PLAN_COMBINE_SUM : AFM_PLAN_COMBINE_MAX;
    int rc = social_of(*view, names, proxemic_, combine, social.g, unknown);
    if (rc == AFM_ENOTFOUND)
        return reply_for<PlanReply>(id, PlanReply::STATUS_UNKNOWN_AFFORDANCE, "the map has no affordance '" + unknown + "'");
    if (rc != AFM_OK)
        return reply_for<PlanReply>(id, PlanReply::STATUS_INTERNAL, afm_error_detail());
    afm_navigator_params_t np;
    afm_navigator_params_default(&np);
    if (q.w >= 0)
        np.w = q.w;
    if (q.path_threshold >= 0)
        np.path_threshold = q.path_threshold;
    const double start[2] = {q.start_x, q.start_y}, goal[2] = {q.goal_x, q.goal_y};
    afm_navigator_t *nav = afm_navigator_create(&view->obstacles.g, &social.g, &np);
    if (!nav)
        return reply_for<PlanReply>(id, PlanReply::STATUS_INTERNAL, afm_error_detail());
    Path follow, shortest, gpmd;
    int mode = AFM_NAV_SHORTEST;
    rc = afm_navigator_start(nav, start, goal, &mode, &follow.p, &shortest.p, &gpmd.p);
    if (rc != AFM_OK) {
        afm_navigator_destroy(nav);
        if (rc == AFM_ENOTFOUND)
            return reply_for<PlanReply>(id, PlanReply::STATUS_NO_PATH, "no free path joins start and goal");
        return reply_for<PlanReply>(id, PlanReply::STATUS_INTERNAL, afm_error_detail());
    }
    PlanReply r = reply_for<PlanReply>(id, PlanReply::STATUS_OK, "");
    r.shortest_length = static_cast<float>(shortest.p.length);
    r.min_distraction_length = static_cast<float>(gpmd.p.length);
    if (q.strategy == afm::plan_request_t::STRATEGY_SHORTEST) {
        fill_path(r, shortest.p);
        r.strategy = afm::plan_request_t::STRATEGY_SHORTEST;
    } else if (q.strategy == afm::plan_request_t::STRATEGY_MIN_DISTRACTION) {
        fill_path(r, gpmd.p);
        r.strategy = afm::plan_request_t::STRATEGY_MIN_DISTRACTION;
    } else {
        fill_path(r, follow.p);
        r.strategy = mode == AFM_NAV_GPMD ? afm::plan_request_t::STRATEGY_MIN_DISTRACTION : afm::plan_request_t::STRATEGY_SHORTEST;
    }
    r.message = mode == AFM_NAV_GPMD ? "Alg. 3 chose the path of minimal distraction"
                                     : "Alg. 3 chose the shortest path; detections will replan it";
    // Remember the task for human detections (Alg. 3, lines 7-12).
    for (auto it = tasks_.begin(); it != tasks_.end(); ++it)
        if (it->id == id) {
            afm_navigator_destroy(it->nav);
            tasks_.erase(it);
            break;
        }
    if (tasks_.size() >= max_tasks_) {
        afm_navigator_destroy(tasks_.front().nav);
        tasks_.pop_front();
    }
    tasks_.push_back({id, {goal[0], goal[1]}, np.w, nav, r.strategy});
    return r;
}

afm::plan_reply_t Requests::humans(const View *view, const afm::human_detection_t &d) {
    const int64_t id = d.request_id;
    if (d.frame != frame_)
        return reply_for<PlanReply>(id, PlanReply::STATUS_WRONG_FRAME,
                                    "frame '" + d.frame + "' is not the map frame '" + frame_ + "'");
    if (!finite(d.robot_x) || !finite(d.robot_y))
        return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST, "robot position is not finite");
    if (d.center != afm::human_detection_t::CENTER_ROBOT && d.center != afm::human_detection_t::CENTER_PERSONS)
        return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST, "unknown center");
    if (d.center == afm::human_detection_t::CENTER_PERSONS && d.npersons <= 0)
        return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST, "center is CENTER_PERSONS but no person");
    if (std::isnan(d.sensor_range) || d.sensor_range > 1000)
        return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST, "sensor_range must be a number <= 1000 m");
    for (int i = 0; i < d.npersons; ++i)
        if (!std::isfinite(d.person_x[static_cast<size_t>(i)]) || !std::isfinite(d.person_y[static_cast<size_t>(i)]))
            return reply_for<PlanReply>(id, PlanReply::STATUS_BAD_REQUEST, "a person's position is not finite");
    if (!view)
        return reply_for<PlanReply>(id, PlanReply::STATUS_NO_MAP, "no map yet");
    Task *task = nullptr;
    for (Task &t : tasks_)
        if (t.id == d.plan_request_id)
            task = &t;
    if (!task)
        return reply_for<PlanReply>(id, PlanReply::STATUS_UNKNOWN_PLAN,
                                    "no task with plan_request_id " + std::to_string(d.plan_request_id));
    const double robot[2] = {d.robot_x, d.robot_y};
    if (place(*view, robot[0], robot[1]) == 1)
        return reply_for<PlanReply>(id, PlanReply::STATUS_START_OUTSIDE, "the robot is outside the map");
    Path path;
    int rc = AFM_OK;
    // sensor_range <= 0: the navigator's default (afm_navigator_params_default).
    const double range = d.sensor_range > 0 ? d.sensor_range : 0.0;
    if (d.center == afm::human_detection_t::CENTER_ROBOT) {
        rc = afm_navigator_detect_within(task->nav, robot, nullptr, range, &path.p);
    } else {
        for (int i = 0; i < d.npersons && rc == AFM_OK; ++i) {
            afm_path_free(&path.p);
            const double c[2] = {d.person_x[static_cast<size_t>(i)], d.person_y[static_cast<size_t>(i)]};
            rc = afm_navigator_detect_within(task->nav, robot, c, range, &path.p);
        }
    }
    if (rc == AFM_ENOTFOUND)
        return reply_for<PlanReply>(id, PlanReply::STATUS_NO_PATH, "no free path from the robot to the goal");
    if (rc == AFM_EINVAL || rc == AFM_ERANGE)
        return reply_for<PlanReply>(id, PlanReply::STATUS_START_BLOCKED, afm_error_detail());
    if (rc != AFM_OK)
        return reply_for<PlanReply>(id, PlanReply::STATUS_INTERNAL, afm_error_detail());
    PlanReply r = reply_for<PlanReply>(id, PlanReply::STATUS_OK, "replanned around the people detected");
    fill_path(r, path.p);
    r.strategy = task->strategy; // the task's path, replanned
    return r;
}

afm::search_reply_t Requests::search(const View *view, const afm::search_request_t &q) {
    const int64_t id = q.request_id;
    if (id == 0)
        return reply_for<SearchReply>(id, SearchReply::STATUS_BAD_REQUEST, "request_id must not be 0");
    if (q.frame != frame_)
        return reply_for<SearchReply>(id, SearchReply::STATUS_WRONG_FRAME,
                                      "frame '" + q.frame + "' is not the map frame '" + frame_ + "'");
    if (!finite(q.start_x) || !finite(q.start_y) || !std::isfinite(q.min_separation) ||
        !std::isfinite(q.min_relative) || !std::isfinite(q.w))
        return reply_for<SearchReply>(id, SearchReply::STATUS_BAD_REQUEST, "a number is not finite");
    if (q.max_viewpoints > 1000 || q.min_separation > 1000 || q.min_relative > 1 || q.w > 1e6f)
        return reply_for<SearchReply>(id, SearchReply::STATUS_BAD_REQUEST,
                                      "max_viewpoints <= 1000, min_separation <= 1000, min_relative <= 1, w <= 1e6");
    afm_search_params_t sp;
    if (afm_search_params_for_object(q.object.empty() ? "monitor" : q.object.c_str(), &sp) != AFM_OK)
        return reply_for<SearchReply>(id, SearchReply::STATUS_UNKNOWN_OBJECT, "no view model for '" + q.object + "'");
    if (!view)
        return reply_for<SearchReply>(id, SearchReply::STATUS_NO_MAP, "no map yet");
    const std::string aff = q.affordance.empty() ? "sitting-working" : q.affordance;
    const int a = view->find(aff);
    if (a < 0)
        return reply_for<SearchReply>(id, SearchReply::STATUS_UNKNOWN_AFFORDANCE, "the map has no affordance '" + aff + "'");
    const int ps = place(*view, q.start_x, q.start_y);
    if (ps == 1)
        return reply_for<SearchReply>(id, SearchReply::STATUS_START_OUTSIDE, "start is outside the map");
    if (ps == 2)
        return reply_for<SearchReply>(id, SearchReply::STATUS_START_BLOCKED, "start is in an (inflated) obstacle");
    const auto &sk = view->skeletons[static_cast<size_t>(a)];
    Grid like, heading;
    if (afm_search_likelihood(sk.data(), sk.size(), &view->obstacles.g, &sp, &like.g, &heading.g) != AFM_OK)
        return reply_for<SearchReply>(id, SearchReply::STATUS_INTERNAL, afm_error_detail());
    afm_viewpoint_params_t vp;
    afm_viewpoint_params_default(&vp);
    if (q.max_viewpoints > 0)
        vp.max_count = static_cast<size_t>(q.max_viewpoints);
    if (q.min_separation >= 0)
        vp.radius = q.min_separation;
    if (q.min_relative >= 0)
        vp.min_relative = q.min_relative;
    std::vector<afm_viewpoint_t> pts(vp.max_count);
    size_t n = 0;
    if (afm_search_viewpoints(&like.g, &heading.g, &vp, pts.data(), &n) != AFM_OK)
        return reply_for<SearchReply>(id, SearchReply::STATUS_INTERNAL, afm_error_detail());
    afm_planner_t *planner = afm_planner_create(&view->obstacles.g, nullptr);
    if (!planner)
        return reply_for<SearchReply>(id, SearchReply::STATUS_INTERNAL, afm_error_detail());
    const double start[2] = {q.start_x, q.start_y};
    std::vector<size_t> order(n + 1);
    size_t n_order = 0;
    double total = 0;
    const int rc = n ? afm_search_tour(planner, start, pts.data(), n, q.w >= 0 ? q.w : 0.0, nullptr, order.data(),
                                       &n_order, &total)
                     : AFM_OK;
    afm_planner_destroy(planner);
    if (rc != AFM_OK)
        return reply_for<SearchReply>(id, SearchReply::STATUS_INTERNAL, afm_error_detail());
    if (n_order == 0)
        return reply_for<SearchReply>(id, SearchReply::STATUS_NO_VIEWPOINT,
                                      n ? "no viewpoint can be reached from start" : "no viewpoint sees a likely object");
    SearchReply r = reply_for<SearchReply>(id, SearchReply::STATUS_OK, "");
    r.nviewpoints = static_cast<int32_t>(n);
    for (size_t i = 0; i < n; ++i) {
        r.x.push_back(static_cast<float>(pts[i].x));
        r.y.push_back(static_cast<float>(pts[i].y));
        r.heading.push_back(static_cast<float>(pts[i].theta));
        r.likelihood.push_back(static_cast<float>(pts[i].value));
    }
    r.ntour = static_cast<int32_t>(n_order);
    for (size_t i = 0; i < n_order; ++i)
        r.tour.push_back(static_cast<int32_t>(order[i]));
    r.tour_cost = static_cast<float>(total);
    r.message = std::to_string(n_order) + " of " + std::to_string(n) + " viewpoints on the tour";
    return r;
}

} // namespace afmd
