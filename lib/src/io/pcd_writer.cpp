// PCD v0.7 writer: fields x y z [normal_x normal_y normal_z], all F 4, then
// label (U 4, as PCL's PointXYZL) when the cloud has labels; an unorganised
// cloud (HEIGHT 1), DATA ascii, binary or binary_compressed.
#include "common/internal.h"
#include "io/cloud_impl.h"
#include "io/cursor.h"
#include "io/text_format.h"

#include <lzf.h>

#include <limits>

namespace afm {
namespace io {
namespace {

std::string header(const afm_cloud &c, const char *data) {
    const size_t n = c.xyz.size() / 3;
    const bool nrm = !c.normals.empty(), lab = !c.labels.empty();
    std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
    h += nrm ? "FIELDS x y z normal_x normal_y normal_z" : "FIELDS x y z";
    h += lab ? " label\n" : "\n";
    h += nrm ? "SIZE 4 4 4 4 4 4" : "SIZE 4 4 4";
    h += lab ? " 4\n" : "\n";
    h += nrm ? "TYPE F F F F F F" : "TYPE F F F";
    h += lab ? " U\n" : "\n";
    h += nrm ? "COUNT 1 1 1 1 1 1" : "COUNT 1 1 1";
    h += lab ? " 1\n" : "\n";
    h += format("WIDTH %zu\nHEIGHT 1\nVIEWPOINT ", n);
    // The sensor origin goes into VIEWPOINT's translation, identity rotation.
    for (int k = 0; k < 3; ++k) {
        append_double(h, c.has_origin ? c.origin[k] : 0.0);
        h += ' ';
    }
    h += format("1 0 0 0\nPOINTS %zu\nDATA %s\n", n, data);
    return h;
}

float value(const afm_cloud &c, size_t i, size_t k) { return k < 3 ? c.xyz[3 * i + k] : c.normals[3 * i + k - 3]; }

} // namespace

std::string write_pcd(const afm_cloud &c, afm_format_t fmt) {
    const size_t n = c.xyz.size() / 3;
    const size_t nf = c.normals.empty() ? 3 : 6;
    const bool lab = !c.labels.empty();
    const size_t nbytes = (nf + (lab ? 1 : 0)) * 4; // per point
    std::string out;
    if (fmt == AFM_FORMAT_PCD_ASCII) {
        out = header(c, "ascii");
        out.reserve(out.size() + n * (nf + (lab ? 1 : 0)) * 12);
        for (size_t i = 0; i < n; ++i) {
            for (size_t k = 0; k < nf; ++k) {
                if (k)
                    out += ' ';
                append_float(out, value(c, i, k));
            }
            if (lab)
                out += ' ' + std::to_string(c.labels[i]);
            out += '\n';
        }
    } else if (fmt == AFM_FORMAT_PCD_BINARY) {
        out = header(c, "binary");
        out.reserve(out.size() + n * nbytes);
        for (size_t i = 0; i < n; ++i) {
            for (size_t k = 0; k < nf; ++k)
                store_scalar<float>(out, value(c, i, k), Endian::little);
            if (lab)
                store_scalar<uint32_t>(out, c.labels[i], Endian::little);
        }
    } else if (fmt == AFM_FORMAT_PCD_BINARY_COMPRESSED) {
        if (n * nbytes > std::numeric_limits<uint32_t>::max())
            fail(AFM_EUNSUPPORTED, "binary_compressed PCD holds at most 4 GiB of point data (%zu points)", n);
        // Structure of arrays: all x, then all y, ... (what PCL writes).
        std::string soa;
        soa.reserve(n * nbytes);
        for (size_t k = 0; k < nf; ++k)
            for (size_t i = 0; i < n; ++i)
                store_scalar<float>(soa, value(c, i, k), Endian::little);
        if (lab)
            for (size_t i = 0; i < n; ++i)
                store_scalar<uint32_t>(soa, c.labels[i], Endian::little);
        // Always compressed, even when LZF does not shrink the data: PCL's
        // reader has no "stored" mode, so that is the only form it reads.
        // LZF expands incompressible input by at most one byte in 32
        // (a literal run holds up to 32 bytes), hence the bound.
        std::string lz(soa.size() + soa.size() / 32 + 16, '\0');
        unsigned csize = 0;
        if (!soa.empty()) {
            csize = lzf_compress(soa.data(), static_cast<unsigned>(soa.size()), &lz[0],
                                 static_cast<unsigned>(lz.size()));
            if (csize == 0)
                fail(AFM_EINTERNAL, "LZF compression of %zu bytes failed", soa.size());
        }
        out = header(c, "binary_compressed");
        store_scalar<uint32_t>(out, csize, Endian::little);
        store_scalar<uint32_t>(out, static_cast<uint32_t>(soa.size()), Endian::little);
        out.append(lz.data(), csize);
    } else {
        fail(AFM_EINVAL, "write_pcd: format %d is not a PCD format", static_cast<int>(fmt));
    }
    return out;
}

} // namespace io
} // namespace afm
