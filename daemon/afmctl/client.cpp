// afmctl's LCM client (client.h).
#include "client.h"
#include "lcm_url.h"

#include <unistd.h>

#include <stdexcept>

namespace afmctl {

// 8 MB of receive buffer, as afmd's: a burst of replies overflows the
// kernel's default.
Client::Client(const std::string &url, const std::string &prefix)
    : lcm_(afmd::url_with_buffer(url, 8 << 20)), prefix_(prefix) {
    if (!lcm_.good())
        throw std::runtime_error("LCM: cannot open '" + (url.empty() ? std::string("the default provider") : url) + "'");
    subs_ = std::make_unique<afmd::Subscriptions>(lcm_.getUnderlyingLCM());
    subs_->add<afm::status_t>(prefix + "STATUS", [this](const afm::status_t &m) { status = m; });
    subs_->add<afm::affordance_grid_t>(prefix + "GRID_.*",
                                       [this](const afm::affordance_grid_t &m) { grids[m.affordance] = m; });
    subs_->add<afm::skeleton_map_t>(prefix + "SKELETONS", [this](const afm::skeleton_map_t &m) { skeletons = m; });
    subs_->add<afm::obstacle_grid_t>(prefix + "OBSTACLES", [this](const afm::obstacle_grid_t &m) { obstacles = m; });
    // Replies come in bursts (afmctl burst): room for many.
    subs_->add<afm::plan_reply_t>(
        prefix + "PLAN_REPLY",
        [this](const afm::plan_reply_t &m) {
            plan_replies[m.request_id] = m;
            ++plan_reply_count[m.request_id];
            reply_time.emplace(m.request_id, std::chrono::steady_clock::now());
        },
        kReplyQueue);
    subs_->add<afm::search_reply_t>(
        prefix + "SEARCH_REPLY",
        [this](const afm::search_reply_t &m) {
            search_replies[m.request_id] = m;
            reply_time.emplace(m.request_id, std::chrono::steady_clock::now());
        },
        kReplyQueue);
}

int64_t new_request_id() {
    const int64_t us =
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    return (us << 8) ^ (static_cast<int64_t>(::getpid()) & 0xff);
}

} // namespace afmctl
