// Bare LCM round trips (bench/lcm/lcm_echo.h): the floor under every
// request/reply with afmd. A ping of the request's size goes out, an echo
// answers with a message of the reply's size, and the time until the
// answer is back is one iteration.
//
//   lcm_rt/echo_memq/<request>/<reply>   memq://, one lcm_t answering itself
//                                        (publish, queue, dispatch twice)
//   lcm_rt/echo_udpm/<request>/<reply>   udpm:// on loopback, the echo in a
//                                        thread with its own lcm_t (two
//                                        sockets, the kernel's multicast
//                                        loop, LCM's receive threads)
//
// Sizes, bytes: 128/128 (a plan request and a short reply), 128/4096 (a
// plan reply with ~500 path points), 65536/65536 (a grid of 180 × 180
// cells, fragmented by udpm), 602000/602000 (a 50 k-point scan_t).
//
// The planning round trip against afmd ("lcm_rt/afmd_plan/...", with
// daemon/) is to be paired with the echo case of the same sizes
// (afm_bench::peer), so that the ratio shows what afmd adds to the
// transport.
//
// udpm:// never touches the host's network: before main, while the
// process has one thread, it moves into a private network namespace
// (bench/lcm/netns.h: only a loopback, multicast routed to it). Where
// namespaces are not permitted the udpm cases are skipped with the reason.
#include "bench_util.h"

#include "lcm_echo.h"
#include "netns.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>

namespace {

// Entered from a static initialiser: see the file comment.
std::string g_netns_error = [] {
    std::string why;
    return afm_lcm::netns_enter(&why) ? std::string() : why;
}();

constexpr int kTimeoutMs = 2000;

void run(benchmark::State &state, afm_lcm::Pinger &p, size_t request) {
    if (!p.wait_for_echo(request, 5000)) {
        state.SkipWithError("the echo never answered");
        return;
    }
    int64_t lost = 0;
    for (auto _ : state) {
        if (p.round_trip(request, kTimeoutMs) < 0)
            ++lost;
    }
    if (lost > 0) {
        const std::string e = std::to_string(lost) + " round trips timed out (" + std::to_string(kTimeoutMs) + " ms)";
        state.SkipWithError(e.c_str());
    }
}

void BM_echo_memq(benchmark::State &state) {
    const size_t request = size_t(state.range(0)), reply = size_t(state.range(1));
    std::string error;
    auto p = afm_lcm::Pinger::create("memq://", afm_lcm::kPingChannel, afm_lcm::kPongChannel, true, reply, &error);
    if (!p) {
        state.SkipWithError(error.c_str());
        return;
    }
    run(state, *p, request);
}

void BM_echo_udpm(benchmark::State &state) {
    if (!g_netns_error.empty()) {
        const std::string e = "no private network namespace (" + g_netns_error + "): udpm:// not measured";
        state.SkipWithError(e.c_str());
        return;
    }
    const size_t request = size_t(state.range(0)), reply = size_t(state.range(1));
    // ttl=0: the datagrams could not leave the host even outside the
    // namespace.
    const std::string url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";
    std::string error;
    auto echo = afm_lcm::Echo::start(url, afm_lcm::kPingChannel, afm_lcm::kPongChannel, reply, &error);
    auto p = echo ? afm_lcm::Pinger::create(url, afm_lcm::kPingChannel, afm_lcm::kPongChannel, false, 0, &error)
                  : nullptr;
    if (!p) {
        state.SkipWithError(error.c_str());
        return;
    }
    run(state, *p, request);
}

void sizes(benchmark::internal::Benchmark *b) {
    b->Args({128, 128})->Args({128, 4096})->Args({65536, 65536})->Args({602000, 602000});
    b->UseRealTime()->Unit(benchmark::kMicrosecond);
}

} // namespace

BENCHMARK(BM_echo_memq)->Name("lcm_rt/echo_memq")->Apply(sizes);
BENCHMARK(BM_echo_udpm)->Name("lcm_rt/echo_udpm")->Apply(sizes);
