// Error codes, per-thread error details and the log callback.
#include "common/internal.h"

#include <cstdio>
#include <vector>

namespace afm {
namespace {

thread_local std::string g_detail;

afm_log_fn g_log_fn = nullptr;
void *g_log_user = nullptr;
int g_log_min = AFM_LOG_WARN;

} // namespace

std::string vformat(const char *fmt, va_list ap) {
    va_list ap2;
    va_copy(ap2, ap);
    int n = std::vsnprintf(nullptr, 0, fmt, ap2);
    va_end(ap2);
    if (n < 0)
        return fmt;
    std::string s(static_cast<size_t>(n) + 1, '\0');
    std::vsnprintf(&s[0], s.size(), fmt, ap);
    s.resize(static_cast<size_t>(n));
    return s;
}

std::string format(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    std::string s = vformat(fmt, ap);
    va_end(ap);
    return s;
}

void fail(int code, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    std::string s = vformat(fmt, ap);
    va_end(ap);
    throw Error(code, s);
}

void set_error_detail(int code, const std::string &msg) {
    g_detail = msg;
    log(AFM_LOG_ERROR, "%s (%s)", msg.c_str(), afm_strerror(code));
}

void clear_error_detail() { g_detail.clear(); }

bool log_enabled(int level) { return g_log_fn != nullptr && level >= g_log_min; }

void log(int level, const char *fmt, ...) {
    if (!log_enabled(level))
        return;
    va_list ap;
    va_start(ap, fmt);
    std::string s = vformat(fmt, ap);
    va_end(ap);
    g_log_fn(level, s.c_str(), g_log_user);
}

} // namespace afm

extern "C" {

const char *afm_strerror(int code) {
    switch (code) {
    case AFM_OK: return "success";
    case AFM_EINVAL: return "invalid argument";
    case AFM_EIO: return "input/output error";
    case AFM_EFORMAT: return "malformed input";
    case AFM_ENOMEM: return "out of memory";
    case AFM_ERANGE: return "size exceeds a limit";
    case AFM_EUNSUPPORTED: return "not supported";
    case AFM_EMISMATCH: return "incompatible version or layout";
    case AFM_ENOTFOUND: return "not found";
    case AFM_EEMPTY: return "no usable data";
    case AFM_EINTERNAL: return "internal error";
    default: return "unknown error";
    }
}

const char *afm_error_detail(void) { return afm::g_detail.c_str(); }

void afm_log_set(afm_log_fn fn, int min_level, void *user) {
    afm::g_log_fn = fn;
    afm::g_log_user = user;
    afm::g_log_min = min_level;
}

const char *afm_version(void) {
#define AFM_STR2(x) #x
#define AFM_STR(x) AFM_STR2(x)
    return AFM_STR(AFM_VERSION_MAJOR) "." AFM_STR(AFM_VERSION_MINOR) "." AFM_STR(AFM_VERSION_PATCH);
}

} // extern "C"
