// What the library's pixels share below the pictures: PNG output and the
// colour of each affordance. The map's files (map/: a likelihood PNG, the
// coloured skeletons of afm_map_save_ply) and every picture (render/) use
// these, so they live under both (docs/architecture.md, the modules).
#ifndef AFM_SRC_IMAGE_IMAGE_H
#define AFM_SRC_IMAGE_IMAGE_H

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>

namespace afm {
namespace image {

// The colour of an affordance in every picture and coloured file (BGR): by
// name for the thesis's three, else from a palette by index.
cv::Scalar affordance_colour(const std::string &name, size_t index);

// Encodes img as PNG and writes it atomically. Throws Error(AFM_EIO).
void write_png(const cv::Mat &img, const std::string &path);

} // namespace image
} // namespace afm

#endif
