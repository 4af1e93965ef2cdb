// afmd's log: one line per event on stderr with a UTC timestamp and level;
// the library's log callback goes here too. --quiet keeps warnings and
// errors only.
#ifndef AFMD_LOG_H
#define AFMD_LOG_H

namespace afmd {

void log_set_quiet(bool quiet);
void log_debug(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void log_info(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void log_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void log_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
// For afm_log_set().
void log_from_library(int level, const char *msg, void *user);

} // namespace afmd

#endif
