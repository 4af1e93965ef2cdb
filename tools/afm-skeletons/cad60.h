// Reading CAD-60 skeleton recordings (format: ../../../shared/data/README.md,
// "cad60/"). Positions stay in the camera frame, in millimetres, exactly as
// recorded; frame.h turns them into afm's frame.
#ifndef AFM_TOOLS_SKELETONS_CAD60_H
#define AFM_TOOLS_SKELETONS_CAD60_H

#include "afm/body.h"

#include <string>
#include <vector>

namespace cad60 {

// One recorded skeleton: 15 joints in afm_joint_t order (which is CAD-60's),
// x y z in millimetres in the OpenNI camera frame (y up, z away).
struct Frame {
    float p[AFM_JOINT_COUNT][3];
};

// The activity groups the tool clusters, named after the templates they
// become (thesis §3.2.7.1, Fig. 3.3).
enum Group { SITTING_RELAXING = 0, SITTING_WORKING = 1, STANDING_WORKING = 2, GROUP_COUNT = 3 };
const char *group_name(int g);

struct Recording {
    std::string path;     // as opened, for messages
    std::string activity; // "a09", ... or "raw-0512174643"
    int person = 0;       // 1..4
    int group = 0;        // Group
    std::vector<Frame> frames;
    int dropped = 0;      // frames left out: untracked (zero or low-confidence) joints
    size_t floor_block = 30; // frames that share one floor estimate: a whole segment file
};

// Lists the recordings of the six activities in dir, sorted by file name so
// that the result never depends on directory order. include_raw adds the
// person1_raw_*.txt whole recordings. Throws std::runtime_error naming the
// directory or file (and line) on failure.
std::vector<Recording> read_dir(const std::string &dir, bool include_raw);

// Reads one segment file (30 or 31 frames) aNN_<activity>_<seg>_p<person>.txt.
void read_segment(const std::string &path, Recording &rec);

// Reads one person1_raw_<id>.txt file (one frame a line, 171 values).
void read_raw(const std::string &path, Recording &rec);

} // namespace cad60

#endif
