// afm-lcm-echo: LCM round trips between two processes, to prove that a
// transport works (tests/cli/test_lcm_netns.sh runs it over udpm:// inside a
// private network namespace) and to time it by hand. The echo and the
// client are bench/lcm/lcm_echo.h.
#include "lcm_echo.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;

void on_signal(int) { g_stop = 1; }

void usage(FILE *f) {
    std::fprintf(f,
                 "usage: afm-lcm-echo [options] serve\n"
                 "       afm-lcm-echo [options] ping\n"
                 "       afm-lcm-echo [options] self\n"
                 "\n"
                 "serve  answer every message on the ping channel on the pong channel, until\n"
                 "       --count messages were answered or SIGINT/SIGTERM\n"
                 "ping   send --count pings, wait for each answer; print the round trips\n"
                 "self   ping an echo thread of this process (memq:// answers in the pinger)\n"
                 "\n"
                 "options:\n"
                 "  --url URL          LCM provider; default\n"
                 "                     udpm://239.255.76.67:7667?ttl=0&recv_buf_size=2097152\n"
                 "                     (run udpm:// inside tests/cli/netns.sh)\n"
                 "  --bytes N          ping size, bytes >= 8 (default 64)\n"
                 "  --reply-bytes N    serve/self: answer size, bytes >= 8 (default: the ping's)\n"
                 "  --count N          ping/self: pings to time (default 100); serve: stop after\n"
                 "                     N answers, probes included (default: until a signal)\n"
                 "  --timeout-ms N     per ping (default 1000)\n"
                 "  --wait-ms N        ping/self: first wait up to N ms for the echo to answer\n"
                 "                     (a probe; not counted). Default 5000\n"
                 "  --ping-channel C   (default %s)\n"
                 "  --pong-channel C   (default %s)\n"
                 "  -h, --help         this text\n"
                 "\n"
                 "ping and self print one line, \"N of M answered, ... min/median/max us\", and\n"
                 "exit 1 when an answer did not come.\n",
                 afm_lcm::kPingChannel, afm_lcm::kPongChannel);
}

bool parse_size(const char *s, long min, long *out) {
    char *end = nullptr;
    errno = 0;
    long v = std::strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < min)
        return false;
    *out = v;
    return true;
}

int ping(afm_lcm::Pinger &p, long bytes, long count, long timeout_ms) {
    std::vector<double> rt;
    long answered = 0;
    for (long i = 0; i < count && !g_stop; ++i) {
        double t = p.round_trip(size_t(bytes), int(timeout_ms));
        if (t >= 0) {
            rt.push_back(t * 1e6);
            ++answered;
        }
    }
    std::sort(rt.begin(), rt.end());
    if (rt.empty()) {
        std::printf("0 of %ld answered, %ld bytes\n", count, bytes);
    } else {
        std::printf("%ld of %ld answered, %ld bytes out, %zu bytes back, round trip min %.1f median %.1f max %.1f us\n",
                    answered, count, bytes, p.last_reply_bytes(), rt.front(), rt[rt.size() / 2], rt.back());
    }
    return answered == count ? 0 : 1;
}

} // namespace

int main(int argc, char **argv) {
    std::string url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=2097152";
    std::string ping_ch = afm_lcm::kPingChannel, pong_ch = afm_lcm::kPongChannel;
    long bytes = 64, reply_bytes = 0, count = 100, timeout_ms = 1000, wait_ms = 5000;
    bool count_set = false;
    std::string mode;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](const char *name) -> const char * {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "afm-lcm-echo: %s needs a value\n", name);
                std::exit(2);
            }
            return argv[++i];
        };
        auto number = [&](const char *name, long min, long *out) {
            const char *v = value(name);
            if (!parse_size(v, min, out)) {
                std::fprintf(stderr, "afm-lcm-echo: %s: not an integer >= %ld: %s\n", name, min, v);
                std::exit(2);
            }
        };
        if (a == "-h" || a == "--help") {
            usage(stdout);
            return 0;
        } else if (a == "--url") {
            url = value("--url");
        } else if (a == "--bytes") {
            number("--bytes", 8, &bytes);
        } else if (a == "--reply-bytes") {
            number("--reply-bytes", 8, &reply_bytes);
        } else if (a == "--count") {
            number("--count", 0, &count);
            count_set = true;
        } else if (a == "--timeout-ms") {
            number("--timeout-ms", 1, &timeout_ms);
        } else if (a == "--wait-ms") {
            number("--wait-ms", 0, &wait_ms);
        } else if (a == "--ping-channel") {
            ping_ch = value("--ping-channel");
        } else if (a == "--pong-channel") {
            pong_ch = value("--pong-channel");
        } else if (mode.empty() && (a == "serve" || a == "ping" || a == "self")) {
            mode = a;
        } else {
            std::fprintf(stderr, "afm-lcm-echo: unexpected argument: %s\n", a.c_str());
            usage(stderr);
            return 2;
        }
    }
    if (mode.empty()) {
        usage(stderr);
        return 2;
    }

    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    std::string error;
    if (mode == "serve") {
        const long limit = count_set ? count : 0;
        auto echo = afm_lcm::Echo::start(url, ping_ch, pong_ch, size_t(reply_bytes), &error);
        if (!echo) {
            std::fprintf(stderr, "afm-lcm-echo: %s\n", error.c_str());
            return 1;
        }
        // Ready: a test waits for this line before it pings.
        std::printf("serving %s -> %s on %s\n", ping_ch.c_str(), pong_ch.c_str(), url.c_str());
        std::fflush(stdout);
        while (!g_stop && (limit == 0 || echo->echoed() < uint64_t(limit)))
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        std::printf("answered %llu\n", static_cast<unsigned long long>(echo->echoed()));
        return echo->failed() == 0 ? 0 : 1;
    }

    const bool memq = url.compare(0, 7, "memq://") == 0;
    std::unique_ptr<afm_lcm::Echo> echo;
    if (mode == "self" && !memq) {
        echo = afm_lcm::Echo::start(url, ping_ch, pong_ch, size_t(reply_bytes), &error);
        if (!echo) {
            std::fprintf(stderr, "afm-lcm-echo: %s\n", error.c_str());
            return 1;
        }
    }
    auto p = afm_lcm::Pinger::create(url, ping_ch, pong_ch, mode == "self" && memq, size_t(reply_bytes), &error);
    if (!p) {
        std::fprintf(stderr, "afm-lcm-echo: %s\n", error.c_str());
        return 1;
    }
    if (!p->wait_for_echo(size_t(bytes), int(wait_ms))) {
        std::fprintf(stderr, "afm-lcm-echo: no answer on %s within %ld ms\n", pong_ch.c_str(), wait_ms);
        return 1;
    }
    return ping(*p, bytes, count, timeout_ms);
}
