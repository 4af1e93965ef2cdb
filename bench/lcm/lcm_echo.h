// Bare LCM round trips: an echo that answers every message on one channel
// with a message on another, and a client that times a message's trip out
// and back. This is the floor any request/reply over LCM stands on: the
// planning round trip against afmd (bench/bench_lcm.cpp) is compared with an
// echo of the same sizes on the same provider.
//
// A ping is `request_bytes` bytes (>= 8) whose first 8 bytes hold a
// sequence number (little-endian); the echo answers with `reply_bytes`
// bytes (0: the request's size) that start with the same sequence number.
// Payloads are raw bytes, not an LCM type: no encoding is timed.
//
// Providers. udpm:// crosses processes; run it inside a private network
// namespace (tests/cli/netns.sh, or bench/lcm/netns.h) so that the host's
// network is never used. memq:// delivers only within one lcm_t, so for it
// the client answers its own pings (Pinger::create with inline_echo): the
// round trip is then publish, queue and dispatch twice, in one thread.
//
// Thread contract: an Echo owns its lcm_t and one thread that handles it;
// its public functions may be called from any thread. A Pinger is used by
// one thread at a time.
#ifndef AFM_BENCH_LCM_ECHO_H
#define AFM_BENCH_LCM_ECHO_H

#include <lcm/lcm.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace afm_lcm {

// Default channels of the echo.
constexpr const char *kPingChannel = "AFM_ECHO_PING";
constexpr const char *kPongChannel = "AFM_ECHO_PONG";

// Wall-clock seconds from a monotonic clock.
double now_seconds();

// Answers every message received on channel `in` with one on `out`, from
// its own thread and lcm_t.
class Echo {
  public:
    // Creates an lcm_t on url, subscribes to `in` and starts the thread.
    // reply_bytes 0 echoes each message unchanged; otherwise each reply has
    // reply_bytes bytes (>= 8) starting with the request's first 8 bytes.
    // Returns nullptr and sets *error (if not NULL) when LCM cannot be set
    // up.
    static std::unique_ptr<Echo> start(const std::string &url, const std::string &in, const std::string &out,
                                       size_t reply_bytes, std::string *error);

    // Stops the thread (within 50 ms) and destroys the lcm_t.
    ~Echo();

    Echo(const Echo &) = delete;
    Echo &operator=(const Echo &) = delete;

    // Messages answered so far, and publishes that failed.
    uint64_t echoed() const { return echoed_.load(); }
    uint64_t failed() const { return failed_.load(); }

  private:
    Echo() = default;
    static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user);
    void run();

    lcm_t *lcm_ = nullptr;
    lcm_subscription_t *sub_ = nullptr;
    std::string out_;
    size_t reply_bytes_ = 0;
    std::vector<uint8_t> reply_;
    std::atomic<bool> stop_{false};
    std::atomic<uint64_t> echoed_{0}, failed_{0};
    std::thread thread_;
};

// Times round trips: publishes pings on `out` and waits for their answers
// on `in`.
class Pinger {
  public:
    // Creates an lcm_t on url and subscribes to `in`. With inline_echo, the
    // same lcm_t also answers pings on `out` with replies on `in` (replies
    // of reply_bytes, 0: same size), for memq://. Returns nullptr and sets
    // *error (if not NULL) on failure.
    static std::unique_ptr<Pinger> create(const std::string &url, const std::string &out, const std::string &in,
                                          bool inline_echo, size_t reply_bytes, std::string *error);
    ~Pinger();

    Pinger(const Pinger &) = delete;
    Pinger &operator=(const Pinger &) = delete;

    // Publishes one ping of request_bytes bytes (>= 8) and handles messages
    // until its answer arrives (answers to earlier, timed-out pings are
    // ignored). Returns the round trip in seconds, or -1 when no answer came
    // within timeout_ms or publishing failed.
    double round_trip(size_t request_bytes, int timeout_ms);

    // Pings (request_bytes, 100 ms timeout each) until one is answered or
    // wait_ms passed: a freshly started echo, in another process especially,
    // may not be listening yet. Returns true once answered.
    bool wait_for_echo(size_t request_bytes, int wait_ms);

    // Bytes of the last answer received.
    size_t last_reply_bytes() const { return last_reply_bytes_; }

    // The lcm_t, for callers that want to publish or subscribe more.
    lcm_t *lcm() const { return lcm_; }

  private:
    Pinger() = default;
    static void on_reply(const lcm_recv_buf_t *rbuf, const char *channel, void *user);
    static void on_ping(const lcm_recv_buf_t *rbuf, const char *channel, void *user);

    lcm_t *lcm_ = nullptr;
    lcm_subscription_t *reply_sub_ = nullptr, *echo_sub_ = nullptr;
    std::string out_, in_;
    size_t reply_bytes_ = 0;
    std::vector<uint8_t> ping_, echo_reply_;
    uint64_t seq_ = 0;
    bool answered_ = false;
    size_t last_reply_bytes_ = 0;
};

} // namespace afm_lcm

#endif
