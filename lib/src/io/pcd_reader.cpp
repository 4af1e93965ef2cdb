// PCD reader: header versions 0.5-0.7, DATA ascii, binary and
// binary_compressed (LZF). Format: PCL, "The PCD (Point Cloud Data) file
// format" (pointclouds.org/documentation/tutorials/pcd_file_format.html),
// and PCL's pcd_io.cpp for what the documentation leaves open.
#include "io/cursor.h"
#include "io/point_builder.h"

#include <lzf.h>

#include <cmath>

namespace afm {
namespace io {
namespace {

struct PcdField {
    std::string name;
    size_t size = 4;  // bytes per value
    char type = 'F';  // F, I or U
    uint64_t count = 1;
    size_t offset = 0; // within a point (binary)
};

enum class PcdData { ascii, binary, binary_compressed };

struct PcdHeader {
    std::vector<PcdField> fields;
    uint64_t width = 0, height = 1, points = 0;
    bool have_points = false, have_width = false;
    double viewpoint[7] = {0, 0, 0, 1, 0, 0, 0};
    PcdData data = PcdData::ascii;
    size_t point_size = 0;
    size_t body_offset = 0;
    size_t lines = 0;
};

PcdHeader parse_header(const Source &src, const afm_load_params_t &p) {
    const char *name = src.name.c_str();
    PcdHeader h;
    LineReader lr(src);
    std::string_view line;
    std::vector<std::string_view> tok;
    bool have_fields = false, have_data = false;
    while (!have_data) {
        if (!lr.next(line))
            fail(AFM_EFORMAT, "%s: the PCD header has no DATA line", name);
        const size_t ln = lr.line_no();
        split(line, tok);
        if (tok.empty() || tok[0][0] == '#')
            continue;
        const std::string_view kw = tok[0];
        const size_t nv = tok.size() - 1;
        auto need_fields = [&]() {
            if (!have_fields)
                fail(AFM_EFORMAT, "%s: line %zu: %s before FIELDS", name, ln, excerpt(kw).c_str());
            if (nv != h.fields.size())
                fail(AFM_EFORMAT, "%s: line %zu: %s has %zu values but FIELDS has %zu", name, ln,
                     excerpt(kw).c_str(), nv, h.fields.size());
        };
        auto one_uint = [&](uint64_t &v) {
            if (nv != 1 || !parse_uint(tok[1], v))
                fail(AFM_EFORMAT, "%s: line %zu: %s needs one non-negative integer", name, ln, excerpt(kw).c_str());
        };
        if (kw == "VERSION") {
            continue; // 0.5-0.7 differ only in which lines are present
        } else if (kw == "FIELDS" || kw == "COLUMNS") { // COLUMNS: the 0.5 spelling
            if (nv == 0)
                fail(AFM_EFORMAT, "%s: line %zu: FIELDS names no field", name, ln);
            h.fields.assign(nv, PcdField());
            for (size_t i = 0; i < nv; ++i)
                h.fields[i].name = std::string(tok[i + 1]);
            have_fields = true;
        } else if (kw == "SIZE") {
            need_fields();
            for (size_t i = 0; i < nv; ++i) {
                uint64_t s;
                if (!parse_uint(tok[i + 1], s) || (s != 1 && s != 2 && s != 4 && s != 8))
                    fail(AFM_EFORMAT, "%s: line %zu: SIZE '%s' is not 1, 2, 4 or 8", name, ln,
                         excerpt(tok[i + 1]).c_str());
                h.fields[i].size = static_cast<size_t>(s);
            }
        } else if (kw == "TYPE") {
            need_fields();
            for (size_t i = 0; i < nv; ++i) {
                std::string_view t = tok[i + 1];
                if (t != "F" && t != "I" && t != "U")
                    fail(AFM_EFORMAT, "%s: line %zu: TYPE '%s' is not F, I or U", name, ln, excerpt(t).c_str());
                h.fields[i].type = t[0];
            }
        } else if (kw == "COUNT") {
            need_fields();
            for (size_t i = 0; i < nv; ++i) {
                uint64_t c;
                // 1 << 20 bounds a point's size; real descriptors stay far
                // below it (FPFH has 33 values, VFH 308).
                if (!parse_uint(tok[i + 1], c) || c == 0 || c > (1u << 20))
                    fail(AFM_EFORMAT, "%s: line %zu: COUNT '%s' is not an integer in [1, 2^20]", name, ln,
                         excerpt(tok[i + 1]).c_str());
                h.fields[i].count = c;
            }
        } else if (kw == "WIDTH") {
            one_uint(h.width);
            h.have_width = true;
        } else if (kw == "HEIGHT") {
            one_uint(h.height);
        } else if (kw == "POINTS") {
            one_uint(h.points);
            h.have_points = true;
        } else if (kw == "VIEWPOINT") {
            if (nv != 7)
                fail(AFM_EFORMAT, "%s: line %zu: VIEWPOINT needs 7 values (tx ty tz qw qx qy qz)", name, ln);
            for (size_t i = 0; i < 7; ++i)
                if (!parse_double(tok[i + 1], h.viewpoint[i]) || !std::isfinite(h.viewpoint[i]))
                    fail(AFM_EFORMAT, "%s: line %zu: VIEWPOINT value '%s' is not a finite number", name, ln,
                         excerpt(tok[i + 1]).c_str());
        } else if (kw == "DATA") {
            if (nv != 1)
                fail(AFM_EFORMAT, "%s: line %zu: DATA needs one of ascii, binary, binary_compressed", name, ln);
            if (tok[1] == "ascii")
                h.data = PcdData::ascii;
            else if (tok[1] == "binary")
                h.data = PcdData::binary;
            else if (tok[1] == "binary_compressed")
                h.data = PcdData::binary_compressed;
            else
                fail(AFM_EUNSUPPORTED, "%s: line %zu: DATA '%s' (afm reads ascii, binary, binary_compressed)", name,
                     ln, excerpt(tok[1]).c_str());
            have_data = true;
        } else {
            fail(AFM_EFORMAT, "%s: line %zu: unknown PCD header keyword '%s'", name, ln, excerpt(kw).c_str());
        }
    }
    if (!have_fields)
        fail(AFM_EFORMAT, "%s: the PCD header has no FIELDS line", name);
    // POINTS may be omitted by 0.5 files; WIDTH x HEIGHT must match it
    // otherwise (PCL refuses the file too).
    if (!h.have_width && !h.have_points)
        fail(AFM_EFORMAT, "%s: the PCD header has neither WIDTH nor POINTS", name);
    if (!h.have_width) {
        h.width = h.points;
        h.height = 1;
    }
    uint64_t wh = h.width * h.height;
    if (h.height != 0 && wh / h.height != h.width)
        fail(AFM_EFORMAT, "%s: WIDTH x HEIGHT overflows", name);
    if (!h.have_points)
        h.points = wh;
    else if (wh != h.points)
        fail(AFM_EFORMAT, "%s: WIDTH (%llu) x HEIGHT (%llu) != POINTS (%llu)", name,
             static_cast<unsigned long long>(h.width), static_cast<unsigned long long>(h.height),
             static_cast<unsigned long long>(h.points));
    if (h.points > p.max_points)
        fail(AFM_ERANGE, "%s: %llu points, more than max_points = %llu", name,
             static_cast<unsigned long long>(h.points), static_cast<unsigned long long>(p.max_points));
    for (auto &f : h.fields) {
        if (f.type == 'F' && f.size != 4 && f.size != 8)
            fail(AFM_EFORMAT, "%s: field %s: floating-point fields must have SIZE 4 or 8", name, f.name.c_str());
        f.offset = h.point_size;
        h.point_size += f.size * static_cast<size_t>(f.count);
    }
    h.body_offset = lr.pos();
    h.lines = lr.line_no();
    return h;
}

double value_at(const uint8_t *p, const PcdField &f) {
    if (f.type == 'F')
        return f.size == 4 ? static_cast<double>(load_scalar<float>(p, Endian::little))
                           : load_scalar<double>(p, Endian::little);
    // Integer coordinates are refused in roles(); other integers are skipped.
    return 0;
}

// A "label" field's value at p (binary data). Integer fields of any size
// are read as such; F fields must hold an integer exactly (some writers
// store every field as float).
uint32_t label_at(const uint8_t *p, const PcdField &f, const std::string &name, uint64_t i) {
    const std::string where = format("point %llu", static_cast<unsigned long long>(i));
    if (f.type == 'F')
        return label_from_real(value_at(p, f), name, where.c_str());
    if (f.type == 'U') {
        uint64_t u = f.size == 1   ? load_scalar<uint8_t>(p, Endian::little)
                     : f.size == 2 ? load_scalar<uint16_t>(p, Endian::little)
                     : f.size == 4 ? load_scalar<uint32_t>(p, Endian::little)
                                   : load_scalar<uint64_t>(p, Endian::little);
        if (u > UINT32_MAX)
            fail(AFM_EUNSUPPORTED, "%s: %s: label %llu is outside [0, 2^32 - 1]", name.c_str(), where.c_str(),
                 static_cast<unsigned long long>(u));
        return static_cast<uint32_t>(u);
    }
    int64_t v = f.size == 1   ? load_scalar<int8_t>(p, Endian::little)
                : f.size == 2 ? load_scalar<int16_t>(p, Endian::little)
                : f.size == 4 ? load_scalar<int32_t>(p, Endian::little)
                              : load_scalar<int64_t>(p, Endian::little);
    return label_from_int(v, name, where.c_str());
}

// The same for an ASCII token.
uint32_t label_of(std::string_view t, const PcdField &f, const std::string &name, uint64_t i, size_t line) {
    const std::string where = format("line %zu: point %llu", line, static_cast<unsigned long long>(i));
    if (f.type == 'F') {
        double d;
        if (!parse_double(t, d))
            fail(AFM_EFORMAT, "%s: %s: label '%s' is not a number", name.c_str(), where.c_str(), excerpt(t).c_str());
        return label_from_real(d, name, where.c_str());
    }
    int64_t v;
    if (!parse_int(t, v))
        fail(AFM_EFORMAT, "%s: %s: label '%s' is not an integer", name.c_str(), where.c_str(), excerpt(t).c_str());
    return label_from_int(v, name, where.c_str());
}

// Field indices of x, y, z, (all three or none) the normal, and the label.
struct Roles {
    int xyz[3] = {-1, -1, -1};
    int nrm[3] = {-1, -1, -1};
    int label = -1;
    bool normals() const { return nrm[0] >= 0; }
    bool labels() const { return label >= 0; }
};

Roles roles(const PcdHeader &h, const Source &src, const afm_load_params_t &p) {
    static const char *const xyz_names[3] = {"x", "y", "z"};
    static const char *const n_names[3] = {"normal_x", "normal_y", "normal_z"};
    Roles r;
    for (size_t i = 0; i < h.fields.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            if (h.fields[i].name == xyz_names[k] && r.xyz[k] < 0)
                r.xyz[k] = static_cast<int>(i);
            if (h.fields[i].name == n_names[k] && r.nrm[k] < 0)
                r.nrm[k] = static_cast<int>(i);
        }
    for (int k = 0; k < 3; ++k) {
        if (r.xyz[k] < 0)
            fail(AFM_EFORMAT, "%s: the PCD has no field %s", src.name.c_str(), xyz_names[k]);
        const PcdField &f = h.fields[r.xyz[k]];
        if (f.type != 'F' || f.count != 1)
            fail(AFM_EUNSUPPORTED, "%s: field %s must be F 4 or F 8 with COUNT 1", src.name.c_str(), xyz_names[k]);
    }
    bool ok = true;
    for (int k = 0; k < 3; ++k)
        ok = ok && r.nrm[k] >= 0 && h.fields[r.nrm[k]].type == 'F' && h.fields[r.nrm[k]].count == 1;
    if (!ok)
        r.nrm[0] = r.nrm[1] = r.nrm[2] = -1;
    // A counted label field is not one label per point: skipped like any other
    // field, as normals of the wrong shape are.
    for (size_t i = 0; i < h.fields.size() && r.label < 0; ++i)
        if (h.fields[i].name == p.label_property && h.fields[i].count == 1)
            r.label = static_cast<int>(i);
    return r;
}

void read_ascii(const Source &src, const PcdHeader &h, const Roles &r, PointBuilder &pts) {
    // Token index of each field's first value on a line.
    std::vector<size_t> first(h.fields.size());
    size_t ntok = 0;
    for (size_t i = 0; i < h.fields.size(); ++i) {
        first[i] = ntok;
        ntok += static_cast<size_t>(h.fields[i].count);
    }
    LineReader lr(src, h.body_offset);
    std::string_view line;
    std::vector<std::string_view> tok;
    const int want[6] = {r.xyz[0], r.xyz[1], r.xyz[2], r.nrm[0], r.nrm[1], r.nrm[2]};
    const int nwant = r.normals() ? 6 : 3;
    uint64_t i = 0;
    while (i < h.points) {
        if (!lr.next(line))
            fail(AFM_EFORMAT, "%s: line %zu: the file ends after %llu of %llu points", src.name.c_str(),
                 h.lines + lr.line_no() + 1, static_cast<unsigned long long>(i),
                 static_cast<unsigned long long>(h.points));
        split(line, tok, ntok);
        if (tok.empty())
            continue;
        if (tok.size() != ntok)
            fail(AFM_EFORMAT, "%s: line %zu: point %llu has %s%zu values, expected %zu", src.name.c_str(),
                 h.lines + lr.line_no(), static_cast<unsigned long long>(i), tok.size() > ntok ? "more than " : "",
                 tok.size() > ntok ? ntok : tok.size(), ntok);
        double v[6] = {0, 0, 0, 0, 0, 0};
        for (int k = 0; k < nwant; ++k) {
            std::string_view t = tok[first[want[k]]];
            if (!parse_double(t, v[k]))
                fail(AFM_EFORMAT, "%s: line %zu: point %llu: '%s' is not a number", src.name.c_str(),
                     h.lines + lr.line_no(), static_cast<unsigned long long>(i), excerpt(t).c_str());
        }
        const uint32_t label =
            r.labels() ? label_of(tok[first[r.label]], h.fields[r.label], src.name, i, h.lines + lr.line_no()) : 0;
        pts.add(v[0], v[1], v[2], v[3], v[4], v[5], label);
        ++i;
    }
}

// Binary: points stored one after another (array of structures).
void read_binary(const Source &src, const PcdHeader &h, const Roles &r, PointBuilder &pts) {
    Cursor cur(src, h.body_offset);
    if (h.point_size != 0 && h.points > cur.remaining() / h.point_size)
        fail(AFM_EFORMAT, "%s: truncated: %llu points of %zu bytes need %llu bytes after the header at byte offset %zu, "
                          "%zu present",
             src.name.c_str(), static_cast<unsigned long long>(h.points), h.point_size,
             static_cast<unsigned long long>(h.points * h.point_size), h.body_offset, cur.remaining());
    const uint8_t *base = cur.take(static_cast<size_t>(h.points) * h.point_size, "the points");
    const int want[6] = {r.xyz[0], r.xyz[1], r.xyz[2], r.nrm[0], r.nrm[1], r.nrm[2]};
    const int nwant = r.normals() ? 6 : 3;
    pts.reserve(h.points);
    for (size_t i = 0; i < h.points; ++i) {
        const uint8_t *pt = base + i * h.point_size;
        double v[6] = {0, 0, 0, 0, 0, 0};
        for (int k = 0; k < nwant; ++k)
            v[k] = value_at(pt + h.fields[want[k]].offset, h.fields[want[k]]);
        const uint32_t label =
            r.labels() ? label_at(pt + h.fields[r.label].offset, h.fields[r.label], src.name, i) : 0;
        pts.add(v[0], v[1], v[2], v[3], v[4], v[5], label);
    }
}

// binary_compressed: uint32 compressed size, uint32 uncompressed size, then
// LZF data that decompresses to structure-of-arrays: every point's value of
// field 0, then of field 1, ... Fields named "_" (PCL's padding) hold no
// data there: PCL's writer and reader both leave them out.
void read_compressed(const Source &src, const PcdHeader &h, const Roles &r, PointBuilder &pts) {
    const char *name = src.name.c_str();
    Cursor cur(src, h.body_offset);
    const uint8_t *sizes = cur.take(8, "the compressed and uncompressed sizes");
    const uint32_t csize = load_scalar<uint32_t>(sizes, Endian::little);
    const uint32_t usize = load_scalar<uint32_t>(sizes + 4, Endian::little);
    std::vector<size_t> block(h.fields.size()); // start of each field's array
    uint64_t soa_point = 0;
    for (size_t i = 0; i < h.fields.size(); ++i)
        if (h.fields[i].name != "_")
            soa_point += h.fields[i].size * h.fields[i].count;
    // The sizes field is 32 bits wide, so anything larger cannot match.
    const uint64_t expect = h.points != 0 && soa_point > 0xffffffffull / h.points ? 0x100000000ull
                                                                                 : soa_point * h.points;
    if (expect != usize)
        fail(AFM_EFORMAT, "%s: byte offset %zu: uncompressed size %u, but %llu points of %llu bytes need %llu",
             name, h.body_offset + 4, usize, static_cast<unsigned long long>(h.points),
             static_cast<unsigned long long>(soa_point), static_cast<unsigned long long>(expect));
    if (csize > cur.remaining())
        fail(AFM_EFORMAT, "%s: truncated: compressed size %u at byte offset %zu, but only %zu bytes follow", name,
             csize, h.body_offset, cur.remaining());
    // An LZF back-reference of at most 3 bytes expands to at most 264, so a
    // claimed size beyond that ratio is a lie; checking it first keeps a
    // 20-byte file from allocating 4 GiB.
    if (usize / 88 > static_cast<uint64_t>(csize) + 1)
        fail(AFM_EFORMAT, "%s: uncompressed size %u is impossible for %u compressed bytes", name, usize, csize);
    const uint8_t *cdata = cur.take(csize, "the compressed data");
    std::vector<uint8_t> buf(usize);
    if (usize > 0) {
        unsigned got = lzf_decompress(cdata, csize, buf.data(), usize);
        if (got != usize)
            fail(AFM_EFORMAT, "%s: byte offset %zu: the LZF data is corrupt (%u of %u bytes decompressed)", name,
                 h.body_offset + 8, got, usize);
    }
    size_t off = 0;
    for (size_t i = 0; i < h.fields.size(); ++i) {
        block[i] = off;
        if (h.fields[i].name != "_")
            off += h.fields[i].size * static_cast<size_t>(h.fields[i].count) * static_cast<size_t>(h.points);
    }
    const int want[6] = {r.xyz[0], r.xyz[1], r.xyz[2], r.nrm[0], r.nrm[1], r.nrm[2]};
    const int nwant = r.normals() ? 6 : 3;
    pts.reserve(h.points);
    for (size_t i = 0; i < h.points; ++i) {
        double v[6] = {0, 0, 0, 0, 0, 0};
        for (int k = 0; k < nwant; ++k) {
            const PcdField &f = h.fields[want[k]];
            v[k] = value_at(buf.data() + block[want[k]] + i * f.size, f);
        }
        uint32_t label = 0;
        if (r.labels()) {
            const PcdField &f = h.fields[r.label];
            label = label_at(buf.data() + block[r.label] + i * f.size, f, src.name, i);
        }
        pts.add(v[0], v[1], v[2], v[3], v[4], v[5], label);
    }
}

} // namespace

void read_pcd(const Source &src, const afm_load_params_t &p, afm_cloud &out) {
    PcdHeader h = parse_header(src, p);
    Roles r = roles(h, src, p);
    PointBuilder pts(src.name, p, r.normals(), r.labels());
    switch (h.data) {
    case PcdData::ascii: read_ascii(src, h, r, pts); break;
    case PcdData::binary: read_binary(src, h, r, pts); break;
    case PcdData::binary_compressed: read_compressed(src, h, r, pts); break;
    }
    afm_cloud tmp;
    pts.finish(tmp);
    // VIEWPOINT is the sensor pose; like PCL, afm leaves the points as stored
    // and keeps only the translation, as the sensor origin.
    const double *t = h.viewpoint;
    out.xyz.swap(tmp.xyz);
    out.normals.swap(tmp.normals);
    out.labels.swap(tmp.labels);
    if (t[0] != 0 || t[1] != 0 || t[2] != 0) {
        out.has_origin = true;
        for (int k = 0; k < 3; ++k)
            out.origin[k] = t[k];
    }
}

} // namespace io
} // namespace afm
