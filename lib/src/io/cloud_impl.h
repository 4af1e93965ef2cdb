// The cloud's internal representation and the readers' entry points.
#ifndef AFM_SRC_IO_CLOUD_IMPL_H
#define AFM_SRC_IO_CLOUD_IMPL_H

#include "common/file_io.h"
#include "afm/cloud.h"

#include <cstdint>
#include <string>
#include <vector>

struct afm_cloud {
    std::vector<float> xyz;     // 3 per point, metres
    std::vector<float> normals; // empty, or 3 per point (unit length)
    std::vector<uint32_t> labels; // empty, or 1 per point
    bool has_origin = false;
    double origin[3] = {0, 0, 0};
};

namespace afm {
namespace io {

// A byte range being parsed; name is the file name used in error messages.
struct Source {
    const uint8_t *data;
    size_t size;
    std::string name;
};

// Each reader fills `out` or throws afm::Error with a message that starts
// with the source's name. None of them returns a partial cloud.
void read_ply(const Source &src, const afm_load_params_t &p, afm_cloud &out);
void read_pcd(const Source &src, const afm_load_params_t &p, afm_cloud &out);
void read_octomap(const Source &src, afm_format_t fmt, const afm_load_params_t &p, afm_cloud &out);

// Writers return the file's bytes.
std::string write_ply(const afm_cloud &c, afm_format_t fmt);
std::string write_pcd(const afm_cloud &c, afm_format_t fmt);

} // namespace io
} // namespace afm

#endif
