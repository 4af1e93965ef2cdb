// afmctl status, wait, plan and search: requests to a running afmd.
#include "client.h"
#include "commands.h"
#include "picture.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace afmctl {

namespace {

const char *state_name(int s) {
    switch (s) {
    case afm::status_t::STATE_STARTING: return "starting";
    case afm::status_t::STATE_NO_MAP: return "no-map";
    case afm::status_t::STATE_READY: return "ready";
    case afm::status_t::STATE_STOPPING: return "stopping";
    default: return "unknown";
    }
}

void print_status(const afm::status_t &s) {
    std::printf("state %s, up %.1f s, model %s, frame %s\n", state_name(s.state), s.uptime_s, s.model.c_str(),
                s.frame.c_str());
    std::printf("scans: %lld received, %lld integrated, %lld dropped, %lld rejected (%lld bad points); queue %d/%d\n",
                static_cast<long long>(s.scans_received), static_cast<long long>(s.scans_processed),
                static_cast<long long>(s.scans_dropped), static_cast<long long>(s.scans_rejected),
                static_cast<long long>(s.points_rejected), s.scan_queue_depth, s.scan_queue_capacity);
    std::printf("map: %lld updates; scan to grid %.1f ms mean, %.1f ms max\n", static_cast<long long>(s.map_updates),
                s.scan_to_grid_ms_mean, s.scan_to_grid_ms_max);
    std::printf("requests: %lld received, %lld ok, %lld errors; plan %.1f ms mean; search %.1f ms mean; "
                "%lld messages rejected\n",
                static_cast<long long>(s.requests_received), static_cast<long long>(s.replies_ok),
                static_cast<long long>(s.replies_error), s.plan_ms_mean, s.search_ms_mean,
                static_cast<long long>(s.messages_rejected));
    if (!s.last_error.empty())
        std::printf("last error: %s\n", s.last_error.c_str());
}

// The grid to draw an answer over: the first named affordance's, else
// sitting-working's, else any.
const afm::affordance_grid_t *grid_for(Client &c, const std::vector<std::string> &names, double timeout) {
    const std::string want = !names.empty() ? names.front() : "sitting-working";
    c.wait_until([&] { return c.grids.count(want) > 0; }, timeout);
    if (c.grids.count(want))
        return &c.grids[want];
    return c.grids.empty() ? nullptr : &c.grids.begin()->second;
}

// The obstacles of grid g's update (the walls of the picture), or NULL when
// none arrive soon after it: afmd publishes them right after the grids.
const afm::obstacle_grid_t *obstacles_for(Client &c, const afm::affordance_grid_t &g, double timeout) {
    const auto same = [&] { return c.obstacles && c.obstacles->utime == g.utime; };
    c.wait_until(same, std::min(timeout, 2.0));
    return same() ? &*c.obstacles : nullptr;
}

} // namespace

int status(const Options &o) {
    Client c(o.url, o.prefix);
    if (!c.wait_until([&] { return c.status.has_value(); }, o.timeout)) {
        std::fprintf(stderr, "afmctl: no status from afmd on %sSTATUS within %.0f s\n", o.prefix.c_str(), o.timeout);
        return 1;
    }
    print_status(*c.status);
    return 0;
}

int wait(const Options &o) {
    Client c(o.url, o.prefix);
    const bool ok = c.wait_until(
        [&] {
            return c.status && c.status->scans_processed + c.status->scans_rejected + c.status->scans_dropped >= o.scans &&
                   c.status->scan_queue_depth == 0 && c.status->state == afm::status_t::STATE_READY;
        },
        o.timeout);
    if (!ok) {
        std::fprintf(stderr, "afmctl: afmd did not integrate %lld scans within %.0f s\n",
                     static_cast<long long>(o.scans), o.timeout);
        if (c.status)
            print_status(*c.status);
        return 1;
    }
    if (!o.quiet)
        print_status(*c.status);
    return 0;
}

int plan(const Options &o) {
    if (!o.have_start || !o.have_goal) {
        std::fprintf(stderr, "afmctl: plan needs --start X,Y and --goal X,Y\n");
        return 2;
    }
    Client c(o.url, o.prefix);
    afm::plan_request_t r{};
    r.request_id = new_request_id();
    r.frame = o.frame;
    r.start_x = o.start[0];
    r.start_y = o.start[1];
    r.goal_x = o.goal[0];
    r.goal_y = o.goal[1];
    r.strategy = o.strategy == "shortest" ? afm::plan_request_t::STRATEGY_SHORTEST
                 : o.strategy == "gpmd"   ? afm::plan_request_t::STRATEGY_MIN_DISTRACTION
                                          : afm::plan_request_t::STRATEGY_AUTO;
    r.naffordances = static_cast<int16_t>(o.affordances.size());
    r.affordances = o.affordances;
    r.combine = afm::plan_request_t::COMBINE_MAX;
    r.w = static_cast<float>(o.w);
    r.path_threshold = -1;
    r.robot_radius = -1;
    c.lcm().publish(c.channel("PLAN_REQUEST"), &r);
    if (!c.wait_until([&] { return c.plan_replies.count(r.request_id) > 0; }, o.timeout)) {
        std::fprintf(stderr, "afmctl: no reply to plan request %lld within %.0f s\n",
                     static_cast<long long>(r.request_id), o.timeout);
        return 1;
    }
    const afm::plan_reply_t &a = c.plan_replies[r.request_id];
    std::printf("plan %lld: status %d (%s)\n", static_cast<long long>(a.request_id), a.status, a.message.c_str());
    if (a.status != afm::plan_reply_t::STATUS_OK)
        return 1;
    std::printf("  %d points, length %.2f m, social cost %.2f, cost %.2f; shortest %.2f m, GPMD %.2f m; "
                "%.1f ms planning, %.1f ms queued\n",
                a.npoints, a.length, a.social_cost, a.cost, a.shortest_length, a.min_distraction_length, a.planning_ms,
                a.queue_ms);
    if (!o.png.empty()) {
        const afm::affordance_grid_t *g = grid_for(c, o.affordances, o.timeout);
        if (!g) {
            std::fprintf(stderr, "afmctl: no grid arrived to draw the path over\n");
            return 1;
        }
        if (!draw_plan(*g, obstacles_for(c, *g, o.timeout), a, o.start, o.goal, o.png))
            return 1;
        std::printf("  drew %s\n", o.png.c_str());
    }
    return 0;
}

// count plan requests published back to back; every one must get exactly
// one reply (OK, BUSY or an error), whatever the daemon's queues hold.
int burst(const Options &o) {
    if (!o.have_start || !o.have_goal) {
        std::fprintf(stderr, "afmctl: burst needs --start X,Y and --goal X,Y\n");
        return 2;
    }
    Client c(o.url, o.prefix);
    const int64_t base = new_request_id();
    afm::plan_request_t r{};
    r.frame = o.frame;
    r.start_x = o.start[0];
    r.start_y = o.start[1];
    r.goal_x = o.goal[0];
    r.goal_y = o.goal[1];
    r.strategy = afm::plan_request_t::STRATEGY_SHORTEST;
    r.naffordances = 0;
    r.combine = afm::plan_request_t::COMBINE_MAX;
    r.w = -1;
    r.path_threshold = -1;
    r.robot_radius = -1;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < o.count; ++i) {
        r.request_id = base + i;
        c.lcm().publish(c.channel("PLAN_REQUEST"), &r);
    }
    auto answered = [&] {
        int n = 0;
        for (int i = 0; i < o.count; ++i)
            n += c.plan_reply_count.count(base + i) > 0;
        return n;
    };
    c.wait_until([&] { return answered() == o.count; }, o.timeout);
    // Late duplicates would arrive right after: listen a little longer.
    c.wait_until([] { return false; }, 0.3);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    int ok = 0, busy = 0, other = 0, missing = 0, duplicated = 0;
    for (int i = 0; i < o.count; ++i) {
        const auto n = c.plan_reply_count.find(base + i);
        if (n == c.plan_reply_count.end()) {
            ++missing;
            continue;
        }
        duplicated += n->second > 1;
        const int st = c.plan_replies[base + i].status;
        (st == afm::plan_reply_t::STATUS_OK ? ok : st == afm::plan_reply_t::STATUS_BUSY ? busy : other)++;
    }
    std::printf("burst: %d plan requests, %d answered in %.2f s (%d ok, %d busy, %d other), %d missing, "
                "%d answered more than once\n",
                o.count, o.count - missing, seconds, ok, busy, other, missing, duplicated);
    return missing == 0 && duplicated == 0 ? 0 : 1;
}

int search(const Options &o) {
    Client c(o.url, o.prefix);
    afm::search_request_t r{};
    r.request_id = new_request_id();
    r.frame = o.frame;
    r.affordance = o.affordances.empty() ? "" : o.affordances.front();
    r.object = "";
    r.max_viewpoints = o.max_viewpoints;
    r.min_separation = -1;
    r.min_relative = -1;
    r.w = static_cast<float>(o.w);
    r.start_x = o.start[0];
    r.start_y = o.start[1];
    c.lcm().publish(c.channel("SEARCH_REQUEST"), &r);
    if (!c.wait_until([&] { return c.search_replies.count(r.request_id) > 0; }, o.timeout)) {
        std::fprintf(stderr, "afmctl: no reply to search request %lld within %.0f s\n",
                     static_cast<long long>(r.request_id), o.timeout);
        return 1;
    }
    const afm::search_reply_t &a = c.search_replies[r.request_id];
    std::printf("search %lld: status %d (%s)\n", static_cast<long long>(a.request_id), a.status, a.message.c_str());
    if (a.status != afm::search_reply_t::STATUS_OK)
        return 1;
    for (int i = 0; i < a.ntour; ++i) {
        const size_t k = static_cast<size_t>(a.tour[static_cast<size_t>(i)]);
        std::printf("  %d. (%.2f, %.2f) facing %.2f rad, likelihood %.3g\n", i + 1, a.x[k], a.y[k], a.heading[k],
                    a.likelihood[k]);
    }
    std::printf("  tour %.2f m; %.1f ms planning\n", a.tour_cost, a.planning_ms);
    if (!o.png.empty()) {
        const afm::affordance_grid_t *g = grid_for(c, o.affordances, o.timeout);
        if (!g) {
            std::fprintf(stderr, "afmctl: no grid arrived to draw the viewpoints over\n");
            return 1;
        }
        if (!draw_search(*g, obstacles_for(c, *g, o.timeout), a, o.start, o.png))
            return 1;
        std::printf("  drew %s\n", o.png.c_str());
    }
    return 0;
}

} // namespace afmctl
