// afmd's answers to planning and search requests and to human detections,
// from a View (view.h). Each function returns exactly one reply for its
// request, whatever is wrong with it; none throws.
//
// Thread contract: a Requests object is used by one thread (afmd's request
// thread); Views are immutable and shared.
#ifndef AFMD_REQUESTS_H
#define AFMD_REQUESTS_H

#include "view.h"

#include "afm/plan.h"

#include <lcmtypes/afm/human_detection_t.hpp>
#include <lcmtypes/afm/plan_reply_t.hpp>
#include <lcmtypes/afm/plan_request_t.hpp>
#include <lcmtypes/afm/search_reply_t.hpp>
#include <lcmtypes/afm/search_request_t.hpp>

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <type_traits>

namespace afmd {

// A reply to request id with a status and message and nothing else (utime
// 0: the sender stamps it); a plan reply also as plan_reply_t.lcm has one
// that planned nothing: strategy -1, candidate lengths -1. Every reply
// that is not an answer (a refusal, a busy queue) starts here.
template <typename Reply> Reply reply_for(int64_t id, int32_t status, const std::string &msg) {
    Reply r{};
    r.request_id = id;
    r.status = status;
    r.message = msg;
    if constexpr (std::is_same_v<Reply, afm::plan_reply_t>) {
        r.strategy = -1;
        r.shortest_length = r.min_distraction_length = -1;
    }
    return r;
}

class Requests {
  public:
    // proxemic: the social cost is an oriented Gaussian round each skeleton
    // of the named affordances (afm_plan_proxemic_cost), which served better
    // than eq. 7.1's likelihood in afm-sim (docs/planning.md); otherwise
    // eq. 7.1 on their likelihood grids.
    // max_tasks: how many tasks are remembered for replanning (the most
    // recent ones; at least 1).
    Requests(std::string frame, bool proxemic, size_t max_tasks = kMaxTasks)
        : frame_(std::move(frame)), proxemic_(proxemic), max_tasks_(max_tasks > 0 ? max_tasks : 1) {}
    ~Requests();

    // view may be null (no map yet: STATUS_NO_MAP).
    afm::plan_reply_t plan(const View *view, const afm::plan_request_t &r);
    afm::search_reply_t search(const View *view, const afm::search_request_t &r);
    // Alg. 3, lines 10-12: replans the task plan_request_id (a plan
    // request answered earlier with STRATEGY_AUTO) around the people seen.
    afm::plan_reply_t humans(const View *view, const afm::human_detection_t &d);

    // Tasks remembered for replanning by default.
    static constexpr size_t kMaxTasks = 16;

  private:
    struct Task {
        int64_t id;
        double goal[2];
        double w;
        afm_navigator_t *nav;
        int8_t strategy; // of the path the task follows
    };
    std::string frame_;
    bool proxemic_;
    size_t max_tasks_;
    std::deque<Task> tasks_;
};

} // namespace afmd

#endif
