// Turns a triangle mesh into points: uniform sampling by area with a fixed
// seed, each sample carrying its face's unit normal and, for a labelled
// mesh, its face's label.
#ifndef AFM_SRC_IO_MESH_SAMPLER_H
#define AFM_SRC_IO_MESH_SAMPLER_H

#include "io/cloud_impl.h"

#include <cstdint>
#include <string>
#include <vector>

namespace afm {
namespace io {

// Samples the triangles tri (3 vertex indices each, all < vertices.size()/3)
// of a mesh with vertices (3 doubles each; may hold non-finite values).
// Triangle t gets floor(e) or floor(e)+1 samples, e = area / spacing^2, the
// extra one with probability frac(e), so small triangles are sampled in
// proportion to their area too. Faces with a non-finite vertex or zero area
// are skipped. Throws AFM_ERANGE if more than p.max_points would result and
// AFM_EEMPTY if no sample results. Fills out.xyz and out.normals, and
// out.labels from tri_labels (one per triangle) when that is not empty.
void sample_mesh(const std::vector<double> &vertices, const std::vector<uint32_t> &tri, const afm_load_params_t &p,
                 const std::string &name, afm_cloud &out, const std::vector<uint32_t> &tri_labels = {});

// The label of a face from its vertices' labels: the most common one; among
// equally common labels, the one whose first occurrence comes first (for a
// triangle with three different labels, the first vertex's). A face votes
// because a sample inside it is nearer its vertices than anything else, and
// the first-vertex tie-break keeps the result independent of sorting.
// idx are the face's vertex indices (all < vlabels.size()), n > 0.
uint32_t face_label(const std::vector<uint32_t> &vlabels, const int64_t *idx, size_t n);

} // namespace io
} // namespace afm

#endif
