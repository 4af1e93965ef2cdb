// Expanding region labels into positive poses (thesis §3.3.2: "all skeletons
// with hips and feet inside the marked boundaries are filtered out as the
// positive examples"). Only torso positions from which a hip joint can reach
// a label's hips region are tried: a room has ~2 M poses per affordance, a
// seat's neighbourhood a few ten thousand.
#include "labels/labels_impl.h"

#include "common/internal.h"
#include "features/pose_iter_impl.h"
#include "features/unseen_poses.h"
#include "scene/scene_impl.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

using afm::fail;

namespace {

struct IterDeleter {
    void operator()(afm_pose_iter_t *it) const { afm_pose_iter_destroy(it); }
};

// Horizontal reach of the hip joints from the torso, metres.
double hip_reach(const afm_skeleton_t &sk) {
    double r = 0;
    for (int j : {AFM_JOINT_LEFT_HIP, AFM_JOINT_RIGHT_HIP})
        r = std::max(r, std::hypot(static_cast<double>(sk.joints[j][0]), static_cast<double>(sk.joints[j][1])));
    return r;
}

// The iterator columns [lo, hi] along axis a whose centres lie within
// [vlo, vhi]; lo > hi when there are none.
void column_range(const afm_scene &s, int first, int n, int a, double vlo, double vhi, int &lo, int &hi) {
    const double r = s.info.resolution, o = s.info.origin[a];
    lo = std::max(0, static_cast<int>(std::ceil((vlo - o) / r - 0.5)) - first);
    hi = std::min(n - 1, static_cast<int>(std::floor((vhi - o) / r - 0.5)) - first);
}

std::vector<uint64_t> positives_of(const afm_scene &s, const afm_pose_iter_t *it, const afm_skeleton_t &sk,
                                   const std::vector<const afm_region_label_t *> &labels) {
    int dims[4], first[3];
    afm_pose_iter_dims(it, dims, first);
    const double reach = hip_reach(sk) + s.info.resolution;
    std::vector<uint64_t> hits;
    for (const afm_region_label_t *l : labels) {
        const double half = std::hypot(l->hips.length, l->hips.width) / 2 + reach;
        int x0, x1, y0, y1;
        column_range(s, first[0], dims[0], 0, l->hips.cx - half, l->hips.cx + half, x0, x1);
        column_range(s, first[1], dims[1], 1, l->hips.cy - half, l->hips.cy + half, y0, y1);
        for (int iy = y0; iy <= y1; ++iy)
            for (int ix = x0; ix <= x1; ++ix)
                for (int iz = 0; iz < dims[2]; ++iz)
                    for (int t = 0; t < dims[3]; ++t) {
                        const uint64_t idx =
                            ((static_cast<uint64_t>(iy) * dims[0] + ix) * dims[2] + iz) * dims[3] + t;
                        afm_pose_t pose;
                        afm_pose_iter_get(it, idx, &pose, nullptr);
                        if (afm_label_accepts(l, &s, &sk, &pose) == 1)
                            hits.push_back(idx);
                    }
    }
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    return hits;
}

// afm_labels_set_poses and _set_ignored: checks, then copies into the set's
// member `which`.
int set_pose_list(afm_labels_t *labels, const char *affordance, const afm_pose_t *poses, size_t n, const char *fn,
                  std::vector<afm_pose_t> afm_labels::PoseSet::*which) {
    return afm::guard([&] {
        if (!labels || !affordance || !affordance[0] || (!poses && n > 0))
            fail(AFM_EINVAL, "%s: NULL argument or empty affordance", fn);
        if (std::strlen(affordance) >= AFM_LABEL_NAME_MAX)
            fail(AFM_EINVAL, "%s: affordance name longer than %d bytes", fn, AFM_LABEL_NAME_MAX - 1);
        for (size_t i = 0; i < n; ++i)
            if (!std::isfinite(poses[i].x) || !std::isfinite(poses[i].y) || !std::isfinite(poses[i].z) ||
                !std::isfinite(poses[i].theta))
                fail(AFM_EINVAL, "%s: pose %zu is not finite", fn, i);
        (labels->get(affordance).*which).assign(poses, poses + n);
    });
}

} // namespace

extern "C" {

int afm_labels_expand(afm_labels_t *labels, const afm_scene_t *scene, const afm_skeleton_t *sk, int n_sk,
                      const afm_pose_grid_t *g) {
    return afm::guard([&] {
        if (!labels || !scene || (!sk && n_sk > 0) || n_sk < 0)
            fail(AFM_EINVAL, "afm_labels_expand: NULL argument or negative skeleton count");
        // Compute everything first: a failure leaves the labels as they were.
        std::vector<afm_labels::PoseSet> out;
        for (int i = 0; i < n_sk; ++i) {
            const std::string name(sk[i].name, strnlen(sk[i].name, sizeof sk[i].name));
            std::vector<const afm_region_label_t *> mine, dont_care;
            for (const afm_region_label_t &l : labels->regions)
                if (name == l.affordance)
                    (l.dont_care ? dont_care : mine).push_back(&l);
            std::unique_ptr<afm_pose_iter_t, IterDeleter> it(afm_pose_iter_create(scene, &sk[i], nullptr, g));
            if (!it)
                fail(AFM_EINVAL, "afm_labels_expand: %s", afm_error_detail());
            afm_labels::PoseSet set{name, {}, {}};
            const std::vector<uint64_t> pos = positives_of(*scene, it.get(), sk[i], mine);
            for (uint64_t idx : pos) {
                afm_pose_t p;
                afm_pose_iter_get(it.get(), idx, &p, nullptr);
                // A place the view never saw is neither right nor wrong for a
                // map of that view (afm_scene_unseen): don't care.
                (afm::features::pose_seen(*it, idx) ? set.poses : set.ignored).push_back(p);
            }
            // Poses a positive label accepts stay positive.
            for (uint64_t idx : positives_of(*scene, it.get(), sk[i], dont_care))
                if (!std::binary_search(pos.begin(), pos.end(), idx)) {
                    afm_pose_t p;
                    afm_pose_iter_get(it.get(), idx, &p, nullptr);
                    set.ignored.push_back(p);
                }
            afm::log(AFM_LOG_INFO, "labels: %s: %zu region labels, %zu positive poses, %zu ignored", name.c_str(),
                     mine.size() + dont_care.size(), set.poses.size(), set.ignored.size());
            out.push_back(std::move(set));
        }
        for (afm_labels::PoseSet &set : out) {
            afm_labels::PoseSet &to = labels->get(set.affordance);
            to.poses = std::move(set.poses);
            to.ignored = std::move(set.ignored);
        }
    });
}

int afm_labels_poses(const afm_labels_t *labels, const char *affordance, const afm_pose_t **poses, size_t *n) {
    if (!labels || !affordance || !poses || !n)
        return AFM_EINVAL;
    const afm_labels::PoseSet *s = labels->find(affordance);
    *poses = s && !s->poses.empty() ? s->poses.data() : nullptr;
    *n = s ? s->poses.size() : 0;
    return AFM_OK;
}

int afm_labels_ignored(const afm_labels_t *labels, const char *affordance, const afm_pose_t **poses, size_t *n) {
    if (!labels || !affordance || !poses || !n)
        return AFM_EINVAL;
    const afm_labels::PoseSet *s = labels->find(affordance);
    *poses = s && !s->ignored.empty() ? s->ignored.data() : nullptr;
    *n = s ? s->ignored.size() : 0;
    return AFM_OK;
}

int afm_labels_set_poses(afm_labels_t *labels, const char *affordance, const afm_pose_t *poses, size_t n) {
    return set_pose_list(labels, affordance, poses, n, "afm_labels_set_poses", &afm_labels::PoseSet::poses);
}

int afm_labels_set_ignored(afm_labels_t *labels, const char *affordance, const afm_pose_t *poses, size_t n) {
    return set_pose_list(labels, affordance, poses, n, "afm_labels_set_ignored", &afm_labels::PoseSet::ignored);
}

size_t afm_labels_affordance_count(const afm_labels_t *labels) { return labels ? labels->pose_sets.size() : 0; }

const char *afm_labels_affordance(const afm_labels_t *labels, size_t i) {
    return labels && i < labels->pose_sets.size() ? labels->pose_sets[i].affordance.c_str() : nullptr;
}

} // extern "C"
