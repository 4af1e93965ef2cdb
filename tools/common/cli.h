// What every afm command line does alike: messages start with the
// program's name; bad usage exits 2 with a pointer to --help, a failure
// exits 1; numbers on the command line are parsed strictly (the whole
// argument, finite); messages are built with format (printf-style). Each
// tool names itself once, first thing in main:
//     afm_tools::program = "afm-map";
#ifndef AFM_TOOLS_COMMON_CLI_H
#define AFM_TOOLS_COMMON_CLI_H

#include "afm/common.h"

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace afm_tools {

inline const char *program = "afm";

// printf-style formatting into a std::string.
inline std::string format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
inline std::string format(const char *fmt, ...) {
    va_list ap, again;
    va_start(ap, fmt);
    va_copy(again, ap);
    const int n = std::vsnprintf(nullptr, 0, fmt, ap);
    va_end(ap);
    std::string out(n > 0 ? static_cast<size_t>(n) : 0, '\0');
    std::vsnprintf(&out[0], out.size() + 1, fmt, again);
    va_end(again);
    return out;
}

// "PROG: msg", "Try 'PROG --help'.", exit 2.
[[noreturn]] inline void usage_error(const std::string &msg) {
    std::fprintf(stderr, "%s: %s\nTry '%s --help'.\n", program, msg.c_str(), program);
    std::exit(2);
}

// As usage_error, the message printf-formatted with one string argument.
[[noreturn]] inline void usage_error(const char *fmt, const char *arg) {
    char buf[1024];
    std::snprintf(buf, sizeof buf, fmt, arg);
    usage_error(std::string(buf));
}

// "PROG: msg", exit 1.
[[noreturn]] inline void die(const std::string &msg) {
    std::fprintf(stderr, "%s: %s\n", program, msg.c_str());
    std::exit(1);
}

// "PROG: what: <afm_error_detail()>", exit 1: after a library call failed
// (what once, when the detail already starts with it).
[[noreturn]] inline void die_detail(const std::string &what) {
    const std::string detail = afm_error_detail();
    die(detail.compare(0, what.size() + 1, what + ":") == 0 ? detail : what + ": " + detail);
}

// The whole of s as a finite number, else a usage error naming option.
inline double number(const char *s, const char *option) {
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || *end || !std::isfinite(v) || errno == ERANGE)
        usage_error(std::string(option) + " needs a number, got '" + s + "'");
    return v;
}

// The whole of s as an integer in [lo, hi], else a usage error naming option.
inline long integer(const char *s, const char *option, long lo, long hi) {
    char *end = nullptr;
    errno = 0;
    const long v = std::strtol(s, &end, 10);
    if (end == s || *end || errno == ERANGE || v < lo || v > hi)
        usage_error(std::string(option) + " needs an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                    ", got '" + s + "'");
    return v;
}

} // namespace afm_tools

#endif
