// From CAD-60's camera frame to afm's: metres, z up (the vertical measured
// from the data), and the floor under each recorded person.
#ifndef AFM_TOOLS_SKELETONS_FRAME_H
#define AFM_TOOLS_SKELETONS_FRAME_H

#include "cad60.h"

#include <vector>

namespace frame {

// Height of OpenNI's foot joint above the floor, metres. The joint sits at
// the ankle; the floor-to-ankle height is about 0.039 of stature (Drillis &
// Contini 1966), 0.066 m for 1.70 m. With 0.07 the seated CAD-60 people's hip
// joints come out 0.40-0.46 m above the floor, i.e. a seat of usual height.
const double kFootAboveFloor = 0.07;

// The world's up direction in the level frame (below), found from the tilt
// of standing people: a = tan(pitch) (up leans away from the camera: the
// camera looks up), b = tan(roll) (up leans toward the camera's +x).
struct Up {
    double a = 0, b = 0;
    double observed_a = 0, observed_b = 0; // sum of l_x^2, l_y^2: how well each was seen
    size_t frames = 0;
};


// A skeleton in a z-up frame, metres, in afm_joint_t order.
struct World {
    float p[AFM_JOINT_COUNT][3];
};

// Least-squares up direction from standing frames (in the level frame). Each frame gives one equation: the tilt of feet-to-neck along the
// person's left-right axis l, (neck - feet)/|.|·l = a l_x + b l_y. Sideways
// tilt is used, not the whole body axis, because people at a counter or a
// whiteboard lean forward. A small ridge keeps a direction no frame observes
// (e.g. roll, when everyone faces across the image) at zero.
Up estimate_up(const std::vector<World> &standing);

// Rotates level-frame points so that the up direction becomes +z.
struct Leveller {
    explicit Leveller(const Up &up);
    World apply(const World &level) const;
    double r[3][3];
};

// A recorded frame in the level frame: OpenNI (x, y up, z away) in
// millimetres becomes X away from the camera, Y = camera x, Z = camera y, in
// metres. A cyclic permutation, so it keeps the handedness of the recording
// (docs/skeletons.md checks it against the data: seated people's knees come
// out in front of them).
World level(const cad60::Frame &f);

// The floor under a run of frames of one person: the median height of the
// lower foot, minus kFootAboveFloor. A median over a block because the foot
// joints of seated people are often occluded (desk, couch) and jump around.
// lower_foot holds min(left foot z, right foot z) of each frame of the block.
double floor_z(std::vector<float> lower_foot);

} // namespace frame

#endif
