// PLY reader: ascii, binary_little_endian and binary_big_endian; point
// clouds (vertex x, y, z and optional nx, ny, nz and label) and polygon
// meshes (a face element with a vertex_indices list), the latter sampled to
// points, each sample labelled with its face's majority vertex label.
// Format: Greg Turk, "The PLY Polygon File Format" (1994).
#include "io/cursor.h"
#include "io/mesh_sampler.h"
#include "io/ply_format.h"
#include "io/point_builder.h"

#include <cmath>
#include <limits>
#include <type_traits>

namespace afm {
namespace io {
namespace {

bool parse_type(std::string_view t, PlyType &out) {
    static const struct {
        const char *name;
        PlyType type;
    } table[] = {{"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},
                 {"uint8", PlyType::u8},   {"short", PlyType::i16},   {"int16", PlyType::i16},
                 {"ushort", PlyType::u16}, {"uint16", PlyType::u16},  {"int", PlyType::i32},
                 {"int32", PlyType::i32},  {"uint", PlyType::u32},    {"uint32", PlyType::u32},
                 {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64},
                 {"float64", PlyType::f64}};
    for (const auto &e : table)
        if (t == e.name) {
            out = e.type;
            return true;
        }
    return false;
}

PlyHeader parse_header(const Source &src) {
    const char *name = src.name.c_str();
    PlyHeader h;
    LineReader lr(src);
    std::string_view line;
    std::vector<std::string_view> tok;
    if (!lr.next(line) || line != "ply")
        fail(AFM_EFORMAT, "%s: line 1: not a PLY file (the first line is not \"ply\")", name);
    bool have_format = false;
    for (;;) {
        if (!lr.next(line))
            fail(AFM_EFORMAT, "%s: the PLY header has no end_header line", name);
        const size_t ln = lr.line_no();
        split(line, tok);
        if (tok.empty())
            continue;
        const std::string_view kw = tok[0];
        if (kw == "comment" || kw == "obj_info")
            continue;
        if (kw == "end_header")
            break;
        if (kw == "format") {
            if (tok.size() != 3)
                fail(AFM_EFORMAT, "%s: line %zu: expected \"format <encoding> 1.0\"", name, ln);
            if (tok[1] == "ascii")
                h.encoding = PlyEncoding::ascii;
            else if (tok[1] == "binary_little_endian")
                h.encoding = PlyEncoding::binary_le;
            else if (tok[1] == "binary_big_endian")
                h.encoding = PlyEncoding::binary_be;
            else
                fail(AFM_EFORMAT, "%s: line %zu: unknown PLY encoding '%s'", name, ln, excerpt(tok[1]).c_str());
            if (tok[2] != "1.0")
                fail(AFM_EUNSUPPORTED, "%s: line %zu: PLY version '%s' (only 1.0 is defined)", name, ln,
                     excerpt(tok[2]).c_str());
            have_format = true;
        } else if (kw == "element") {
            uint64_t n;
            if (tok.size() != 3 || !parse_uint(tok[2], n))
                fail(AFM_EFORMAT, "%s: line %zu: expected \"element <name> <count>\"", name, ln);
            PlyElement e;
            e.name = std::string(tok[1]);
            e.count = n;
            e.line = ln;
            h.elements.push_back(std::move(e));
        } else if (kw == "property") {
            if (h.elements.empty())
                fail(AFM_EFORMAT, "%s: line %zu: property before any element", name, ln);
            PlyProperty p;
            if (tok.size() == 5 && tok[1] == "list") {
                p.is_list = true;
                if (!parse_type(tok[2], p.count_type) || !parse_type(tok[3], p.type))
                    fail(AFM_EFORMAT, "%s: line %zu: unknown type in list property '%s'", name, ln,
                         excerpt(tok[4]).c_str());
                if (ply_type_is_float(p.count_type))
                    fail(AFM_EFORMAT, "%s: line %zu: list property '%s' has a floating-point count type", name, ln,
                         excerpt(tok[4]).c_str());
                p.name = std::string(tok[4]);
            } else if (tok.size() == 3 && tok[1] != "list") {
                if (!parse_type(tok[1], p.type))
                    fail(AFM_EFORMAT, "%s: line %zu: unknown type '%s'", name, ln, excerpt(tok[1]).c_str());
                p.name = std::string(tok[2]);
            } else {
                fail(AFM_EFORMAT, "%s: line %zu: expected \"property <type> <name>\" or "
                                  "\"property list <count type> <type> <name>\"",
                     name, ln);
            }
            h.elements.back().props.push_back(std::move(p));
        } else {
            fail(AFM_EFORMAT, "%s: line %zu: unknown header keyword '%s'", name, ln, excerpt(kw).c_str());
        }
    }
    if (!have_format)
        fail(AFM_EFORMAT, "%s: the PLY header has no format line", name);
    h.body_offset = lr.pos();
    h.lines = lr.line_no();
    return h;
}

// What the reader wants from the vertex and face elements.
struct Plan {
    int vertex = -1, face = -1; // element indices
    int xyz[3] = {-1, -1, -1};  // property indices in the vertex element
    int nrm[3] = {-1, -1, -1};  // all -1 unless all three are usable
    int label = -1;             // the vertex's scalar "label", if any
    int indices = -1;           // the face's vertex_indices list
    bool mesh = false;
};

Plan make_plan(const PlyHeader &h, const Source &src, const afm_load_params_t &p) {
    const char *name = src.name.c_str();
    Plan plan;
    for (size_t i = 0; i < h.elements.size(); ++i) {
        const PlyElement &e = h.elements[i];
        int *slot = e.name == "vertex" ? &plan.vertex : e.name == "face" ? &plan.face : nullptr;
        if (!slot)
            continue;
        if (*slot >= 0)
            fail(AFM_EFORMAT, "%s: line %zu: a second '%s' element", name, e.line, e.name.c_str());
        *slot = static_cast<int>(i);
    }
    if (plan.vertex < 0)
        fail(AFM_EFORMAT, "%s: the PLY header declares no vertex element", name);
    const PlyElement &v = h.elements[plan.vertex];
    static const char *const xyz_names[3] = {"x", "y", "z"}, *const n_names[3] = {"nx", "ny", "nz"};
    for (size_t i = 0; i < v.props.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            if (v.props[i].name == xyz_names[k] && plan.xyz[k] < 0)
                plan.xyz[k] = static_cast<int>(i);
            if (v.props[i].name == n_names[k] && plan.nrm[k] < 0)
                plan.nrm[k] = static_cast<int>(i);
        }
    for (int k = 0; k < 3; ++k) {
        if (plan.xyz[k] < 0)
            fail(AFM_EFORMAT, "%s: line %zu: the vertex element has no property %s", name, v.line, xyz_names[k]);
        const PlyProperty &pr = v.props[plan.xyz[k]];
        if (pr.is_list || !ply_type_is_float(pr.type))
            fail(AFM_EUNSUPPORTED, "%s: line %zu: vertex property %s must be float or double", name, v.line,
                 xyz_names[k]);
    }
    bool normals = true;
    for (int k = 0; k < 3; ++k)
        normals = normals && plan.nrm[k] >= 0 && !v.props[plan.nrm[k]].is_list &&
                  ply_type_is_float(v.props[plan.nrm[k]].type);
    if (!normals)
        plan.nrm[0] = plan.nrm[1] = plan.nrm[2] = -1;
    // A list named as the label is not a per-point label: skipped like any
    // unknown property.
    for (size_t i = 0; i < v.props.size() && plan.label < 0; ++i)
        if (v.props[i].name == p.label_property && !v.props[i].is_list)
            plan.label = static_cast<int>(i);

    if (plan.face >= 0) {
        const PlyElement &f = h.elements[plan.face];
        for (size_t i = 0; i < f.props.size(); ++i)
            if (f.props[i].name == "vertex_indices" || f.props[i].name == "vertex_index") {
                if (!f.props[i].is_list || ply_type_is_float(f.props[i].type))
                    fail(AFM_EFORMAT, "%s: line %zu: face property %s must be a list of integers", name, f.line,
                         f.props[i].name.c_str());
                plan.indices = static_cast<int>(i);
                break;
            }
        // "element face 0" is common in point-cloud files: not a mesh.
        plan.mesh = plan.indices >= 0 && f.count > 0;
    }
    if (plan.mesh && v.count > std::numeric_limits<uint32_t>::max())
        fail(AFM_EUNSUPPORTED, "%s: a mesh with %llu vertices (at most 2^32 - 1 supported)", name,
             static_cast<unsigned long long>(v.count));
    if (!plan.mesh && v.count > p.max_points)
        fail(AFM_ERANGE, "%s: %llu vertices, more than max_points = %llu", name,
             static_cast<unsigned long long>(v.count), static_cast<unsigned long long>(p.max_points));
    return plan;
}

// Binary body decoding: every read goes through the cursor's bounds check.
class BinaryDecoder {
  public:
    BinaryDecoder(const Source &src, size_t pos, Endian e) : cur_(src, pos), e_(e) {}

    void begin(const PlyElement &, uint64_t) {}
    void end(const PlyElement &, uint64_t) {}
    std::string where() const { return format("byte offset %zu", cur_.pos()); }
    size_t remaining() const { return cur_.remaining(); }
    Cursor &cursor() { return cur_; }

    double real(PlyType t) { return to_double(cur_.take(ply_type_size(t), "a value"), t); }
    bool integer(PlyType t, int64_t &v) {
        v = to_int(cur_.take(ply_type_size(t), "a value"), t);
        return true;
    }
    void skip(PlyType t) { cur_.take(ply_type_size(t), "a value"); }
    void skip_items(uint64_t n, PlyType t) { cur_.skip(n, ply_type_size(t), "a list"); }
    // Reads n integers of type t into out (n already checked by the caller
    // against the bytes left).
    void integers(uint64_t n, PlyType t, std::vector<int64_t> &out) {
        const size_t sz = ply_type_size(t);
        const uint8_t *p = cur_.take(static_cast<size_t>(n) * sz, "a list");
        out.resize(static_cast<size_t>(n));
        for (size_t i = 0; i < out.size(); ++i)
            out[i] = to_int(p + i * sz, t);
    }
    bool has_items(uint64_t n, PlyType t) const { return n <= cur_.remaining() / ply_type_size(t); }

  private:
    double to_double(const uint8_t *p, PlyType t) const {
        switch (t) {
        case PlyType::f32: return load_scalar<float>(p, e_);
        case PlyType::f64: return load_scalar<double>(p, e_);
        default: return static_cast<double>(to_int(p, t));
        }
    }
    int64_t to_int(const uint8_t *p, PlyType t) const {
        switch (t) {
        case PlyType::i8: return load_scalar<int8_t>(p, e_);
        case PlyType::u8: return load_scalar<uint8_t>(p, e_);
        case PlyType::i16: return load_scalar<int16_t>(p, e_);
        case PlyType::u16: return load_scalar<uint16_t>(p, e_);
        case PlyType::i32: return load_scalar<int32_t>(p, e_);
        case PlyType::u32: return load_scalar<uint32_t>(p, e_);
        default: return 0; // float types are refused where integers are needed
        }
    }
    Cursor cur_;
    Endian e_;
};

// ASCII body decoding: one element instance per line (Turk 1994: "each
// element is placed on its own line"); blank lines are skipped.
class AsciiDecoder {
  public:
    AsciiDecoder(const Source &src, const PlyHeader &h) : src_(src), lr_(src, h.body_offset), base_(h.lines) {}

    void begin(const PlyElement &e, uint64_t i) {
        std::string_view line;
        do {
            if (!lr_.next(line))
                fail(AFM_EFORMAT, "%s: line %zu: the file ends before %s %llu of %llu", src_.name.c_str(),
                     base_ + lr_.line_no() + 1, e.name.c_str(), static_cast<unsigned long long>(i),
                     static_cast<unsigned long long>(e.count));
            split(line, tok_);
        } while (tok_.empty());
        next_ = 0;
    }
    void end(const PlyElement &e, uint64_t i) {
        if (next_ != tok_.size())
            fail(AFM_EFORMAT, "%s: line %zu: %s %llu has %zu values, expected %zu", src_.name.c_str(),
                 base_ + lr_.line_no(), e.name.c_str(), static_cast<unsigned long long>(i), tok_.size(), next_);
    }
    std::string where() const { return format("line %zu", base_ + lr_.line_no()); }
    size_t remaining() const { return src_.size - lr_.pos(); }

    double real(PlyType) {
        double v;
        std::string_view t = token();
        if (!parse_double(t, v))
            bad(t);
        return v;
    }
    bool integer(PlyType, int64_t &v) {
        std::string_view t = token();
        if (!parse_int(t, v))
            bad(t);
        return true;
    }
    void skip(PlyType) { token(); }
    void skip_items(uint64_t n, PlyType) {
        need(n);
        next_ += static_cast<size_t>(n);
    }
    void integers(uint64_t n, PlyType t, std::vector<int64_t> &out) {
        need(n);
        out.resize(static_cast<size_t>(n));
        for (auto &v : out)
            integer(t, v);
    }
    bool has_items(uint64_t n, PlyType) const { return n <= tok_.size() - next_; }

  private:
    std::string_view token() {
        need(1);
        return tok_[next_++];
    }
    void need(uint64_t n) {
        if (n > tok_.size() - next_)
            fail(AFM_EFORMAT, "%s: line %zu: too few values (%zu on the line)", src_.name.c_str(),
                 base_ + lr_.line_no(), tok_.size());
    }
    [[noreturn]] void bad(std::string_view t) {
        fail(AFM_EFORMAT, "%s: line %zu: '%s' is not a number", src_.name.c_str(), base_ + lr_.line_no(),
             excerpt(t).c_str());
    }
    const Source &src_;
    LineReader lr_;
    size_t base_;
    std::vector<std::string_view> tok_;
    size_t next_ = 0;
};

// Smallest number of bytes one instance of e can occupy, to reject a count
// that the remaining bytes cannot hold before reserving memory for it.
size_t min_instance_bytes(const PlyElement &e, bool ascii) {
    size_t n = 0;
    for (const auto &p : e.props)
        n += ascii ? 1 : ply_type_size(p.is_list ? p.count_type : p.type); // ascii: a digit at least
    return n;
}

template <typename Dec> class BodyReader {
  public:
    BodyReader(Dec &dec, const PlyHeader &h, const Plan &plan, const Source &src, const afm_load_params_t &p)
        : dec_(dec), h_(h), plan_(plan), src_(src), p_(p) {}

    void run(afm_cloud &out) {
        const bool ascii = h_.encoding == PlyEncoding::ascii;
        const PlyElement &v = h_.elements[plan_.vertex];
        const bool normals = plan_.nrm[0] >= 0;
        PointBuilder pts(src_.name, p_, normals, plan_.label >= 0);
        for (size_t ei = 0; ei < h_.elements.size(); ++ei) {
            const PlyElement &e = h_.elements[ei];
            if (e.props.empty() || e.count == 0)
                continue; // occupies no bytes
            size_t min_bytes = min_instance_bytes(e, ascii);
            // Guard the loop and any reservation against a header that
            // declares more instances than the bytes left can hold.
            if (e.count > (dec_.remaining() + 1) / min_bytes)
                fail(AFM_EFORMAT, "%s: the header declares %llu %s elements (at least %zu bytes each) but only %zu "
                                  "bytes follow at %s",
                     src_.name.c_str(), static_cast<unsigned long long>(e.count), e.name.c_str(), min_bytes,
                     dec_.remaining(), dec_.where().c_str());
            if (static_cast<int>(ei) == plan_.vertex) {
                if (plan_.mesh) {
                    verts_.reserve(static_cast<size_t>(v.count) * 3);
                    if (plan_.label >= 0)
                        vlabels_.reserve(static_cast<size_t>(v.count));
                } else
                    pts.reserve(v.count);
                read_vertices(e, pts);
            } else if (static_cast<int>(ei) == plan_.face && plan_.mesh) {
                tri_.reserve(static_cast<size_t>(e.count) * 3);
                read_faces(e);
            } else if (skip_fixed(e, min_bytes)) {
                // skipped in O(1)
            } else {
                for (uint64_t i = 0; i < e.count; ++i) {
                    dec_.begin(e, i);
                    for (const auto &pr : e.props)
                        skip_property(pr);
                    dec_.end(e, i);
                }
            }
        }
        if (plan_.mesh) {
            label_triangles();
            sample_mesh(verts_, tri_, p_, src_.name, out, tri_labels_);
        } else {
            pts.finish(out);
        }
    }

  private:
    // Skips a binary element without lists in one step (a fixed stride);
    // returns false when the element must be walked instance by instance.
    bool skip_fixed(const PlyElement &e, size_t stride) {
        if constexpr (std::is_same_v<Dec, BinaryDecoder>) {
            for (const auto &p : e.props)
                if (p.is_list)
                    return false;
            dec_.cursor().skip(e.count, stride, e.name.c_str());
            return true;
        } else {
            (void)e, (void)stride;
            return false;
        }
    }

    // Every triangle of a polygon takes the polygon's label (face_label);
    // a polygon of n vertices gave n - 2 consecutive triangles.
    void label_triangles() {
        if (plan_.label < 0)
            return;
        tri_labels_.reserve(tri_.size() / 3);
        size_t at = 0;
        for (size_t n : poly_size_) {
            const uint32_t l = face_label(vlabels_, poly_idx_.data() + at, n);
            tri_labels_.insert(tri_labels_.end(), n - 2, l);
            at += n;
        }
    }

    uint64_t list_count(const PlyProperty &pr) {
        int64_t n;
        dec_.integer(pr.count_type, n);
        if (n < 0)
            fail(AFM_EFORMAT, "%s: %s: negative list length %lld for property %s", src_.name.c_str(),
                 dec_.where().c_str(), static_cast<long long>(n), pr.name.c_str());
        return static_cast<uint64_t>(n);
    }

    void skip_property(const PlyProperty &pr) {
        if (!pr.is_list) {
            dec_.skip(pr.type);
            return;
        }
        uint64_t n = list_count(pr);
        dec_.skip_items(n, pr.type);
    }

    void read_vertices(const PlyElement &e, PointBuilder &pts) {
        double val[6] = {0, 0, 0, 0, 0, 0};
        int role[64]; // property index -> slot in val, for the usual short vertex
        std::vector<int> role_big;
        int *r = e.props.size() <= 64 ? role : (role_big.resize(e.props.size()), role_big.data());
        for (size_t i = 0; i < e.props.size(); ++i)
            r[i] = -1;
        for (int k = 0; k < 3; ++k) {
            r[plan_.xyz[k]] = k;
            if (plan_.nrm[k] >= 0)
                r[plan_.nrm[k]] = 3 + k;
        }
        for (uint64_t i = 0; i < e.count; ++i) {
            dec_.begin(e, i);
            uint32_t label = 0;
            for (size_t j = 0; j < e.props.size(); ++j) {
                const PlyProperty &pr = e.props[j];
                if (r[j] >= 0)
                    val[r[j]] = dec_.real(pr.type);
                else if (static_cast<int>(j) == plan_.label)
                    label = read_label(pr, i);
                else
                    skip_property(pr);
            }
            dec_.end(e, i);
            if (plan_.mesh) {
                verts_.insert(verts_.end(), val, val + 3);
                if (plan_.label >= 0)
                    vlabels_.push_back(label);
            } else {
                pts.add(val[0], val[1], val[2], val[3], val[4], val[5], label);
            }
        }
    }

    uint32_t read_label(const PlyProperty &pr, uint64_t i) {
        const std::string where = format("vertex %llu", static_cast<unsigned long long>(i));
        if (ply_type_is_float(pr.type))
            return label_from_real(dec_.real(pr.type), src_.name, where.c_str());
        int64_t v;
        dec_.integer(pr.type, v);
        return label_from_int(v, src_.name, where.c_str());
    }

    void read_faces(const PlyElement &e) {
        const uint64_t nv = h_.elements[plan_.vertex].count;
        std::vector<int64_t> idx;
        for (uint64_t i = 0; i < e.count; ++i) {
            dec_.begin(e, i);
            for (size_t j = 0; j < e.props.size(); ++j) {
                const PlyProperty &pr = e.props[j];
                if (static_cast<int>(j) != plan_.indices) {
                    skip_property(pr);
                    continue;
                }
                uint64_t n = list_count(pr);
                if (!dec_.has_items(n, pr.type))
                    fail(AFM_EFORMAT, "%s: %s: face %llu declares %llu vertex indices but the data ends first",
                         src_.name.c_str(), dec_.where().c_str(), static_cast<unsigned long long>(i),
                         static_cast<unsigned long long>(n));
                dec_.integers(n, pr.type, idx);
                for (int64_t k : idx)
                    if (k < 0 || static_cast<uint64_t>(k) >= nv)
                        fail(AFM_EFORMAT, "%s: %s: face %llu: vertex index %lld out of range (%llu vertices)",
                             src_.name.c_str(), dec_.where().c_str(), static_cast<unsigned long long>(i),
                             static_cast<long long>(k), static_cast<unsigned long long>(nv));
                // Fan triangulation (exact for the convex polygons meshes
                // hold); faces of fewer than 3 vertices have no area.
                for (size_t k = 1; k + 1 < idx.size(); ++k) {
                    tri_.push_back(static_cast<uint32_t>(idx[0]));
                    tri_.push_back(static_cast<uint32_t>(idx[k]));
                    tri_.push_back(static_cast<uint32_t>(idx[k + 1]));
                }
                // The face's label needs the vertices' labels, which may come
                // after the faces in the file: keep the polygon for later.
                if (plan_.label >= 0 && idx.size() >= 3) {
                    poly_idx_.insert(poly_idx_.end(), idx.begin(), idx.end());
                    poly_size_.push_back(idx.size());
                }
            }
            dec_.end(e, i);
        }
    }

    Dec &dec_;
    const PlyHeader &h_;
    const Plan &plan_;
    const Source &src_;
    const afm_load_params_t &p_;
    std::vector<double> verts_;
    std::vector<uint32_t> tri_;
    // Labelled meshes: a label per vertex, the polygons' vertex indices one
    // after another with each polygon's size, and a label per triangle.
    std::vector<uint32_t> vlabels_, tri_labels_;
    std::vector<int64_t> poly_idx_;
    std::vector<size_t> poly_size_;
};

} // namespace

void read_ply(const Source &src, const afm_load_params_t &p, afm_cloud &out) {
    PlyHeader h = parse_header(src);
    Plan plan = make_plan(h, src, p);
    afm_cloud tmp;
    if (h.encoding == PlyEncoding::ascii) {
        AsciiDecoder dec(src, h);
        BodyReader<AsciiDecoder>(dec, h, plan, src, p).run(tmp);
    } else {
        BinaryDecoder dec(src, h.body_offset, h.encoding == PlyEncoding::binary_le ? Endian::little : Endian::big);
        BodyReader<BinaryDecoder>(dec, h, plan, src, p).run(tmp);
    }
    out.xyz.swap(tmp.xyz);
    out.normals.swap(tmp.normals);
    out.labels.swap(tmp.labels);
}

} // namespace io
} // namespace afm
