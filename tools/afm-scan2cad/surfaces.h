// Geometry of furniture measured on labelled points: horizontal surfaces,
// their extent as oriented rectangles, and distances to them. Shared by
// both of afm-scan2cad's sources (a Scan2CAD annotation on a labelled mesh,
// furniture.cpp; object instances on a labelled cloud, objects.cpp).
#ifndef AFM_TOOLS_SCAN2CAD_SURFACES_H
#define AFM_TOOLS_SCAN2CAD_SURFACES_H

#include <vector>

namespace scan2cad {

constexpr double kPi = 3.14159265358979323846;

struct Sample {
    double x, y, z;
    bool horizontal; // a mesh face's normal within ~25 degrees of vertical; true for bare points
};

// A horizontal oriented rectangle in the map frame (afm_region_t without
// the height band): `length` along yaw, `width` across it.
struct Rect {
    double cx = 0, cy = 0, length = 0, width = 0, yaw = 0;
};

// a in (-pi, pi].
double wrap(double a);

// The q-quantile of v (v is reordered; v must not be empty).
double quantile(std::vector<double> &v, double q);

// Which layer dominant_surface picks: the peak; or the highest (a table's
// top over the shelf under it) or lowest (a seat under its armrests) bin
// holding at least `share` of the peak's count.
enum class Layer { peak, highest, lowest };

// The dominant horizontal surface among pts between zlo and zhi: the chosen
// bin of a 1 cm histogram of the horizontal samples' heights (smoothed
// 1-2-1), refined to the median height within 3 cm of it. False when no
// horizontal sample lies in the band.
bool dominant_surface(const std::vector<Sample> &pts, double zlo, double zhi, double &z, Layer layer = Layer::peak,
                      double share = 0.5);

// The horizontal samples within 3 cm of height z.
std::vector<Sample> surface_at(const std::vector<Sample> &pts, double z);

// The rectangle along yaw holding the 2nd to 98th percentiles of pts (a
// percentile ignores stray samples).
Rect extent_along(const std::vector<Sample> &pts, double yaw);

// The smallest such rectangle over headings in 1 degree steps, turned so
// that `length` is the longer side (yaw in (-90, 90] degrees).
Rect min_area_rect(const std::vector<Sample> &pts);

// The point of r nearest to (x, y) (itself when inside), and the distance.
double nearest_on_rect(const Rect &r, double x, double y, double &nx, double &ny);

// The heading from (x, y) towards r: to its nearest point from outside,
// along the inward normal of its nearest edge from inside.
double heading_to_rect(const Rect &r, double x, double y);

// Whether (x, y) lies inside r.
bool inside_rect(const Rect &r, double x, double y);

// r grown by d on every side (shrunk for d < 0).
Rect grown(const Rect &r, double d);

} // namespace scan2cad

#endif
