/* Structural check of afm LCM encodings: see afm_check.h. The wire format
 * (LCM's, big-endian): the 8-byte fingerprint, then each field in order;
 * integers and floats as their bytes, a string as an int32 length L
 * (counting its NUL) and L bytes, an array as its elements in row-major
 * order, its dimensions given by earlier fields or by the type. */
#include "afm_check.h"

#include "afm_schema.h"

#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* No afm type comes near this; a bigger one is refused, not overrun. */
#define MAX_FIELDS 256

static int fail(char *why, size_t why_size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static int fail(char *why, size_t why_size, const char *fmt, ...) {
    if (why != NULL && why_size > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(why, why_size, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* The big-endian signed integer of n bytes (1, 2, 4 or 8) at p. */
static int64_t read_be(const uint8_t *p, int n) {
    uint64_t v = 0;
    for (int i = 0; i < n; ++i)
        v = (v << 8) | p[i];
    if (n < 8 && (v >> (8 * n - 1)) != 0)
        v |= ~UINT64_C(0) << (8 * n); /* sign-extend */
    return (int64_t)v;
}

static int kind_size(int kind) {
    switch (kind) {
    case AFM__LCM_INT8: return 1;
    case AFM__LCM_INT16: return 2;
    case AFM__LCM_INT32: return 4;
    case AFM__LCM_INT64: return 8;
    case AFM__LCM_FLOAT: return 4;
    case AFM__LCM_DOUBLE: return 8;
    default: return 0; /* strings: variable */
    }
}

static const afm__lcm_schema_t *find_by_name(const char *type) {
    for (int i = 0; i < afm__lcm_nschemas; ++i)
        if (strcmp(afm__lcm_schemas[i].name, type) == 0)
            return &afm__lcm_schemas[i];
    return NULL;
}

const char *afm_lcm_type_of(const void *buf, size_t len) {
    if (buf == NULL || len < 8)
        return NULL;
    const int64_t fp = read_be((const uint8_t *)buf, 8);
    for (int i = 0; i < afm__lcm_nschemas; ++i)
        if (afm__lcm_schemas[i].fingerprint() == fp)
            return afm__lcm_schemas[i].name;
    return NULL;
}

int afm_lcm_check(const char *type, const void *buf, size_t len, char *why, size_t why_size) {
    if (why != NULL && why_size > 0)
        why[0] = '\0';
    if (type == NULL || (buf == NULL && len > 0))
        return fail(why, why_size, "no type or no buffer");
    const afm__lcm_schema_t *s = find_by_name(type);
    if (s == NULL)
        return fail(why, why_size, "%s: not an afm LCM type", type);
    if (s->nfields > MAX_FIELDS)
        return fail(why, why_size, "%s: %d fields, more than the check handles", type, s->nfields);
    const uint8_t *b = (const uint8_t *)buf;
    if (len < 8)
        return fail(why, why_size, "%s: %zu bytes, shorter than a fingerprint", type, len);
    const int64_t fp = read_be(b, 8);
    if (fp != s->fingerprint())
        return fail(why, why_size, "%s: fingerprint 0x%016" PRIx64 " is not the type's 0x%016" PRIx64, type,
                    (uint64_t)fp, (uint64_t)s->fingerprint());

    int64_t value[MAX_FIELDS]; /* the integer scalars read so far */
    size_t pos = 8;
    for (int i = 0; i < s->nfields; ++i) {
        const afm__lcm_field_t *f = &s->fields[i];
        value[i] = 0;
        /* Elements in the field. Each dimension, and the running product,
         * is at most the bytes left: every element takes at least one, so
         * a bigger count cannot be real, and bounding each dimension also
         * bounds the outer ones of an array whose inner size is 0 (a
         * decoder allocates those too). */
        uint64_t count = 1;
        const size_t left = len - pos;
        for (int d = 0; d < f->ndim; ++d) {
            int64_t n = f->dim[d] >= 0 ? f->dim[d] : value[-f->dim[d] - 1];
            if (n < 0)
                return fail(why, why_size, "%s.%s: length %" PRId64 " is negative", type, f->name, n);
            if ((uint64_t)n > left)
                return fail(why, why_size, "%s.%s: length %" PRId64 " exceeds the %zu bytes left", type, f->name, n,
                            left);
            count *= (uint64_t)n;
            if (count > left)
                return fail(why, why_size, "%s.%s: %" PRIu64 " elements exceed the %zu bytes left", type, f->name,
                            count, left);
        }
        if (f->kind == AFM__LCM_STRING) {
            for (uint64_t k = 0; k < count; ++k) {
                if (len - pos < 4)
                    return fail(why, why_size, "%s.%s: truncated before a string length", type, f->name);
                const int64_t l = read_be(b + pos, 4);
                pos += 4;
                if (l < 1)
                    return fail(why, why_size, "%s.%s: string length %" PRId64 " < 1", type, f->name, l);
                if ((uint64_t)l > len - pos)
                    return fail(why, why_size, "%s.%s: string of %" PRId64 " bytes, %zu left", type, f->name, l,
                                len - pos);
                if (b[pos + (size_t)l - 1] != 0 || memchr(b + pos, 0, (size_t)l - 1) != NULL)
                    return fail(why, why_size, "%s.%s: string not ended by its only NUL", type, f->name);
                pos += (size_t)l;
            }
            continue;
        }
        const int size = kind_size(f->kind);
        if (size == 0)
            return fail(why, why_size, "%s.%s: unknown field kind %d", type, f->name, f->kind);
        if (count > (len - pos) / (uint64_t)size)
            return fail(why, why_size, "%s.%s: %" PRIu64 " elements of %d bytes, %zu bytes left", type, f->name,
                        count, size, len - pos);
        if (f->ndim == 0 && f->kind <= AFM__LCM_INT64)
            value[i] = read_be(b + pos, size);
        pos += (size_t)(count * (uint64_t)size);
    }
    if (pos != len)
        return fail(why, why_size, "%s: %zu bytes after the end of the message", type, len - pos);
    return 0;
}
