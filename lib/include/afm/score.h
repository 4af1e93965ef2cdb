/* afm/score.h — linear scores of poses, s = w·x + b (thesis eq. 3.20 with a
 * linear kernel; the S-SVM's decision function, §5.2.2), for one feature
 * vector or for every pose of a pose iterator at once.
 *
 * Every path computes the score in one canonical order, so results are
 * bit-identical whichever path, machine or thread count produced them:
 *   four accumulators a_0..a_3 start at 0; for i = 0, 1, …, n−1 in order,
 *   a_(i mod 4) ← fma(w_i, x_i, a_(i mod 4)) (fused, rounded once);
 *   s = ((a_0 + a_1) + (a_2 + a_3)) + b.
 * afm_score_poses evaluates the same arithmetic for sixteen or thirty-two
 * poses at a time with AVX2 or AVX-512 where the CPU has them, reading the
 * scene's voxels directly instead of building feature vectors, and skipping
 * the normal-cube terms whose normals are all zero (free air): with finite
 * weights, fma(w, 0, a) is a whenever a is not -0, which no accumulator is
 * short of an underflow in an earlier product.
 *
 * Thread contract: reentrant.
 */
#ifndef AFM_SCORE_H
#define AFM_SCORE_H

#include <stddef.h>
#include <stdint.h>

#include "afm/common.h"
#include "afm/features.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The canonical score b + w·x of a feature vector x[n] (see above). */
AFM_API float afm_score_features(const float *w, float b, const float *x, int n);

/* Scores every pose of the iterator it: out[i] = afm_score_features(w, b,
 * features of pose i, n_features), bit for bit, for i in [0, count). w holds
 * afm_pose_iter_layout(it)->n_features weights, all finite, and b is finite
 * (else AFM_EINVAL). nthreads <= 0 uses every core; the result does not
 * depend on it. Returns 0, AFM_EINVAL or AFM_ENOMEM. */
AFM_API int afm_score_poses(const afm_pose_iter_t *it, const float *w, float b, int nthreads, float *out);

/* Gives every pose of it with a joint in unseen space (afm_scene_unseen) or
 * outside the scene's grid the score AFM_POSE_UNSEEN_SCORE in scores[i],
 * i in [0, afm_pose_iter_count(it)), as the affordance map and
 * afm_evaluate do: no skeleton stands against space the camera never saw.
 * A scene without unseen space changes nothing. *dropped (may be NULL)
 * receives how many poses it set. Returns 0 or AFM_EINVAL. */
AFM_API int afm_score_drop_unseen(const afm_pose_iter_t *it, float *scores, size_t *dropped);

/* Which implementation afm_score_poses uses on this CPU: "avx512", "avx2"
 * or "portable" (all give the same bits). The environment variable
 * AFM_SCORE_ENGINE=avx2 or =portable, read once, picks a lesser one. */
AFM_API const char *afm_score_engine(void);

#ifdef __cplusplus
}
#endif

#endif /* AFM_SCORE_H */
