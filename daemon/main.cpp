// afmd: the afm daemon (daemon.h). main parses the configuration, builds
// and checks everything, installs signal handlers that only set a flag, runs
// the loop and tears down in reverse order.
#include "config.h"
#include "daemon.h"
#include "log.h"
#include "stop_signals.h"

#include "afm/common.h"

#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>

int main(int argc, char **argv) {
    afmd::Config cfg;
    std::string err;
    const int rc = afmd::parse_config(argc, argv, cfg, err);
    if (rc == 1) {
        std::fputs(afmd::kUsage, stdout);
        return 0;
    }
    if (rc != 0) {
        std::fprintf(stderr, "afmd: %s\nTry 'afmd --help'.\n", err.c_str());
        return 2;
    }
    afmd::log_set_quiet(cfg.quiet);
    afm_log_set(afmd::log_from_library, AFM_LOG_WARN, nullptr);
    afmd::install_stop_signals();
    std::signal(SIGPIPE, SIG_IGN);
    try {
        afmd::Daemon d(cfg);
        return d.run();
    } catch (const std::exception &e) {
        afmd::log_error("%s", e.what());
        return 1;
    }
}
