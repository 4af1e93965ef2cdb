// afmd's log (log.h).
#include "log.h"

#include "afm/common.h"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <sys/time.h>

namespace afmd {

namespace {

std::atomic<int> min_level{AFM_LOG_INFO};
const char *const kNames[] = {"debug", "info", "warn", "error"};

void vlog(int level, const char *fmt, va_list ap) {
    if (level < min_level)
        return;
    char msg[1024];
    std::vsnprintf(msg, sizeof msg, fmt, ap);
    timeval tv;
    gettimeofday(&tv, nullptr);
    tm t;
    gmtime_r(&tv.tv_sec, &t);
    // One fprintf per line: stdio locks the stream, so threads do not interleave.
    std::fprintf(stderr, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ afmd %s: %s\n", t.tm_year + 1900, t.tm_mon + 1, t.tm_mday,
                 t.tm_hour, t.tm_min, t.tm_sec, static_cast<int>(tv.tv_usec / 1000), kNames[level], msg);
}

} // namespace

void log_set_quiet(bool quiet) { min_level = quiet ? AFM_LOG_WARN : AFM_LOG_INFO; }

#define AFMD_LOG_FN(name, level)                                                                                       \
    void name(const char *fmt, ...) {                                                                                  \
        va_list ap;                                                                                                    \
        va_start(ap, fmt);                                                                                             \
        vlog(level, fmt, ap);                                                                                          \
        va_end(ap);                                                                                                    \
    }
AFMD_LOG_FN(log_debug, AFM_LOG_DEBUG)
AFMD_LOG_FN(log_info, AFM_LOG_INFO)
AFMD_LOG_FN(log_warn, AFM_LOG_WARN)
AFMD_LOG_FN(log_error, AFM_LOG_ERROR)
#undef AFMD_LOG_FN

void log_from_library(int level, const char *msg, void *) {
    switch (level) {
    case AFM_LOG_DEBUG: log_debug("afm: %s", msg); break;
    case AFM_LOG_INFO: log_info("afm: %s", msg); break;
    case AFM_LOG_WARN: log_warn("afm: %s", msg); break;
    default: log_error("afm: %s", msg); break;
    }
}

} // namespace afmd
