/* lcmtypes/lcm_coretypes_safe.h — LCM's array primitives without memcpy on
 * NULL, for the C bindings lcm-gen makes of afm's types.
 *
 * Why: lcm-gen's C decoder allocates an array with lcm_malloc(), which
 * returns NULL for zero bytes, and hands that pointer to the array
 * primitives of <lcm/lcm_coretypes.h>. For int8_t, byte and
 * boolean those call memcpy(p, src, 0) with p == NULL, and every type's
 * clone (the _copy functions) calls memcpy(q, p, 0) with both NULL: undefined
 * behaviour by C11 7.24.1p2, which UBSan reports (issue #21). A negative
 * count of an int8_t array, which no check in the decoder refuses, reaches
 * memcpy as a size of 2^64 - n and crashes. This is so in LCM 1.3.1 (Debian
 * bookworm) and upstream alike, in the header, not in anything afm writes,
 * so afm cannot fix its call sites; it wraps the primitives instead.
 *
 * How: lcmtypes.mk makes this the first include of every generated .c file.
 * The macros below rename the header's own definitions as it is included,
 * and the functions after it take the names the generated code calls: a
 * count of zero does nothing, a negative count is an error (-1, as a short
 * buffer is), anything else goes to LCM's own code. The wire format is
 * LCM's, untouched.
 *
 * Include it before anything that includes <lcm/lcm_coretypes.h>: once that
 * header is in, its definitions cannot be renamed any more. */
#ifndef AFM_LCM_CORETYPES_SAFE_H
#define AFM_LCM_CORETYPES_SAFE_H

#ifdef _LCM_LIB_INLINE_H
#error "lcmtypes/lcm_coretypes_safe.h must be included before <lcm/lcm_coretypes.h>"
#endif

/* The header's definitions, renamed. */
#define __byte_encode_array lcm_unguarded_byte_encode_array
#define __byte_decode_array lcm_unguarded_byte_decode_array
#define __byte_clone_array lcm_unguarded_byte_clone_array
#define __int8_t_encode_array lcm_unguarded_int8_t_encode_array
#define __int8_t_decode_array lcm_unguarded_int8_t_decode_array
#define __int8_t_clone_array lcm_unguarded_int8_t_clone_array
#define __int16_t_clone_array lcm_unguarded_int16_t_clone_array
#define __int32_t_clone_array lcm_unguarded_int32_t_clone_array
#define __int64_t_clone_array lcm_unguarded_int64_t_clone_array
#define __float_clone_array lcm_unguarded_float_clone_array
#define __double_clone_array lcm_unguarded_double_clone_array
#include <lcm/lcm_coretypes.h>
#undef __byte_encode_array
#undef __byte_decode_array
#undef __byte_clone_array
#undef __int8_t_encode_array
#undef __int8_t_decode_array
#undef __int8_t_clone_array
#undef __int16_t_clone_array
#undef __int32_t_clone_array
#undef __int64_t_clone_array
#undef __float_clone_array
#undef __double_clone_array

#ifdef __cplusplus
extern "C" {
#endif

/* The names below are LCM's (reserved identifiers, but the ones lcm-gen's
 * code calls; boolean's primitives are macros for int8_t's). */
#define AFM_LCM_BYTES_GUARDED(NAME, T)                                                                          \
    static inline int __##NAME##_encode_array(void *buf, int offset, int maxlen, const T *p, int elements)     \
    {                                                                                                           \
        if (elements <= 0)                                                                                      \
            return elements < 0 || maxlen < 0 ? -1 : 0;                                                         \
        return lcm_unguarded_##NAME##_encode_array(buf, offset, maxlen, p, elements);                           \
    }                                                                                                           \
    static inline int __##NAME##_decode_array(const void *buf, int offset, int maxlen, T *p, int elements)     \
    {                                                                                                           \
        if (elements <= 0)                                                                                      \
            return elements < 0 || maxlen < 0 ? -1 : 0;                                                         \
        return lcm_unguarded_##NAME##_decode_array(buf, offset, maxlen, p, elements);                           \
    }
AFM_LCM_BYTES_GUARDED(byte, uint8_t)
AFM_LCM_BYTES_GUARDED(int8_t, int8_t)
#undef AFM_LCM_BYTES_GUARDED

#define AFM_LCM_CLONE_GUARDED(NAME, T)                                                                          \
    static inline int __##NAME##_clone_array(const T *p, T *q, int elements)                                   \
    {                                                                                                           \
        if (elements <= 0)                                                                                      \
            return 0;                                                                                           \
        return lcm_unguarded_##NAME##_clone_array(p, q, elements);                                              \
    }
AFM_LCM_CLONE_GUARDED(byte, uint8_t)
AFM_LCM_CLONE_GUARDED(int8_t, int8_t)
AFM_LCM_CLONE_GUARDED(int16_t, int16_t)
AFM_LCM_CLONE_GUARDED(int32_t, int32_t)
AFM_LCM_CLONE_GUARDED(int64_t, int64_t)
AFM_LCM_CLONE_GUARDED(float, float)
AFM_LCM_CLONE_GUARDED(double, double)
#undef AFM_LCM_CLONE_GUARDED

#ifdef __cplusplus
}
#endif

#endif
