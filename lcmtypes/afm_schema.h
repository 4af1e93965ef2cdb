/* lcmtypes/afm_schema.h — the wire layouts afm_check.c walks (internal).
 * The tables are generated from lcm-gen -d by lcmtypes/gen_schema.awk into
 * $(BUILD)/lcmtypes/c/lcmtypes/afm_schema.c. */
#ifndef AFM_LCMTYPES_AFM_SCHEMA_H
#define AFM_LCMTYPES_AFM_SCHEMA_H

#include <stdint.h>

enum {
    AFM__LCM_INT8 = 1, /* int8_t, byte, boolean: 1 byte */
    AFM__LCM_INT16,
    AFM__LCM_INT32,
    AFM__LCM_INT64,
    AFM__LCM_FLOAT,
    AFM__LCM_DOUBLE,
    AFM__LCM_STRING
};

#define AFM__LCM_MAX_DIMS 4

typedef struct {
    const char *name;
    int kind;                    /* AFM__LCM_* */
    int ndim;                    /* 0: a scalar */
    /* Per dimension: >= 0, a fixed size; < 0, the size is the value of
     * field -dim - 1 of the same type (an earlier integer scalar). */
    int dim[AFM__LCM_MAX_DIMS];
} afm__lcm_field_t;

typedef struct {
    const char *name;            /* "afm.scan_t" */
    int64_t (*fingerprint)(void);
    int nfields;
    const afm__lcm_field_t *fields;
} afm__lcm_schema_t;

extern const afm__lcm_schema_t afm__lcm_schemas[];
extern const int afm__lcm_nschemas;

#endif
