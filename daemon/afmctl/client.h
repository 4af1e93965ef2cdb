// afmctl's side of the bus: publish a request, wait for the reply with its
// id, collect the grids and skeleton map afmd publishes meanwhile.
#ifndef AFMCTL_CLIENT_H
#define AFMCTL_CLIENT_H

#include "lcm_subscribe.h"

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/afm.hpp>

#include <chrono>
#include <map>
#include <optional>
#include <string>

namespace afmctl {

class Client {
  public:
    // LCM's queue for the reply channels, in messages.
    static constexpr int kReplyQueue = 100000;

    // Opens LCM at url ("" = LCM's default) and subscribes to afmd's
    // outputs on channels with the given prefix. Throws std::runtime_error.
    Client(const std::string &url, const std::string &prefix);

    // Handles messages until pred() holds or timeout passes; returns pred().
    template <typename Pred> bool wait_until(Pred pred, double timeout_s) {
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
        while (!pred()) {
            const auto left = std::chrono::duration<double, std::milli>(end - std::chrono::steady_clock::now()).count();
            if (left <= 0)
                return false;
            lcm_.handleTimeout(static_cast<int>(std::min(left, 100.0)) + 1);
        }
        return true;
    }

    lcm::LCM &lcm() { return lcm_; }
    std::string channel(const char *name) const { return prefix_ + name; }

    std::optional<afm::status_t> status;
    std::map<std::string, afm::affordance_grid_t> grids; // by affordance
    std::optional<afm::skeleton_map_t> skeletons;
    std::optional<afm::obstacle_grid_t> obstacles;
    std::map<int64_t, afm::plan_reply_t> plan_replies;
    std::map<int64_t, int> plan_reply_count; // replies seen per request id
    // When the first reply to each request id (plan or search) arrived.
    std::map<int64_t, std::chrono::steady_clock::time_point> reply_time;
    std::map<int64_t, afm::search_reply_t> search_replies;

  private:
    lcm::LCM lcm_;
    std::string prefix_;
    std::unique_ptr<afmd::Subscriptions> subs_;
};

// A request id no other afmctl is likely to use at the same moment.
int64_t new_request_id();

} // namespace afmctl

#endif
