/* afm — affordance maps for robots.
 *
 * common.h: error codes, error details, logging and version, shared by every
 * part of the public C API.
 *
 * Conventions of the whole API (the README's "Using the library" and each
 * header's own comments say the rest):
 *  - Units are SI: metres, radians, seconds. Frames are right-handed, z up;
 *    a yaw θ = 0 faces +x.
 *  - Functions return int: 0 on success, a negative AFM_E* code on failure.
 *    Constructors return NULL on failure. A failing call leaves its outputs
 *    untouched. afm_error_detail() then says what went wrong, in words.
 *  - The library never prints and never exits. Diagnostics go to the log
 *    callback installed with afm_log_set(), if any.
 *  - Handles are not thread-safe except where a header says otherwise; const
 *    handles (a built scene, a loaded template) may be read from many threads.
 */
#ifndef AFM_COMMON_H
#define AFM_COMMON_H

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define AFM_API __attribute__((visibility("default")))
#else
#define AFM_API
#endif

#define AFM_VERSION_MAJOR 0
#define AFM_VERSION_MINOR 1
#define AFM_VERSION_PATCH 0

/* Error codes. New codes are only ever added at the end. */
enum {
    AFM_OK = 0,
    AFM_EINVAL = -1,       /* an argument is invalid (NULL, NaN, out of range) */
    AFM_EIO = -2,          /* a file could not be opened, read or written */
    AFM_EFORMAT = -3,      /* a file or buffer is malformed or truncated */
    AFM_ENOMEM = -4,       /* out of memory */
    AFM_ERANGE = -5,       /* a size exceeds a configured limit */
    AFM_EUNSUPPORTED = -6, /* valid input that afm does not support */
    AFM_EMISMATCH = -7,    /* incompatible versions, layouts or sizes */
    AFM_ENOTFOUND = -8,    /* a named item does not exist */
    AFM_EEMPTY = -9,       /* the input holds no usable data (e.g. no points) */
    AFM_EINTERNAL = -10    /* a bug in afm; please report it */
};

/* Returns a static, human-readable description of an AFM_E* code (or
 * "unknown error" for a code afm does not define). Never NULL. */
AFM_API const char *afm_strerror(int code);

/* Returns a description of the most recent failure of an afm call on the
 * calling thread, such as "room.ply: line 7: vertex 3 has 2 values, expected 3".
 * The string is owned by afm and valid until the next afm call on this
 * thread. Returns "" if no call has failed yet on this thread. */
AFM_API const char *afm_error_detail(void);

/* Log levels, in increasing severity. */
enum {
    AFM_LOG_DEBUG = 0,
    AFM_LOG_INFO = 1,
    AFM_LOG_WARN = 2,
    AFM_LOG_ERROR = 3
};

/* A log callback. msg is a single line without a trailing newline, valid only
 * during the call. It may be called from any thread that calls into afm, so
 * it must be thread-safe; afm holds no lock while calling it. */
typedef void (*afm_log_fn)(int level, const char *msg, void *user);

/* Installs the process-wide log callback (NULL to silence afm, the default)
 * and the lowest level passed to it. Call it before other afm calls: it is
 * not synchronised with concurrent logging. */
AFM_API void afm_log_set(afm_log_fn fn, int min_level, void *user);

/* Returns the library version as "MAJOR.MINOR.PATCH". */
AFM_API const char *afm_version(void);

#ifdef __cplusplus
}
#endif

#endif /* AFM_COMMON_H */
