// afmctl load: a steady mix of requests for a soak test (scripts/soak.sh).
#include "client.h"
#include "commands.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace afmctl {

namespace {

using Clock = std::chrono::steady_clock;

struct Sent {
    int64_t id;
    char kind; // 'p' plan, 's' search, 'h' human detection (answered as a plan)
    Clock::time_point at;
};

double percentile(std::vector<double> v, double q) {
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
    return v[k];
}

} // namespace

// For o.seconds, o.rate requests a second: of every 20, 12 plans from
// --start to --goal (shortest, GPMD and Alg. 3 in turn), 5 object searches
// from --start, 3 human detections naming the last plan (a replan). Then
// waits up to --timeout for the last replies. Prints what was sent, what
// was answered and how (OK, BUSY, other), what was lost, and the reply
// latency's percentiles; exit 0 when nothing was lost.
int load(const Options &o) {
    if (!o.have_start || !o.have_goal) {
        std::fprintf(stderr, "afmctl: load needs --start X,Y and --goal X,Y\n");
        return 2;
    }
    Client c(o.url, o.prefix);
    const int64_t base = new_request_id();
    std::vector<Sent> sent;
    int64_t last_plan = 0;
    const auto t0 = Clock::now();
    const auto period = std::chrono::duration<double>(1.0 / o.rate);
    auto next = t0;
    for (int64_t i = 0;;) {
        const auto now = Clock::now();
        if (std::chrono::duration<double>(now - t0).count() >= o.seconds)
            break;
        if (now < next) {
            c.wait_until([&] { return Clock::now() >= next; }, std::chrono::duration<double>(next - now).count());
            continue;
        }
        next += std::chrono::duration_cast<Clock::duration>(period);
        const int64_t id = base + i;
        const int slot = static_cast<int>(i++ % 20);
        if (slot < 12) {
            afm::plan_request_t r{};
            r.request_id = id;
            r.frame = o.frame;
            r.start_x = o.start[0];
            r.start_y = o.start[1];
            r.goal_x = o.goal[0];
            r.goal_y = o.goal[1];
            const int8_t strategies[] = {afm::plan_request_t::STRATEGY_SHORTEST,
                                         afm::plan_request_t::STRATEGY_MIN_DISTRACTION,
                                         afm::plan_request_t::STRATEGY_AUTO};
            r.strategy = strategies[slot % 3];
            r.naffordances = 0;
            r.combine = afm::plan_request_t::COMBINE_MAX;
            r.w = -1;
            r.path_threshold = -1;
            r.robot_radius = -1;
            c.lcm().publish(c.channel("PLAN_REQUEST"), &r);
            sent.push_back({id, 'p', Clock::now()});
            last_plan = id;
        } else if (slot < 17) {
            afm::search_request_t r{};
            r.request_id = id;
            r.frame = o.frame;
            r.max_viewpoints = -1;
            r.min_separation = -1;
            r.min_relative = -1;
            r.w = -1;
            r.start_x = o.start[0];
            r.start_y = o.start[1];
            c.lcm().publish(c.channel("SEARCH_REQUEST"), &r);
            sent.push_back({id, 's', Clock::now()});
        } else {
            afm::human_detection_t d{};
            d.request_id = id;
            d.plan_request_id = last_plan;
            d.frame = o.frame;
            d.robot_x = o.start[0];
            d.robot_y = o.start[1];
            d.sensor_range = 4;
            d.center = afm::human_detection_t::CENTER_PERSONS;
            d.npersons = 1;
            d.person_x = {static_cast<float>(0.5 * (o.start[0] + o.goal[0]))};
            d.person_y = {static_cast<float>(0.5 * (o.start[1] + o.goal[1]))};
            d.person_heading = {0};
            d.confidence = {0.9f};
            c.lcm().publish(c.channel("HUMANS"), &d);
            sent.push_back({id, 'h', Clock::now()});
        }
    }
    const auto all_answered = [&] {
        return std::all_of(sent.begin(), sent.end(), [&](const Sent &s) { return c.reply_time.count(s.id) > 0; });
    };
    c.wait_until(all_answered, o.timeout);
    int n[3] = {0, 0, 0}, ok = 0, busy = 0, other = 0, lost = 0;
    std::vector<double> ms;
    for (const Sent &s : sent) {
        n[s.kind == 'p' ? 0 : s.kind == 's' ? 1 : 2]++;
        const auto t = c.reply_time.find(s.id);
        if (t == c.reply_time.end()) {
            ++lost;
            continue;
        }
        ms.push_back(std::chrono::duration<double, std::milli>(t->second - s.at).count());
        const int st = s.kind == 's' ? c.search_replies[s.id].status : c.plan_replies[s.id].status;
        if (st == 0)
            ++ok;
        else if ((s.kind == 's' && st == afm::search_reply_t::STATUS_BUSY) ||
                 (s.kind != 's' && st == afm::plan_reply_t::STATUS_BUSY))
            ++busy;
        else
            ++other;
    }
    std::printf("load: %zu requests in %.0f s (%d plans, %d searches, %d human detections); %zu answered (%d ok, %d "
                "busy, %d other), %d lost\n",
                sent.size(), o.seconds, n[0], n[1], n[2], sent.size() - static_cast<size_t>(lost), ok, busy, other,
                lost);
    std::printf("latency ms: p50 %.1f  p90 %.1f  p99 %.1f  max %.1f\n", percentile(ms, 0.5), percentile(ms, 0.9),
                percentile(ms, 0.99), ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()));
    return lost == 0 ? 0 : 1;
}

} // namespace afmctl
