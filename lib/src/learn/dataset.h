// Training data for one affordance: scenes, the pose grid of its skeleton on
// each, and which poses are positive. Features are never stored: they are
// computed when asked for (afm_pose_iter_get) and scores of every pose come
// from the scorer (afm_score_poses), so a whole benchmark set of rooms costs
// its scenes plus one byte per pose (thesis §5.5: streaming is what makes the
// S-SVM practical in memory).
#ifndef AFM_SRC_LEARN_DATASET_H
#define AFM_SRC_LEARN_DATASET_H

#include "afm/features.h"
#include "afm/labels.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace afm {
namespace learn {

struct IterDeleter {
    void operator()(afm_pose_iter_t *it) const { afm_pose_iter_destroy(it); }
};

// Which poses of a scene are positive; the pose grid's indices.
struct Positives {
    std::vector<uint8_t> positive;   // per pose index: 1 = positive
    std::vector<uint32_t> positives; // their indices, ascending
    std::vector<uint8_t> ignore;     // per pose index: 1 = don't care; empty when none is
};

// The Positives of the poses of it for `affordance` in labels (NULL:
// none). A positive pose off the grid throws Error(AFM_EMISMATCH) naming
// `name`; don't-care poses off it are skipped: they mark a place, and
// nothing is learned from them.
Positives label_poses(const afm_labels_t *labels, const char *affordance, const afm_pose_iter_t *it,
                      const std::string &name);

struct SceneData {
    SceneData(std::string n, const afm_scene_t *s, afm_pose_iter_t *i, std::shared_ptr<const Positives> l)
        : name(std::move(n)), scene(s), it(i), labels(std::move(l)), positive(labels->positive),
          positives(labels->positives) {}
    std::string name;
    const afm_scene_t *scene;                         // borrowed
    std::unique_ptr<afm_pose_iter_t, IterDeleter> it; // owned
    std::shared_ptr<const Positives> labels;          // shared by every layout's copy
    const std::vector<uint8_t> &positive;             // = labels->positive
    const std::vector<uint32_t> &positives;           // = labels->positives
    uint64_t count() const { return positive.size(); }
    // The don't-care mask for evaluate() (metrics.h), or NULL. Training
    // treats don't-care poses as negatives: they are few, and every
    // learner would need its own rule for them.
    const uint8_t *ignore() const { return labels->ignore.empty() ? nullptr : labels->ignore.data(); }
};

class Dataset {
  public:
    // Poses of skeleton sk on grid g (NULL for the defaults), features of
    // layout l (NULL for the default).
    Dataset(const afm_skeleton_t &sk, const afm_pose_grid_t *g, const afm_feature_layout_t *l);

    // Adds a scene (borrowed: it must outlive the dataset) whose positives
    // are the expanded poses of labels for this skeleton's affordance. Poses
    // not on the grid are an error (labels expanded on another grid).
    void add(const afm_scene_t *scene, const afm_labels_t *labels, const std::string &name);

    size_t size() const { return scenes_.size(); }
    const SceneData &scene(size_t i) const { return *scenes_[i]; }
    const afm_skeleton_t &skeleton() const { return sk_; }
    const afm_feature_layout_t &layout() const { return layout_; }
    int dims() const { return layout_.n_features; }
    uint64_t poses() const;
    uint64_t positives() const;

    // Features of pose i of scene s into out[dims()].
    void features(size_t s, uint64_t i, float *out) const;
    // Scores w·x + b of every pose of scene s into out[scene(s).count()].
    void score(size_t s, const float *w, float b, float *out, int nthreads = 0) const;

    // The scenes with the given indices, sharing their data (for folds and
    // validation splits).
    Dataset subset(const std::vector<size_t> &which) const;

    // The same scenes and positives with features of layout l (new
    // iterators; the labels are shared).
    Dataset with_layout(const afm_feature_layout_t &l) const;

  private:
    afm_skeleton_t sk_{};
    afm_pose_grid_t grid_{};
    afm_feature_layout_t layout_{};
    std::vector<std::shared_ptr<const SceneData>> scenes_;
};

} // namespace learn
} // namespace afm

#endif
