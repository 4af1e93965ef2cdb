// Which rooms validate, shared by afm-eval (per fold) and afm-train (once):
// rooms are grouped (the scans of one real room share a parent directory),
// and every K-th training group validates. A room given as "train only"
// (--train-also) never validates or tests and belongs to no group.
#ifndef AFM_TOOLS_COMMON_VALIDATION_SPLIT_H
#define AFM_TOOLS_COMMON_VALIDATION_SPLIT_H

#include "room_dirs.h"

#include "afm/afm.h"

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace afm_tools {

// Numbers the groups of rooms (anything with .dir, .group, .train_only):
// each room its own, in order; with by_parent, one per distinct parent
// directory, in order of first appearance. Returns their number.
template <class Room> int assign_groups(std::vector<Room> &rooms, bool by_parent) {
    std::vector<std::string> parents;
    int n = 0;
    for (Room &r : rooms) {
        if (r.train_only)
            continue;
        if (!by_parent) {
            r.group = n++;
            continue;
        }
        const std::string p = parent_of(r.dir);
        const auto it = std::find(parents.begin(), parents.end(), p);
        r.group = static_cast<int>(it - parents.begin());
        if (it == parents.end())
            parents.push_back(p), ++n;
    }
    return n;
}

// Whether any room of each group has an expanded positive pose of `name`
// (rooms with .labels as well).
template <class Room> std::map<int, bool> groups_with_positives(const std::vector<Room> &rooms, const std::string &name) {
    std::map<int, bool> has;
    for (const Room &r : rooms) {
        if (r.train_only)
            continue;
        const afm_pose_t *poses = nullptr;
        size_t n = 0;
        const bool pos = afm_labels_poses(r.labels, name.c_str(), &poses, &n) == AFM_OK && n > 0;
        has[r.group] = has[r.group] || pos;
    }
    return has;
}

// Every valid_every-th of the training groups (ascending) validates. With
// `stratified` the count runs separately over the groups that hold
// positives (`has`) and over those that do not, and when two or more
// training groups hold positives but the count picked none of them, the
// last of them validates: a few real rooms, of which only some have, say,
// a sofa, would otherwise leave an affordance's validation rooms without a
// positive to choose C, the iteration or the threshold by.
inline std::set<int> validating_groups(const std::set<int> &training, const std::map<int, bool> &has, int valid_every,
                                       bool stratified) {
    std::set<int> validates;
    int seen[2] = {0, 0};
    int last_positive = -1;
    for (int g : training) {
        const auto it = has.find(g);
        const int k = stratified && it != has.end() && it->second ? 1 : 0;
        if (++seen[k] % valid_every == 0)
            validates.insert(g);
        if (k == 1)
            last_positive = g;
    }
    if (stratified && seen[1] >= 2 && seen[1] < valid_every)
        validates.insert(last_positive);
    return validates;
}

} // namespace afm_tools

#endif
