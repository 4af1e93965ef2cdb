// The thesis's protocol on one room's scores from C (afm/learn.h): which
// poses are positive, the counts of a room, and pooling counts. The same
// code as training sets and afm_evaluate use (dataset.h, metrics.h).
#include "afm/learn.h"

#include "common/internal.h"
#include "learn/dataset.h"
#include "learn/metrics.h"

#include <cmath>
#include <cstring>

using afm::fail;

extern "C" {

int afm_labels_pose_mask(const afm_labels_t *labels, const char *affordance, const afm_pose_iter_t *it,
                         uint8_t *positive, uint8_t *ignore) {
    return afm::guard([&] {
        if (!labels || !affordance || !it || !positive)
            fail(AFM_EINVAL, "afm_labels_pose_mask: NULL argument");
        const afm::learn::Positives l = afm::learn::label_poses(labels, affordance, it, "afm_labels_pose_mask");
        const size_t n = l.positive.size();
        std::memcpy(positive, l.positive.data(), n);
        if (ignore) {
            if (l.ignore.empty())
                std::memset(ignore, 0, n);
            else
                std::memcpy(ignore, l.ignore.data(), n);
        }
    });
}

int afm_eval_scores(const afm_pose_iter_t *it, const float *scores, const uint8_t *positive, const uint8_t *ignore,
                    float threshold, afm_eval_t *out) {
    return afm::guard([&] {
        if (!it || !out || (afm_pose_iter_count(it) > 0 && (!scores || !positive)))
            fail(AFM_EINVAL, "afm_eval_scores: NULL argument");
        int dims[4];
        afm_pose_iter_dims(it, dims, nullptr);
        *out = afm::learn::to_eval(afm::learn::evaluate(dims, scores, positive, threshold, M_PI / 6, ignore));
    });
}

void afm_eval_add(afm_eval_t *sum, const afm_eval_t *x) {
    if (!sum || !x)
        return;
    afm::learn::Counts c = afm::learn::from_eval(*sum);
    c += afm::learn::from_eval(*x);
    *sum = afm::learn::to_eval(c);
}

} // extern "C"
