// The public afm_cloud_* API: construction, accessors, loading with format
// detection, saving. Every entry point runs inside afm::guard so no
// exception crosses the C boundary.
#include "common/internal.h"
#include "io/cloud_impl.h"

#include <cmath>
#include <cstring>
#include <memory>

namespace afm {
namespace io {
namespace {

bool starts_with(const Source &s, const char *magic) {
    size_t n = std::strlen(magic);
    return s.size >= n && std::memcmp(s.data, magic, n) == 0;
}

bool ends_with_ci(const std::string &s, const char *ext) {
    size_t n = std::strlen(ext);
    if (s.size() < n)
        return false;
    for (size_t i = 0; i < n; ++i) {
        char c = s[s.size() - n + i];
        if (c >= 'A' && c <= 'Z')
            c = static_cast<char>(c - 'A' + 'a');
        if (c != ext[i])
            return false;
    }
    return true;
}

// Reader families; the PLY, PCD and OctoMap values of afm_format_t each pick
// one, and the file's header then says its encoding.
enum class Family { ply, pcd, octomap };

// Magic bytes first (they cannot lie about the reader), then the extension.
Family detect(const Source &s, afm_format_t fmt) {
    switch (fmt) {
    case AFM_FORMAT_PLY_ASCII:
    case AFM_FORMAT_PLY_BINARY_LE:
    case AFM_FORMAT_PLY_BINARY_BE: return Family::ply;
    case AFM_FORMAT_PCD_ASCII:
    case AFM_FORMAT_PCD_BINARY:
    case AFM_FORMAT_PCD_BINARY_COMPRESSED: return Family::pcd;
    case AFM_FORMAT_OCTOMAP_BT:
    case AFM_FORMAT_OCTOMAP_OT: return Family::octomap;
    case AFM_FORMAT_AUTO: break;
    default: fail(AFM_EINVAL, "%s: unknown format value %d", s.name.c_str(), static_cast<int>(fmt));
    }
    if (starts_with(s, "ply\n") || starts_with(s, "ply\r\n"))
        return Family::ply;
    if (starts_with(s, "# .PCD") || starts_with(s, "VERSION") || starts_with(s, "FIELDS"))
        return Family::pcd;
    if (starts_with(s, "# Octomap OcTree"))
        return Family::octomap;
    if (ends_with_ci(s.name, ".ply"))
        return Family::ply;
    if (ends_with_ci(s.name, ".pcd"))
        return Family::pcd;
    if (ends_with_ci(s.name, ".bt") || ends_with_ci(s.name, ".ot"))
        return Family::octomap;
    fail(AFM_EFORMAT, "%s: not a PLY, PCD or OctoMap file (no known magic bytes or extension)", s.name.c_str());
}

void check_params(const afm_load_params_t &p, const std::string &name) {
    if (!(p.mesh_sample_spacing > 0 && p.mesh_sample_spacing <= 1))
        fail(AFM_EINVAL, "%s: mesh_sample_spacing %g is not in (0, 1] m", name.c_str(), p.mesh_sample_spacing);
    if (p.max_points == 0)
        fail(AFM_EINVAL, "%s: max_points is 0", name.c_str());
    const size_t n = strnlen(p.label_property, sizeof p.label_property);
    if (n == 0 || n == sizeof p.label_property)
        fail(AFM_EINVAL, "%s: label_property is empty or not NUL-terminated", name.c_str());
}

// Parses src into a new cloud; the caller's *out is set only on success.
afm_cloud *load(const Source &src, afm_format_t fmt, const afm_load_params_t *params) {
    afm_load_params_t p;
    if (params)
        p = *params;
    else
        afm_load_params_default(&p);
    check_params(p, src.name);
    std::unique_ptr<afm_cloud> c(new afm_cloud);
    switch (detect(src, fmt)) {
    case Family::ply: read_ply(src, p, *c); break;
    case Family::pcd: read_pcd(src, p, *c); break;
    case Family::octomap: read_octomap(src, fmt, p, *c); break;
    }
    return c.release();
}

bool is_save_format(afm_format_t f) {
    return f == AFM_FORMAT_PLY_ASCII || f == AFM_FORMAT_PLY_BINARY_LE || f == AFM_FORMAT_PLY_BINARY_BE ||
           f == AFM_FORMAT_PCD_ASCII || f == AFM_FORMAT_PCD_BINARY || f == AFM_FORMAT_PCD_BINARY_COMPRESSED;
}

} // namespace
} // namespace io
} // namespace afm

using afm::fail;

extern "C" {

void afm_load_params_default(afm_load_params_t *p) {
    if (!p)
        return;
    p->mesh_sample_spacing = 0.02;
    p->max_points = 50000000;
    p->seed = 1;
    std::memset(p->label_property, 0, sizeof p->label_property);
    std::strcpy(p->label_property, "label");
}

afm_cloud_t *afm_cloud_create(const float *xyz, const float *normals, size_t n) {
    return afm::guard_ptr<afm_cloud_t>([&]() -> afm_cloud_t * {
        if (!xyz)
            fail(AFM_EINVAL, "afm_cloud_create: xyz is NULL");
        if (n == 0)
            fail(AFM_EINVAL, "afm_cloud_create: n is 0");
        if (n > SIZE_MAX / (3 * sizeof(float)))
            fail(AFM_EINVAL, "afm_cloud_create: n = %zu is too large", n);
        for (size_t i = 0; i < 3 * n; ++i)
            if (!std::isfinite(xyz[i]))
                fail(AFM_EINVAL, "afm_cloud_create: point %zu has a non-finite coordinate", i / 3);
        if (normals)
            for (size_t i = 0; i < n; ++i) {
                const float *v = normals + 3 * i;
                if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
                    fail(AFM_EINVAL, "afm_cloud_create: normal %zu is not finite", i);
                if (v[0] == 0 && v[1] == 0 && v[2] == 0)
                    fail(AFM_EINVAL, "afm_cloud_create: normal %zu is zero", i);
            }
        std::unique_ptr<afm_cloud> c(new afm_cloud);
        c->xyz.assign(xyz, xyz + 3 * n);
        if (normals)
            c->normals.assign(normals, normals + 3 * n);
        return c.release();
    });
}

void afm_cloud_destroy(afm_cloud_t *cloud) { delete cloud; }

size_t afm_cloud_size(const afm_cloud_t *cloud) { return cloud ? cloud->xyz.size() / 3 : 0; }

const float *afm_cloud_points(const afm_cloud_t *cloud) {
    return cloud && !cloud->xyz.empty() ? cloud->xyz.data() : nullptr;
}

const float *afm_cloud_normals(const afm_cloud_t *cloud) {
    return cloud && !cloud->normals.empty() ? cloud->normals.data() : nullptr;
}

const uint32_t *afm_cloud_labels(const afm_cloud_t *cloud) {
    return cloud && !cloud->labels.empty() ? cloud->labels.data() : nullptr;
}

int afm_cloud_set_labels(afm_cloud_t *cloud, const uint32_t *labels, size_t n) {
    return afm::guard([&] {
        if (!cloud)
            fail(AFM_EINVAL, "afm_cloud_set_labels: cloud is NULL");
        if (!labels && n == 0) {
            std::vector<uint32_t>().swap(cloud->labels);
            return;
        }
        if (!labels)
            fail(AFM_EINVAL, "afm_cloud_set_labels: labels is NULL but n = %zu", n);
        if (n != cloud->xyz.size() / 3)
            fail(AFM_EINVAL, "afm_cloud_set_labels: %zu labels for %zu points", n, cloud->xyz.size() / 3);
        cloud->labels.assign(labels, labels + n);
    });
}

int afm_cloud_set_sensor_origin(afm_cloud_t *cloud, const double origin[3]) {
    return afm::guard([&] {
        if (!cloud || !origin)
            fail(AFM_EINVAL, "afm_cloud_set_sensor_origin: NULL argument");
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(origin[k]))
                fail(AFM_EINVAL, "afm_cloud_set_sensor_origin: origin[%d] is not finite", k);
        for (int k = 0; k < 3; ++k)
            cloud->origin[k] = origin[k];
        cloud->has_origin = true;
    });
}

int afm_cloud_sensor_origin(const afm_cloud_t *cloud, double origin[3]) {
    return afm::guard([&] {
        if (!cloud || !origin)
            fail(AFM_EINVAL, "afm_cloud_sensor_origin: NULL argument");
        if (!cloud->has_origin)
            fail(AFM_ENOTFOUND, "afm_cloud_sensor_origin: the cloud has no sensor origin");
        for (int k = 0; k < 3; ++k)
            origin[k] = cloud->origin[k];
    });
}

int afm_cloud_load_buffer(const void *data, size_t size, const char *name, afm_format_t format,
                          const afm_load_params_t *params, afm_cloud_t **out) {
    return afm::guard([&] {
        const char *nm = name ? name : "<buffer>";
        if (!out)
            fail(AFM_EINVAL, "%s: out is NULL", nm);
        if (!data && size > 0)
            fail(AFM_EINVAL, "%s: data is NULL", nm);
        static const uint8_t empty = 0;
        afm::io::Source src{data ? static_cast<const uint8_t *>(data) : &empty, size, nm};
        *out = afm::io::load(src, format, params);
    });
}

int afm_cloud_load(const char *path, afm_format_t format, const afm_load_params_t *params, afm_cloud_t **out) {
    return afm::guard([&] {
        if (!path || !out)
            fail(AFM_EINVAL, "afm_cloud_load: NULL argument");
        std::string bytes = afm::io::read_file(path);
        afm::io::Source src{reinterpret_cast<const uint8_t *>(bytes.data()), bytes.size(), path};
        *out = afm::io::load(src, format, params);
    });
}

int afm_cloud_save(const afm_cloud_t *cloud, const char *path, afm_format_t format) {
    return afm::guard([&] {
        if (!cloud || !path)
            fail(AFM_EINVAL, "afm_cloud_save: NULL argument");
        if (format == AFM_FORMAT_OCTOMAP_BT || format == AFM_FORMAT_OCTOMAP_OT)
            fail(AFM_EUNSUPPORTED, "%s: afm saves PLY and PCD only, not OctoMap", path);
        if (!afm::io::is_save_format(format))
            fail(AFM_EINVAL, "%s: format %d is not a PLY or PCD format to save", path, static_cast<int>(format));
        bool ply = format == AFM_FORMAT_PLY_ASCII || format == AFM_FORMAT_PLY_BINARY_LE ||
                   format == AFM_FORMAT_PLY_BINARY_BE;
        std::string bytes = ply ? afm::io::write_ply(*cloud, format) : afm::io::write_pcd(*cloud, format);
        afm::io::write_file_atomic(path, bytes);
    });
}

} // extern "C"
