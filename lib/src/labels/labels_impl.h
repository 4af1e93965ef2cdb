// The labels' internal representation.
#ifndef AFM_SRC_LABELS_LABELS_IMPL_H
#define AFM_SRC_LABELS_LABELS_IMPL_H

#include "afm/labels.h"

#include <string>
#include <vector>

struct afm_labels {
    struct PoseSet {
        std::string affordance;
        std::vector<afm_pose_t> poses;   // pose-iterator order
        std::vector<afm_pose_t> ignored; // accepted by don't-care labels only, pose-iterator order
    };
    std::vector<afm_region_label_t> regions;
    std::vector<PoseSet> pose_sets;

    PoseSet *find(const std::string &affordance) {
        for (PoseSet &s : pose_sets)
            if (s.affordance == affordance)
                return &s;
        return nullptr;
    }
    const PoseSet *find(const std::string &affordance) const {
        return const_cast<afm_labels *>(this)->find(affordance);
    }
    PoseSet &get(const std::string &affordance) {
        if (PoseSet *s = find(affordance))
            return *s;
        pose_sets.push_back(PoseSet{affordance, {}, {}});
        return pose_sets.back();
    }
};

namespace afm {
namespace labels {

// Throws Error(AFM_EINVAL) naming the first bad field; `where` prefixes it.
void check_region_label(const afm_region_label_t &l, const std::string &where);

} // namespace labels
} // namespace afm

#endif
