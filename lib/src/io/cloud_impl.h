// The cloud's internal representation and the readers' entry points.
#ifndef AFM_SRC_IO_CLOUD_IMPL_H
#define AFM_SRC_IO_CLOUD_IMPL_H

#include "common/file_io.h"
#include "afm/cloud.h"

#include <octomap/OcTree.h>

#include <cstdint>
#include <memory>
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

// OctoMap trees (octomap_io.cpp), for programs that keep one (afmd).
//
// A finest voxel's key packed into 64 bits, z << 32 | y << 16 | x: sorted
// packed keys list voxels z-major, then y, then x. Clouds made from trees
// list their voxels in this order, so that a cloud is a function of which
// voxels are occupied alone, however the tree was built or pruned.
inline uint64_t pack_key(unsigned x, unsigned y, unsigned z) {
    return (static_cast<uint64_t>(z) << 32) | (static_cast<uint64_t>(y) << 16) | x;
}
// The occupied finest voxels of a tree, packed and sorted. Throws
// Error(AFM_ERANGE) beyond max_points, Error(AFM_EEMPTY) when nothing is
// occupied.
std::vector<uint64_t> occupied_keys(const octomap::OcTree &tree, const std::string &name, uint64_t max_points);
// The cloud of the centres of sorted packed keys on an OctoMap grid of
// that resolution.
void cloud_from_keys(const std::vector<uint64_t> &keys, double resolution, afm_cloud &out);
// The two above: the occupied voxels of a tree as the cloud of their
// centres, in key order — exactly what reading the tree's .bt or .ot file
// gives.
void cloud_from_octree(const octomap::OcTree &tree, const std::string &name, uint64_t max_points, afm_cloud &out);
// A .bt or .ot (type OcTree) file's tree, validated before OctoMap reads a
// byte (its readers overrun on truncated input). Throws Error.
std::unique_ptr<octomap::OcTree> read_octree(const Source &src);

} // namespace io
} // namespace afm

#endif
