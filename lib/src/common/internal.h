// Internal helpers shared by the library's implementation: errors that carry a
// message across C++ code and become AFM_E* codes at the C boundary, and
// logging. Never installed.
#ifndef AFM_SRC_COMMON_INTERNAL_H
#define AFM_SRC_COMMON_INTERNAL_H

#include "afm/common.h"

#include <cstdarg>
#include <new>
#include <stdexcept>
#include <string>

namespace afm {

// An error with an AFM_E* code and a message naming what was wrong. Thrown
// inside the library only; guard() turns it into a return code.
class Error : public std::runtime_error {
  public:
    Error(int code, const std::string &msg) : std::runtime_error(msg), code_(code) {}
    int code() const { return code_; }

  private:
    int code_;
};

// printf-style formatting into a std::string.
std::string format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
std::string vformat(const char *fmt, va_list ap);

// Throws Error(code, formatted message).
[[noreturn]] void fail(int code, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

// Records the failure detail for afm_error_detail() and logs it at ERROR.
void set_error_detail(int code, const std::string &msg);
void clear_error_detail();

// Logs through the installed callback, if any, when level is enabled.
void log(int level, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
bool log_enabled(int level);

// Runs fn at a C entry point: returns 0 if it returns normally, the AFM_E*
// code of an Error, AFM_ENOMEM on bad_alloc, AFM_EINTERNAL on anything else.
// No exception escapes.
template <typename Fn> int guard(Fn &&fn) noexcept {
    try {
        fn();
        return AFM_OK;
    } catch (const Error &e) {
        set_error_detail(e.code(), e.what());
        return e.code();
    } catch (const std::bad_alloc &) {
        set_error_detail(AFM_ENOMEM, "out of memory");
        return AFM_ENOMEM;
    } catch (const std::exception &e) {
        set_error_detail(AFM_EINTERNAL, std::string("internal error: ") + e.what());
        return AFM_EINTERNAL;
    } catch (...) {
        set_error_detail(AFM_EINTERNAL, "internal error: unknown exception");
        return AFM_EINTERNAL;
    }
}

// Like guard() for constructors: returns the pointer fn returns, or NULL on
// any failure (the detail is recorded).
template <typename T, typename Fn> T *guard_ptr(Fn &&fn) noexcept {
    T *out = nullptr;
    int rc = guard([&] { out = fn(); });
    return rc == AFM_OK ? out : nullptr;
}

} // namespace afm

#endif
