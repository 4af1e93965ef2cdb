/* afm/model.h — affordance models: everything inference needs for each
 * affordance, in one versioned, checksummed file.
 *
 * An affordance of a model holds its skeleton template, the feature layout
 * and pose grid its classifier was trained on, the linear classifier
 * (weights over the raw features, bias; score = afm_score_features(w, b, x)),
 * the decision threshold, the Platt calibration P(a | s) = 1 / (1 + exp(A·s
 * + B)) (thesis eq. 6.4 and 7.1 use these probabilities), and how it was
 * trained. The file format is in docs/formats.md.
 *
 * Thread contract: a model is not thread-safe while being modified; a loaded
 * model may be read from many threads.
 */
#ifndef AFM_MODEL_H
#define AFM_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "afm/body.h"
#include "afm/common.h"
#include "afm/features.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AFM_MODEL_TEXT_MAX 256

/* One affordance of a model. The weights are owned by the model; afm_model_get
 * hands out a pointer valid until the model is modified or destroyed. */
typedef struct {
    afm_skeleton_t skeleton;     /* its name is the affordance's name */
    afm_feature_layout_t layout;
    int theta_steps;             /* the pose grid it was trained on */
    int z_levels;
    const float *weights;        /* layout.n_features values */
    float bias;
    float threshold;             /* predicted positive when score > threshold */
    double platt_a, platt_b;     /* P = 1 / (1 + exp(platt_a·score + platt_b)) */
    char learner[64];            /* e.g. "ssvm", "logreg-f1" */
    double c;                    /* the learner's C */
    double valid_f1;             /* F1 on validation data (thesis protocol), or NaN */
    char trained_on[AFM_MODEL_TEXT_MAX]; /* the data, e.g. "afm-synth --benchmark, 18 rooms" */
    char trained_at[32];         /* UTC date and time, ISO 8601 */
} afm_model_affordance_t;

typedef struct afm_model afm_model_t;

/* Creates an empty model (NULL only when out of memory). The caller owns it;
 * free it with afm_model_destroy(). */
AFM_API afm_model_t *afm_model_create(void);

/* Frees a model. A no-op on NULL. */
AFM_API void afm_model_destroy(afm_model_t *model);

/* Adds an affordance, copying a->weights (a->layout.n_features floats).
 * Replaces an affordance of the same name. Returns 0 or AFM_EINVAL (bad
 * layout, non-finite numbers, empty name). */
AFM_API int afm_model_add(afm_model_t *model, const afm_model_affordance_t *a);

/* Number of affordances. */
AFM_API size_t afm_model_count(const afm_model_t *model);

/* Copies affordance i into *out (weights point into the model). Returns 0 or
 * AFM_EINVAL. */
AFM_API int afm_model_get(const afm_model_t *model, size_t i, afm_model_affordance_t *out);

/* Finds an affordance by name. Returns its index, or AFM_ENOTFOUND. */
AFM_API int afm_model_find(const afm_model_t *model, const char *name);

/* The calibrated probability of a score under affordance i's Platt fit. */
AFM_API double afm_model_probability(const afm_model_affordance_t *a, double score);

/* Saves the model atomically. Returns 0, AFM_EINVAL or AFM_EIO. */
AFM_API int afm_model_save(const afm_model_t *model, const char *path);

/* Loads a model. Returns 0 and stores a new model in *out (the caller owns
 * it), or AFM_EIO, AFM_EFORMAT (malformed, truncated or failing its checksum;
 * afm_error_detail() says which), AFM_EUNSUPPORTED (a newer format version)
 * or AFM_EMISMATCH (a feature layout this library does not compute). */
AFM_API int afm_model_load(const char *path, afm_model_t **out);

/* Parses a model from the bytes of a model file (name is used in messages). */
AFM_API int afm_model_parse(const char *bytes, size_t len, const char *name, afm_model_t **out);

#ifdef __cplusplus
}
#endif

#endif /* AFM_MODEL_H */
