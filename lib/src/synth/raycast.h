// Ray casting against the room's primitives: exact ray–box and ray–cylinder
// intersection under a bounding-volume hierarchy (median split on the
// longest axis), so a frame of 20 000 rays over a few hundred primitives
// takes milliseconds.
#ifndef AFM_SRC_SYNTH_RAYCAST_H
#define AFM_SRC_SYNTH_RAYCAST_H

#include "afm/synth.h"

#include <array>
#include <vector>

namespace afm {
namespace synth {

struct Hit {
    double t;  // ray parameter of the hit
    int prim;  // index of the primitive hit
};

class Bvh {
  public:
    explicit Bvh(const std::vector<afm_synth_prim_t> &prims);
    // The nearest hit of o + t·d with t in (tmin, tmax), or false.
    bool cast(const double o[3], const double d[3], double tmin, double tmax, Hit &hit) const;

  private:
    struct Node {
        float lo[3], hi[3];
        int left, right; // children; a leaf has left = -1 and holds [first, first + count)
        int first, count;
    };
    int build(int first, int count);
    const std::vector<afm_synth_prim_t> &prims_;
    std::vector<int> order_;
    std::vector<Node> nodes_;
    std::vector<std::array<double, 6>> boxes_; // per primitive: lo, hi
};

// Ray parameter where o + t·d enters primitive p, within (tmin, tmax), or a
// negative value when it misses.
double intersect(const afm_synth_prim_t &p, const double o[3], const double d[3], double tmin, double tmax);

} // namespace synth
} // namespace afm

#endif
