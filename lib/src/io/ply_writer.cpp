// PLY writer: vertex x, y, z (float), nx, ny, nz when the cloud has normals
// and label (uint) when it has labels, in ascii, binary_little_endian or
// binary_big_endian.
#include "common/internal.h"
#include "io/cloud_impl.h"
#include "io/cursor.h"
#include "io/text_format.h"

namespace afm {
namespace io {

std::string write_ply(const afm_cloud &c, afm_format_t fmt) {
    const char *enc = fmt == AFM_FORMAT_PLY_ASCII       ? "ascii"
                      : fmt == AFM_FORMAT_PLY_BINARY_LE ? "binary_little_endian"
                      : fmt == AFM_FORMAT_PLY_BINARY_BE ? "binary_big_endian"
                                                        : nullptr;
    if (!enc)
        fail(AFM_EINVAL, "write_ply: format %d is not a PLY format", static_cast<int>(fmt));
    const size_t n = c.xyz.size() / 3;
    const bool normals = !c.normals.empty(), labels = !c.labels.empty();
    std::string out = format("ply\nformat %s 1.0\ncomment written by afm %s\nelement vertex %zu\n"
                             "property float x\nproperty float y\nproperty float z\n",
                             enc, afm_version(), n);
    if (normals)
        out += "property float nx\nproperty float ny\nproperty float nz\n";
    if (labels)
        out += "property uint label\n";
    out += "end_header\n";

    const size_t per = normals ? 6 : 3;
    if (fmt == AFM_FORMAT_PLY_ASCII) {
        out.reserve(out.size() + n * per * 12);
        for (size_t i = 0; i < n; ++i) {
            for (size_t k = 0; k < per; ++k) {
                if (k)
                    out += ' ';
                append_float(out, k < 3 ? c.xyz[3 * i + k] : c.normals[3 * i + k - 3]);
            }
            if (labels)
                out += ' ' + std::to_string(c.labels[i]);
            out += '\n';
        }
    } else {
        const Endian e = fmt == AFM_FORMAT_PLY_BINARY_LE ? Endian::little : Endian::big;
        out.reserve(out.size() + n * (per + (labels ? 1 : 0)) * 4);
        for (size_t i = 0; i < n; ++i) {
            for (size_t k = 0; k < per; ++k)
                store_scalar<float>(out, k < 3 ? c.xyz[3 * i + k] : c.normals[3 * i + k - 3], e);
            if (labels)
                store_scalar<uint32_t>(out, c.labels[i], e);
        }
    }
    return out;
}

} // namespace io
} // namespace afm
