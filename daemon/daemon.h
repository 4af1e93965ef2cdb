// afmd: the LCM side of the daemon. One thread (the caller of run()) owns
// the lcm_t and calls handle_timeout; it checks each buffer (afm_lcm_check),
// decodes it and hands it on: scans to the worker through a bounded queue
// that drops the oldest, requests to the request thread through a bounded
// queue that answers STATUS_BUSY when full. The worker integrates scans
// into the World, publishes grids and skeleton maps, takes snapshots; the
// request thread answers from the latest View. Status goes out at 1 Hz.
//
// Thread contract: construct, run() and destroy from one thread; stop() is
// async-signal-safe and may be called from anywhere.
#ifndef AFMD_DAEMON_H
#define AFMD_DAEMON_H

#include "config.h"
#include "queue.h"
#include "requests.h"
#include "view.h"
#include "world.h"

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/afm/scan_t.hpp>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>

namespace afmd {

class DdsPublisher;

// A running mean and maximum, thread-safe.
class Latency {
  public:
    void add(double ms) {
        std::lock_guard<std::mutex> l(mu_);
        sum_ += ms;
        n_ += 1;
        max_ = std::max(max_, ms);
    }
    void get(float &mean, float &max) const {
        std::lock_guard<std::mutex> l(mu_);
        mean = n_ ? static_cast<float>(sum_ / n_) : 0.0f;
        max = static_cast<float>(max_);
    }

  private:
    mutable std::mutex mu_;
    double sum_ = 0, max_ = 0;
    int64_t n_ = 0;
};

// The World's parameters for a configuration: what afmd runs with.
WorldParams world_params(const Config &c);

class Daemon {
  public:
    // Loads the model, restores the last snapshot, opens LCM. Throws
    // std::runtime_error naming what failed.
    explicit Daemon(const Config &c);
    ~Daemon();

    // Runs until stop(); then drains, snapshots and returns. Returns 0.
    int run();
    // Asks run() to return. Async-signal-safe.
    static void stop();

    // For tests over memq:// (one lcm_t carries everything): the daemon's
    // bus, to publish into and subscribe on before run() starts.
    lcm::LCM &bus() { return *lcm_; }
    // Scans integrated so far (the status message's scans_processed), each
    // counted once its grids, if it changed the map, were published: for
    // tests and benchmarks that run the daemon in their own process.
    int64_t scans_processed() const { return scans_processed_; }

  private:
    using Clock = std::chrono::steady_clock;
    struct ScanJob {
        afm::scan_t msg;
        Clock::time_point received;
    };
    using Request = std::variant<afm::plan_request_t, afm::search_request_t, afm::human_detection_t>;
    struct RequestJob {
        Request req;
        Clock::time_point received;
    };

    static void on_raw(const lcm_recv_buf_t *rbuf, const char *channel, void *user);
    void on_message(const lcm_recv_buf_t *rbuf, const std::string &channel);
    template <typename T> bool decode(const lcm_recv_buf_t *rbuf, const char *type, T &out);
    void refuse_busy(const Request &r);
    // The one way a reply leaves afmd: stamped with the time, and, for an
    // answer (timing given), its queue and planning times (since t0, when
    // its work began) recorded in latency and the reply counted by its
    // status; then published on the channel of name (PLAN_REPLY, ...).
    struct ReplyTiming {
        float queue_ms;
        std::chrono::steady_clock::time_point t0;
        Latency &latency;
    };
    template <typename Reply> void publish_reply(const char *name, Reply r, const ReplyTiming *timing = nullptr);
    void worker_loop();
    void request_loop();
    void integrate(ScanJob &job);
    // Counts and logs a scan whose floor disagrees with the map's (floor_check.h).
    void check_scan_floor(const Scan &scan);
    void publish_map(int64_t utime);
    void publish_status(int8_t state);
    // Restores the snapshot at path if there is one; one it cannot read is
    // moved aside (path.refused.SECONDS), counted as an error and logged.
    void restore(const std::string &path);
    void snapshot(const char *why);
    void write_map();
    void note_error(const std::string &what);
    int64_t now_utime() const;
    std::string channel(const char *name) const { return cfg_.channel_prefix + name; }

    Config cfg_;
    struct ModelDeleter {
        void operator()(afm_model_t *m) const { afm_model_destroy(m); }
    };
    std::unique_ptr<afm_model_t, ModelDeleter> model_;
    std::unique_ptr<World> world_;
    std::unique_ptr<lcm::LCM> lcm_;
    std::unique_ptr<DdsPublisher> dds_;
    BoundedQueue<ScanJob> scans_;
    BoundedQueue<RequestJob> requests_;
    Requests answers_;

    std::mutex view_mu_;
    std::shared_ptr<const View> view_;

    std::thread worker_, requester_;
    Clock::time_point started_;
    static std::atomic<bool> stop_;

    // Counters reported by status_t.
    std::atomic<int64_t> scans_received_{0}, scans_processed_{0}, scans_dropped_{0}, scans_rejected_{0},
        points_rejected_{0}, requests_received_{0}, replies_ok_{0}, replies_error_{0}, detections_received_{0},
        messages_rejected_{0}, map_updates_{0}, map_utime_{0}, errors_{0};
    // Scans whose floor disagreed with level or with the map's (floor_check.h):
    // each is also an error (status_t.errors, last_error); this says how many.
    std::atomic<int64_t> scans_floor_off_{0};
    Latency scan_to_grid_, plan_ms_, search_ms_;
    std::mutex error_mu_;
    std::string last_error_;
    int64_t last_error_utime_ = 0;
    std::atomic<bool> dirty_{false}; // map changed since the last snapshot
    bool replay_ = false;            // file:// provider: back-pressure, stop at the log's end
};

} // namespace afmd

#endif
