// Streaming training data (dataset.h).
#include "learn/dataset.h"

#include "afm/score.h"
#include "features/pose_iter_impl.h"
#include "features/unseen_poses.h"
#include "common/internal.h"

#include <cstring>

namespace afm {
namespace learn {

Dataset::Dataset(const afm_skeleton_t &sk, const afm_pose_grid_t *g, const afm_feature_layout_t *l) : sk_(sk) {
    afm_pose_grid_default(&grid_);
    if (g)
        grid_ = *g;
    afm_feature_layout_default(&layout_);
    if (l)
        layout_ = *l;
}

Positives label_poses(const afm_labels_t *labels, const char *affordance, const afm_pose_iter_t *it,
                      const std::string &name) {
    Positives l;
    l.positive.assign(afm_pose_iter_count(it), 0);
    const afm_pose_t *p = nullptr;
    size_t n = 0;
    if (labels)
        afm_labels_poses(labels, affordance, &p, &n);
    for (size_t i = 0; i < n; ++i) {
        uint64_t idx;
        if (afm_pose_iter_index_of(it, &p[i], &idx) != AFM_OK)
            fail(AFM_EMISMATCH,
                 "%s: labelled pose (%.3f, %.3f, %.3f, %.4f) of %s is not on this pose grid (labels expanded "
                 "with another resolution, heading count, floor or seat levels?)",
                 name.c_str(), p[i].x, p[i].y, p[i].z, p[i].theta, affordance);
        l.positive[idx] = 1;
    }
    for (uint64_t i = 0; i < l.positive.size(); ++i)
        if (l.positive[i])
            l.positives.push_back(static_cast<uint32_t>(i));
    const afm_pose_t *q = nullptr;
    size_t nq = 0;
    if (labels)
        afm_labels_ignored(labels, affordance, &q, &nq);
    for (size_t i = 0; i < nq; ++i) {
        uint64_t idx;
        if (afm_pose_iter_index_of(it, &q[i], &idx) != AFM_OK || l.positive[idx])
            continue;
        if (l.ignore.empty())
            l.ignore.assign(l.positive.size(), 0);
        l.ignore[idx] = 1;
    }
    return l;
}

void Dataset::add(const afm_scene_t *scene, const afm_labels_t *labels, const std::string &name) {
    std::unique_ptr<afm_pose_iter_t, IterDeleter> it(afm_pose_iter_create(scene, &sk_, &layout_, &grid_));
    if (!it)
        fail(AFM_EINVAL, "%s: %s", name.c_str(), afm_error_detail());
    auto l = std::make_shared<Positives>(label_poses(labels, sk_.name, it.get(), name));
    scenes_.push_back(std::make_shared<SceneData>(name, scene, it.release(), std::move(l)));
}

uint64_t Dataset::poses() const {
    uint64_t n = 0;
    for (const auto &s : scenes_)
        n += s->count();
    return n;
}

uint64_t Dataset::positives() const {
    uint64_t n = 0;
    for (const auto &s : scenes_)
        n += s->positives.size();
    return n;
}

void Dataset::features(size_t s, uint64_t i, float *out) const {
    if (afm_pose_iter_get(scenes_[s]->it.get(), i, nullptr, out) != AFM_OK)
        fail(AFM_EINTERNAL, "dataset: pose %llu of scene %zu out of range", static_cast<unsigned long long>(i), s);
}

void Dataset::score(size_t s, const float *w, float b, float *out, int nthreads) const {
    if (scenes_[s]->count() == 0)
        return; // a room with no pose (a view of a wall): nothing to score, out may be NULL
    if (afm_score_poses(scenes_[s]->it.get(), w, b, nthreads, out) != AFM_OK)
        fail(AFM_EINTERNAL, "dataset: scoring failed: %s", afm_error_detail());
    // As the map does: a pose against unseen space is no candidate.
    features::drop_unseen(*scenes_[s]->it, out);
}

Dataset Dataset::subset(const std::vector<size_t> &which) const {
    Dataset d(sk_, &grid_, &layout_);
    for (size_t i : which)
        d.scenes_.push_back(scenes_.at(i));
    return d;
}

Dataset Dataset::with_layout(const afm_feature_layout_t &l) const {
    Dataset d(sk_, &grid_, &l);
    for (const auto &sd : scenes_) {
        afm_pose_iter_t *it = afm_pose_iter_create(sd->scene, &sk_, &l, &grid_);
        if (!it)
            fail(AFM_EMISMATCH, "%s: %s", sd->name.c_str(), afm_error_detail());
        d.scenes_.push_back(std::make_shared<SceneData>(sd->name, sd->scene, it, sd->labels));
    }
    return d;
}

} // namespace learn
} // namespace afm
