/* lcmtypes/afm_check.h — is a received buffer a well-formed encoding of an
 * afm LCM type? Call it before decoding anything that came off the network.
 *
 * Why: the decoders lcm-gen 1.3.1 generates trust the lengths inside the
 * buffer. The C++ ones resize a std::vector to a length before checking
 * that the bytes are there (one bad int32 asks for 8 GB, zero-filled) and
 * throw std::length_error on a negative one or a zero string length; the C
 * ones leak what they allocated before they fail and accept strings without
 * their terminating NUL. Once afm_lcm_check has passed a buffer, every
 * length in it is >= 0 and backed by bytes of the buffer, every string is
 * NUL-terminated, and both decoders succeed without a surprise.
 *
 * The layouts come from the .lcm files (lcm-gen -d, at build time: see
 * lcmtypes.mk), so the check knows every type lcmtypes/ has.
 *
 * Thread contract: reentrant; no global state.
 */
#ifndef AFM_LCMTYPES_AFM_CHECK_H
#define AFM_LCMTYPES_AFM_CHECK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Checks that buf[0, len) is exactly one complete encoding of the type
 * named type ("afm.plan_request_t", as the .lcm declares it): its
 * fingerprint first, then every field, every array length between 0 and
 * what the remaining bytes can hold, every string of length >= 1 ending in
 * its only NUL, and no byte left over. Returns 0 when it is; -1 otherwise,
 * with the reason (naming the field) in why[0, why_size) when why is not
 * NULL (always NUL-terminated). An unknown type name is -1 too. */
int afm_lcm_check(const char *type, const void *buf, size_t len, char *why, size_t why_size);

/* The name of the afm type whose fingerprint buf starts with (len >= 8), or
 * NULL: for a subscriber to "AFM_.*" that wants to know what it received. */
const char *afm_lcm_type_of(const void *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* AFM_LCMTYPES_AFM_CHECK_H */
