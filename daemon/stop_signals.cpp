#include "stop_signals.h"
#include "daemon.h"

#include <atomic>
#include <csignal>
#include <cstring>
#include <unistd.h>

namespace afmd {

namespace {

std::atomic<int> signals_seen{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler needs a lock-free counter");

extern "C" void handler(int sig) { on_stop_signal(sig); }

} // namespace

void on_stop_signal(int sig) {
    if (signals_seen.fetch_add(1) == 0) {
        Daemon::stop();
        return;
    }
    static const char msg[] = "afmd: second signal while stopping: exiting now, without a last snapshot\n";
    ssize_t ignored = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)ignored;
    ::_exit(128 + sig);
}

void install_stop_signals() {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

} // namespace afmd
