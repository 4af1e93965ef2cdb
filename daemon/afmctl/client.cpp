// afmctl's LCM client (client.h).
#include "client.h"

#include <unistd.h>

#include <stdexcept>

namespace afmctl {

Client::Client(const std::string &url, const std::string &prefix) : lcm_(url), prefix_(prefix) {
    if (!lcm_.good())
        throw std::runtime_error("LCM: cannot open '" + (url.empty() ? std::string("the default provider") : url) + "'");
    lcm_.subscribe(prefix + "STATUS", &Client::on_status, this);
    lcm_.subscribe(prefix + "GRID_.*", &Client::on_grid, this);
    lcm_.subscribe(prefix + "SKELETONS", &Client::on_skeletons, this);
    lcm_.subscribe(prefix + "PLAN_REPLY", &Client::on_plan, this);
    lcm_.subscribe(prefix + "SEARCH_REPLY", &Client::on_search, this);
}

int64_t new_request_id() {
    const int64_t us =
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    return (us << 8) ^ (static_cast<int64_t>(::getpid()) & 0xff);
}

} // namespace afmctl
