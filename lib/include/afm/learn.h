/* afm/learn.h — training and evaluating the affordance classifiers of the
 * thesis (chapters 3–5) on labelled rooms, with the protocol's counts of
 * one room's scores and any learner as a classifier for experiments; and,
 * in its last part, the S-SVM for F1 on any feature matrix (SVM^perf's
 * problem, SVM-light files).
 *
 * A training set holds, for one affordance, the scenes of labelled rooms and
 * which of their poses are positive: the labels' expanded poses of that
 * affordance (afm/labels.h) on the set's pose grid (headings and torso
 * levels; a model stores them). Features are never stored:
 * a learner computes them from the scenes when it needs them, so a set costs
 * its scenes and a byte per pose (thesis §5.5).
 *
 * afm_train trains one learner on a set; a validation set chooses its C, the
 * S-SVM's iteration and the thresholds by the thesis's F1 (§5.3) and fits the
 * Platt calibration (eq. 6.4); the affordance goes into a model with how it
 * was trained. afm_evaluate measures a model's affordance on a set by the
 * thesis's protocol (§3.4.2: scores maxed over z, a prediction is right when
 * a ground-truth skeleton stands at its x, y within ±30°).
 *
 * The learners, by name:
 *   "ssvm"             the structured SVM optimised for F1 (ch. 5), 1-slack
 *                      cutting planes with the exact loss-augmented argmax
 *   "logreg-f1"        L2 logistic regression with an F1-tuned threshold
 *                      (the plug-in rule; what the default model uses)
 *   "svm-undersample", "svm-focused", "zsvm", "svm-cost"
 *                      the thesis's linear SVM baselines (§3.3.4, §4.3)
 * (The naive Bayes baselines "nb-gauss" and "nb-kde" are not linear, so a
 * model file cannot hold them; afm_classifier_train trains them.)
 *
 * Thread contract: a set must not be used while rooms are added to it.
 * afm_train and afm_classifier_train run one training at a time per process
 * (liblinear's solvers draw from the C library's rand()). afm_evaluate,
 * afm_eval_scores and afm_classifier_evaluate are reentrant.
 */
#ifndef AFM_LEARN_H
#define AFM_LEARN_H

#include <stddef.h>
#include <stdint.h>

#include "afm/body.h"
#include "afm/common.h"
#include "afm/features.h"
#include "afm/labels.h"
#include "afm/model.h"
#include "afm/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct afm_trainset afm_trainset_t;

/* An empty set for the affordance of skeleton sk (copied; its name is the
 * affordance's) on pose grid g (NULL: afm_pose_grid_default; its region
 * must be the whole scene, NaN). NULL on a NULL skeleton, a region, or out
 * of memory (afm_error_detail() says which). The caller owns it; free it
 * with afm_trainset_destroy(). */
AFM_API afm_trainset_t *afm_trainset_create(const afm_skeleton_t *sk, const afm_pose_grid_t *g);

/* Frees a set. A no-op on NULL. */
AFM_API void afm_trainset_destroy(afm_trainset_t *set);

/* Adds a labelled room. The scene is borrowed and must outlive the set; the
 * labels are read now (expanded on the set's grid: afm_labels_expand). name
 * (may be NULL) names the room in messages and in a model's provenance.
 * Returns 0, AFM_EINVAL (NULL argument), AFM_EMISMATCH (a labelled pose is
 * not on the set's grid: labels expanded at another resolution or floor) or
 * AFM_ENOMEM. */
AFM_API int afm_trainset_add(afm_trainset_t *set, const afm_scene_t *scene, const afm_labels_t *labels,
                             const char *name);

/* The set's rooms, poses and positive poses (0 for NULL). */
AFM_API size_t afm_trainset_rooms(const afm_trainset_t *set);
AFM_API uint64_t afm_trainset_poses(const afm_trainset_t *set);
AFM_API uint64_t afm_trainset_positives(const afm_trainset_t *set);

/* The name room i was added with ("room N" when it was added without), or
 * NULL for NULL or i out of range; owned by the set. */
AFM_API const char *afm_trainset_room_name(const afm_trainset_t *set, size_t i);

/* Counts of the thesis's protocol over a set's rooms, and the ratios of
 * the counts: precision = true_positives / predicted, recall = found /
 * truth, F1 = 2·P·R / (P + R), accuracy = (true_positives +
 * true_negatives) / cells (each 0 when its denominator is). */
typedef struct {
    uint64_t predicted;       /* predicted positive (x, y, θ) cells */
    uint64_t true_positives;  /* of those, matching a ground-truth skeleton */
    uint64_t truth;           /* ground-truth (x, y, θ) cells */
    uint64_t found;           /* of those, matched by a prediction */
    double precision, recall, f1;
    uint64_t cells;           /* every (x, y, θ) cell */
    uint64_t true_negatives;  /* cells neither predicted nor ground truth */
    double accuracy;
} afm_eval_t;

/* One cutting-plane iteration of the S-SVM on rooms, for training curves
 * (the thesis's Fig. 5.1). Its model is the one the iteration started
 * with; the QP is the one solved with the iteration's plane added. */
typedef struct {
    int squares;              /* the feature map being trained: 0 raw, 1 with squares */
    double c;                 /* the C being trained */
    int iteration;            /* 0, 1, ... at that C */
    int kept;                 /* the iteration kept so far at that C: the best
                               * validation F1 (training F1 without validation
                               * rooms), the first on a tie; at a C's last
                               * iteration, the one its training returns */
    double objective;         /* J = ½‖w − w₀‖² + C·R(w) of the model (w₀: the warm
                               * start, else 0; standardised features) */
    double risk;              /* R(w): the exact 1-slack risk (loss 1 − F1) */
    double norm;              /* ‖w − w₀‖ */
    double slack;             /* ξ of the QP's solution (0: C does not bind) */
    double dual;              /* the QP's dual objective: a lower bound on min J */
    double gap;               /* objective − dual */
    double violation;         /* of the plane added, at the model */
    double loss;              /* mean loss of the plane's labellings */
    double lambda;            /* the step from the model towards the QP's solution */
    afm_eval_t train, valid;  /* the model at threshold 0 on the training and
                               * validation rooms (zeros without validation rooms) */
    afm_eval_t monitor;       /* on afm_train_params_t.monitor at threshold 0
                               * (zeros without one) */
    double seconds;           /* since the training at this C started */
} afm_train_iteration_t;

typedef struct {
    const char *learner;      /* by name (above); default "ssvm" */
    const double *c;          /* the C values to try, n_c of them; NULL: ssvm 1, the
                               * others the thesis's 2^-5, 2^-3 .. 2^15 */
    size_t n_c;
    int squares;              /* the features (afm/features.h): 0 (default) raw, 1 with
                               * their squares, -1 both, keeping the map with the
                               * better validation F1 */
    int iterations;           /* ssvm: cutting-plane iterations; default 40 */
    const char *ssvm_init;    /* ssvm: warm start, regularised towards the model of
                               * this linear learner trained on the same sets
                               * (threshold folded into the bias); NULL: w = 0 */
    int ssvm_cv;              /* ssvm: choose C among c by this many folds of the
                               * training set (0, default: on the validation set) */
    int ssvm_tune_threshold;  /* ssvm: 1 = the F1-best threshold on the validation
                               * set; 0 (default) = the S-SVM's own, 0 */
    int ssvm_plain;           /* ssvm: 1 = no line search even from a warm start */
    double ssvm_epsilon;      /* ssvm: stop at a duality gap of C·epsilon; 0.01 */
    double ssvm_offset;       /* ssvm: next plane at λ + offset·(1 − λ); 0.1 */
    int nthreads;             /* threads for scoring rooms; 0 (default) = every core */
    const char *trained_on;   /* the model's provenance (NULL: "N training and M
                               * validation rooms from FIRST_ROOM") */
    /* Called with one line of progress per step (iteration, C), or NULL. */
    void (*progress)(const char *line, void *user);
    void *user;
    double imbalance;         /* the baselines (not ssvm): > 0 trains at this many
                               * negatives per positive instead of each learner's
                               * own choice, capped at the set's own ratio (the
                               * thesis's imbalance sweep, Figs. 4.1–4.5); 0
                               * (default): the learner's own */
    uint64_t max_negatives;   /* the baselines: the most negatives sampled into
                               * memory; 0 (default): the learner's own (50 000
                               * for the liblinear learners, 10 000 for naive
                               * Bayes). With imbalance, naive Bayes fits on
                               * min(⌈imbalance · positives⌉, this) negatives */
    /* ssvm: called after every cutting-plane iteration (user as above), or NULL. */
    void (*iteration)(const afm_train_iteration_t *it, void *user);
    const afm_trainset_t *monitor; /* ssvm: every iteration's model is evaluated on
                               * this set too (e.g. the test rooms of a curve);
                               * NULL (default): none */
} afm_train_params_t;

/* Fills p with the defaults above. */
AFM_API void afm_train_params_default(afm_train_params_t *p);

/* Trains the set's affordance with p (NULL: defaults) on train, choosing on
 * valid (NULL or empty: on train itself), and adds it to model (replacing
 * one of the same name) with its threshold, Platt calibration, learner, C,
 * validation F1 and provenance. *on_valid (may be NULL) receives the counts
 * on the validation set at the model's threshold. Returns 0, AFM_EINVAL (bad
 * parameters, sets of different affordances, no positive pose to train on;
 * afm_error_detail() says which) or AFM_ENOMEM. */
AFM_API int afm_train(const afm_trainset_t *train, const afm_trainset_t *valid, const afm_train_params_t *p,
                      afm_model_t *model, afm_eval_t *on_valid);

/* Evaluates the model's affordance of the set's name on the set at its own
 * threshold, scoring with nthreads (0: every core). Returns 0, AFM_EINVAL,
 * AFM_ENOTFOUND (no such affordance in the model) or AFM_EMISMATCH (the
 * model's features or pose grid are not the set's). */
AFM_API int afm_evaluate(const afm_model_t *model, const afm_trainset_t *set, int nthreads, afm_eval_t *out);

/* ---- The protocol on one room's scores ---------------------------------
 *
 * What afm_evaluate does for each room, for a program that scores the
 * poses itself (afm_score_poses, afm_score_drop_unseen) and wants to look
 * at the scores too (afm-test: where the truth ranks, pictures). */

/* Which poses of it (pose-iterator order, afm_pose_iter_count(it) of them)
 * the labels make positive for the named affordance: positive[i] = 1 for
 * each of its expanded poses (afm_labels_poses), else 0; ignore[i] (ignore
 * may be NULL) likewise for its don't-care poses (afm_labels_ignored) that
 * are not positive, those off the iterator's grid skipped. Returns 0,
 * AFM_EINVAL (NULL argument), AFM_EMISMATCH (a positive pose is not on the
 * grid: labels expanded at another resolution, heading count, floor or seat
 * levels) or AFM_ENOMEM; the arrays are untouched on failure. */
AFM_API int afm_labels_pose_mask(const afm_labels_t *labels, const char *affordance, const afm_pose_iter_t *it,
                                 uint8_t *positive, uint8_t *ignore);

/* The protocol's counts on one room: scores[i], positive[i] and ignore[i]
 * (ignore may be NULL: no don't-care pose) per pose of it. A cell (x, y, θ)
 * is predicted when its best score over z is above threshold; it is a true
 * positive when a ground-truth pose stands at its x, y within ±π/6 of θ,
 * and a ground-truth cell is found when a prediction does; a prediction
 * with no ground truth but a don't-care pose within ±π/6 is not counted.
 * Returns 0 or AFM_EINVAL (NULL argument). */
AFM_API int afm_eval_scores(const afm_pose_iter_t *it, const float *scores, const uint8_t *positive,
                            const uint8_t *ignore, float threshold, afm_eval_t *out);

/* Adds x's counts to *sum and recomputes sum's ratios from the totals:
 * counts pooled over rooms or folds (a zeroed afm_eval_t is the empty
 * pool). A no-op when either is NULL. */
AFM_API void afm_eval_add(afm_eval_t *sum, const afm_eval_t *x);

/* ---- Any learner, for experiments --------------------------------------
 *
 * afm_train keeps what a model file can hold. For the thesis's experiments
 * (afm-eval: k-fold tables, the imbalance sweep, training curves) a
 * classifier is the trained learner itself: any learner afm_train knows,
 * and the naive Bayes baselines "nb-gauss" (Gaussian, §3.2.2) and "nb-kde"
 * (kernel densities, §3.2.3), which are not linear. It keeps the features
 * it was trained on and scores any set of its affordance with them. */

typedef struct afm_classifier afm_classifier_t;

/* What a training chose and trained on. */
typedef struct {
    double c;                 /* the C chosen (0 for naive Bayes) */
    int ssvm_iteration;       /* ssvm: the iteration kept at that C; -1 otherwise */
    int squares;              /* the feature map kept: 0 raw, 1 with squares */
    double f1_raw, f1_squares; /* squares -1: each map's F1 on the validation rooms
                               * (the training rooms without) at its threshold;
                               * NaN for a map not tried or not compared */
    uint64_t rows;            /* baselines: rows of the final training problem (naive
                               * Bayes: the positives and the negatives its sample asks
                               * for); 0 for ssvm */
    uint64_t positives;       /* of those, positive */
    double negative_weight;   /* the weight of each negative row (1: unweighted) */
    double imbalance;         /* negatives per positive the problem stands for */
} afm_train_report_t;

/* Trains the set's affordance as afm_train does (p NULL: defaults; the
 * learner may also be "nb-gauss" or "nb-kde", which tune their threshold on
 * valid and fit on one thread) and stores the classifier in *out (the caller
 * frees it with afm_classifier_destroy()). *report (may be NULL) says what
 * was chosen. Returns 0, AFM_EINVAL (as afm_train; ssvm_init, ssvm_cv,
 * ssvm_tune_threshold, iteration and monitor are for ssvm alone, imbalance
 * for the others) or AFM_ENOMEM; *out is untouched then. */
AFM_API int afm_classifier_train(const afm_trainset_t *train, const afm_trainset_t *valid, const afm_train_params_t *p,
                                 afm_classifier_t **out, afm_train_report_t *report);

/* Frees a classifier. A no-op on NULL. */
AFM_API void afm_classifier_destroy(afm_classifier_t *c);

/* The classifier's learner ("ssvm", "nb-kde", ...; owned by it) and the
 * threshold above which its score predicts a pose (NULL / NaN for NULL). */
AFM_API const char *afm_classifier_learner(const afm_classifier_t *c);
AFM_API float afm_classifier_threshold(const afm_classifier_t *c);

/* Evaluates the classifier on a set of its affordance and pose grid at its
 * threshold, with the features it was trained on, scoring with nthreads (0:
 * every core; naive Bayes scores on one). Returns 0, AFM_EINVAL or
 * AFM_EMISMATCH (another affordance, heading count or torso levels). */
AFM_API int afm_classifier_evaluate(const afm_classifier_t *c, const afm_trainset_t *set, int nthreads,
                                    afm_eval_t *out);

/* Sets the threshold (finite). Returns 0 or AFM_EINVAL. */
AFM_API int afm_classifier_set_threshold(afm_classifier_t *c, float threshold);


/* ---- The S-SVM for F1 on any feature matrix ----------------------------
 *
 * SVM^perf's problem (`svm_perf_learn -l 1 -w 3`: F1 loss, 1-slack cutting
 * planes) on a dense matrix with ±1 labels, e.g. an SVM-light file: min
 * ½‖w‖² + C·ξ with the loss in percent and ψ = (50/n) Σ y_i x_i, so that
 * c, epsilon and bias mean SVM^perf's -c, -e and --b. Features are
 * standardised inside (the model is over raw features); training starts
 * from w = 0 and stops when the duality gap certifies the model within
 * C·epsilon of the optimum. */

typedef struct afm_matrix afm_matrix_t;

/* Reads an SVM-light file ("<±1> <index>:<value> ... [# comment]", indices
 * 1-based ascending). dims > 0 fixes the column count (a larger index is an
 * error: a test file for a model); 0 takes the largest index. NULL on
 * failure, afm_error_detail() naming the file, line and what was wrong. */
AFM_API afm_matrix_t *afm_matrix_read_svmlight(const char *path, int dims);

/* A matrix from rows × dims floats (row-major) and rows labels (+1/-1),
 * copied. NULL on bad arguments (afm_error_detail() says which). */
AFM_API afm_matrix_t *afm_matrix_create(uint64_t rows, int dims, const float *x, const int8_t *labels);

/* Frees a matrix. A no-op on NULL. */
AFM_API void afm_matrix_destroy(afm_matrix_t *m);

/* Rows, columns and positive rows (0 for NULL). */
AFM_API uint64_t afm_matrix_rows(const afm_matrix_t *m);
AFM_API int afm_matrix_dims(const afm_matrix_t *m);
AFM_API uint64_t afm_matrix_positives(const afm_matrix_t *m);

/* One cutting-plane iteration, for progress. */
typedef struct {
    int iteration;
    double primal;      /* J of this iteration's model */
    double best_primal; /* the lowest J so far: the model training returns */
    double dual;        /* the dual optimum of the working set that gave this model: a lower bound on min J */
    double gap;         /* primal − dual: the model is within it of min J */
    double loss;        /* Δ (percent) of the most violated labelling */
    double seconds;     /* since training started */
} afm_ssvm_iteration_t;

typedef struct {
    double c;           /* default 0.01 (SVM^perf's) */
    double epsilon;     /* stop at a gap of c·epsilon; default 0.1 */
    double bias;        /* the bias feature's value, 0 for none; default 1 */
    int max_iterations; /* default 1000 */
    int nthreads;       /* 0: every core; the model is the same for any */
    void (*progress)(const afm_ssvm_iteration_t *it, void *user);
    void *user;
} afm_ssvm_params_t;

/* Fills p with the defaults above. */
AFM_API void afm_ssvm_params_default(afm_ssvm_params_t *p);

/* A linear model over a matrix's raw features: positive when
 * w·x + b > threshold. */
typedef struct afm_linear afm_linear_t;

/* The training's outcome. */
typedef struct {
    int iterations;
    int converged;      /* 1: gap ≤ c·epsilon */
    double primal, dual, gap; /* of the model returned */
    double seconds;
} afm_ssvm_report_t;

/* Trains on m with p (NULL: defaults). *out receives the model (the caller
 * frees it with afm_linear_destroy), *report (may be NULL) the outcome.
 * Returns 0, AFM_EINVAL (bad parameters, no positive or no negative row)
 * or AFM_ENOMEM. A model that did not converge is still returned (report
 * says so). */
AFM_API int afm_ssvm_train_matrix(const afm_matrix_t *m, const afm_ssvm_params_t *p, afm_linear_t **out,
                                  afm_ssvm_report_t *report);

/* Loads / saves the text format of docs/formats.md ("afm-linear 1"); save
 * is atomic. NULL / AFM_EIO or AFM_EFORMAT with afm_error_detail(). */
AFM_API afm_linear_t *afm_linear_load(const char *path);
AFM_API int afm_linear_save(const afm_linear_t *model, const char *path);
AFM_API void afm_linear_destroy(afm_linear_t *model);

/* The model's columns, j-th weight, bias and threshold (0 / NaN for NULL
 * or j out of range). */
AFM_API int afm_linear_dims(const afm_linear_t *model);
AFM_API double afm_linear_weight(const afm_linear_t *model, int j);
AFM_API double afm_linear_bias(const afm_linear_t *model);
AFM_API double afm_linear_threshold(const afm_linear_t *model);
AFM_API int afm_linear_set_threshold(afm_linear_t *model, double threshold);

/* w·x + b of every row into scores (afm_matrix_rows floats). Returns 0,
 * AFM_EINVAL or AFM_EMISMATCH (columns differ). */
AFM_API int afm_linear_score(const afm_linear_t *model, const afm_matrix_t *m, float *scores, int nthreads);

/* P, R and F1 on m at the model's threshold (afm_eval_t: predicted,
 * true_positives, truth = positive rows, found = true_positives).
 * *tuned_threshold (may be NULL) receives the F1-best threshold on m and
 * *tuned (may be NULL) the counts there. Returns 0, AFM_EINVAL or
 * AFM_EMISMATCH. */
AFM_API int afm_linear_evaluate(const afm_linear_t *model, const afm_matrix_t *m, int nthreads, afm_eval_t *out,
                                double *tuned_threshold, afm_eval_t *tuned);

#ifdef __cplusplus
}
#endif

#endif /* AFM_LEARN_H */
