// PNG output and the affordance colours (image/image.h).
#include "image/image.h"

#include "common/file_io.h"
#include "common/internal.h"

#include <opencv2/imgcodecs.hpp>

#include <vector>

namespace afm {
namespace image {

cv::Scalar affordance_colour(const std::string &name, size_t index) {
    if (name == "sitting-relaxing")
        return cv::Scalar(200, 90, 20); // BGR: blue
    if (name == "sitting-working")
        return cv::Scalar(40, 40, 220); // red
    if (name == "standing-working")
        return cv::Scalar(40, 160, 40); // green
    static const cv::Scalar palette[] = {{160, 40, 160}, {20, 140, 220}, {140, 140, 20}, {90, 90, 90}};
    return palette[index % 4];
}

void write_png(const cv::Mat &img, const std::string &path) {
    std::vector<uchar> buf;
    if (!cv::imencode(".png", img, buf))
        fail(AFM_EIO, "%s: PNG encoding failed", path.c_str());
    io::write_file_atomic(path, std::string(buf.begin(), buf.end()));
}

} // namespace image
} // namespace afm
