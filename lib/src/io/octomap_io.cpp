// OctoMap reader: .bt (binary occupancy OcTree) and .ot (full tree, any
// type OctoMap can create). Occupied leaves become points at the centres of
// the finest voxels they cover.
//
// OctoMap's parsers trust their input: a truncated or hand-made stream reads
// uninitialised bytes, recurses without a depth limit and prints to stderr.
// So the header and the whole node structure are checked here first, and
// OctoMap only ever sees streams known to be complete and well formed.
// Formats: OctoMap's AbstractOcTree::readHeader, OccupancyOcTreeBase::
// readBinaryNode (2 bits per child) and OcTreeBaseImpl::readNodesRecurs
// (node data, then a child bitmask byte), version 1.9.
#include "afm/octomap.h"
#include "io/cursor.h"

#include <octomap/ColorOcTree.h>
#include <octomap/CountingOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <streambuf>

namespace afm {
namespace io {
namespace {

constexpr unsigned kMaxDepth = 16; // OctoMap keys are 16 bits per axis

// A read-only streambuf over the Source's bytes, so OctoMap reads them
// without a second copy of the file in memory.
class MemBuf : public std::streambuf {
  public:
    MemBuf(const uint8_t *p, size_t n) {
        char *b = const_cast<char *>(reinterpret_cast<const char *>(p)); // never written: no overflow/putback
        setg(b, b, b + n);
    }

  protected:
    pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override {
        if (!(which & std::ios_base::in))
            return pos_type(off_type(-1));
        off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback();
        off_type to = base + off;
        if (to < 0 || to > egptr() - eback())
            return pos_type(off_type(-1));
        setg(eback(), eback() + to, egptr());
        return pos_type(to);
    }
    pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
        return seekoff(off_type(pos), std::ios_base::beg, which);
    }
};

enum class Kind { bt, ot };

struct OmHeader {
    Kind kind = Kind::bt;
    std::string id;
    uint64_t size = 0; // nodes, as the header says
    double res = 0;
    size_t data_offset = 0;
};

const char kBtMagic[] = "# Octomap OcTree binary file";
const char kOtMagic[] = "# Octomap OcTree file";

// Accepts a strict subset of what AbstractOcTree::readHeader accepts (so
// every file afm reads, OctoMap reads the same way): lines "id X",
// "size N", "res R", "# comments", blank lines, then "data".
OmHeader parse_header(const Source &src) {
    const char *name = src.name.c_str();
    OmHeader h;
    LineReader lr(src);
    std::string_view line;
    std::vector<std::string_view> tok;
    if (!lr.next(line))
        fail(AFM_EFORMAT, "%s: empty OctoMap file", name);
    if (line.substr(0, sizeof kBtMagic - 1) == kBtMagic)
        h.kind = Kind::bt;
    else if (line.substr(0, sizeof kOtMagic - 1) == kOtMagic)
        h.kind = Kind::ot;
    else
        fail(AFM_EFORMAT, "%s: line 1: not an OctoMap file (expected \"%s\" or \"%s\")", name, kBtMagic, kOtMagic);
    bool have_size = false;
    for (;;) {
        if (!lr.next(line))
            fail(AFM_EFORMAT, "%s: the OctoMap header has no \"data\" line", name);
        const size_t ln = lr.line_no();
        split(line, tok, 2);
        if (tok.empty() || tok[0][0] == '#')
            continue;
        if (tok[0] == "data" && tok.size() == 1)
            break;
        if (tok.size() != 2)
            fail(AFM_EFORMAT, "%s: line %zu: expected \"id\", \"size\" or \"res\" and one value", name, ln);
        if (tok[0] == "id") {
            h.id = std::string(tok[1]);
        } else if (tok[0] == "size") {
            if (!parse_uint(tok[1], h.size) || h.size > 0xffffffffull)
                fail(AFM_EFORMAT, "%s: line %zu: bad node count '%s'", name, ln, excerpt(tok[1]).c_str());
            have_size = true;
        } else if (tok[0] == "res") {
            // OctoMap itself only refuses res <= 0; a resolution beyond a
            // kilometre or below a micrometre is not a map of a room.
            if (!parse_double(tok[1], h.res) || !(h.res >= 1e-6 && h.res <= 1e3))
                fail(AFM_EFORMAT, "%s: line %zu: resolution '%s' is not in [1e-6, 1000] m", name, ln,
                     excerpt(tok[1]).c_str());
        } else {
            fail(AFM_EFORMAT, "%s: line %zu: unknown OctoMap header keyword '%s'", name, ln, excerpt(tok[0]).c_str());
        }
    }
    if (h.id == "1")
        h.id = "OcTree"; // the deprecated id OctoMap still maps
    if (h.id.empty())
        fail(AFM_EFORMAT, "%s: the OctoMap header has no id line", name);
    if (h.res == 0)
        fail(AFM_EFORMAT, "%s: the OctoMap header has no res line", name);
    if (!have_size)
        fail(AFM_EFORMAT, "%s: the OctoMap header has no size line", name);
    h.data_offset = lr.pos();
    return h;
}

// Walks the node structure exactly as OctoMap will read it, checking that
// every byte is present and no node is deeper than 16. Returns the number of
// nodes. Recursion is bounded by the depth limit.
class StructureCheck {
  public:
    StructureCheck(const Source &src, size_t pos, size_t node_bytes) : cur_(src, pos), node_bytes_(node_bytes) {}

    uint64_t bt() {
        bt_node(0);
        return nodes_ + 1;
    }
    uint64_t ot() {
        ot_node(0);
        return nodes_ + 1;
    }
    size_t end() const { return cur_.pos(); }

  private:
    // .bt: two bytes, 2 bits per child: 01 free leaf, 10 occupied leaf,
    // 11 inner node (read next, depth first, in child order).
    void bt_node(unsigned depth) {
        const uint8_t *b = cur_.take(2, "an OcTree node");
        unsigned inner = 0;
        for (unsigned i = 0; i < 8; ++i) {
            unsigned code = (b[i / 4] >> (2 * (i % 4))) & 3u;
            if (code != 0)
                ++nodes_;
            if (code == 3)
                ++inner;
        }
        if (inner > 0 && depth + 1 >= kMaxDepth)
            fail(AFM_EFORMAT, "%s: byte offset %zu: OcTree node deeper than %u levels", cur_.source().name.c_str(),
                 cur_.pos() - 2, kMaxDepth);
        for (unsigned i = 0; i < inner; ++i)
            bt_node(depth + 1);
    }
    // .ot: the node's data, then one byte with a bit per existing child.
    void ot_node(unsigned depth) {
        cur_.take(node_bytes_, "an OcTree node's value");
        uint8_t mask = *cur_.take(1, "an OcTree node's child mask");
        if (mask != 0 && depth >= kMaxDepth)
            fail(AFM_EFORMAT, "%s: byte offset %zu: OcTree node deeper than %u levels", cur_.source().name.c_str(),
                 cur_.pos() - 1, kMaxDepth);
        for (unsigned i = 0; i < 8; ++i)
            if (mask & (1u << i)) {
                ++nodes_;
                ot_node(depth + 1);
            }
    }

    Cursor cur_;
    size_t node_bytes_;
    uint64_t nodes_ = 0;
};

// Bytes of one node's data in a .ot of the given tree type (each node type's
// readData), or 0 for a type afm does not know.
size_t ot_node_bytes(const std::string &id) {
    if (id == "OcTree" || id == "OcTreeStamped") // float log-odds (stamps are not saved)
        return sizeof(float);
    if (id == "ColorOcTree") // float log-odds, then r, g, b
        return sizeof(float) + 3;
    if (id == "OcTreeBase") // CountingOcTree registers under its base's name: a count
        return sizeof(unsigned);
    return 0;
}

// Appends the packed keys of the finest voxels of a leaf at `depth` around
// key k (the key of a node at depth d < 16 is its centre; it covers
// 2^(16-d) keys per axis).
void emit_leaf(const octomap::OcTreeKey &k, unsigned depth, std::vector<uint64_t> &keys) {
    const unsigned half = depth >= kMaxDepth ? 0 : 1u << (kMaxDepth - 1 - depth);
    const unsigned lo[3] = {k[0] - half, k[1] - half, k[2] - half};
    const unsigned side = depth >= kMaxDepth ? 1 : 2 * half;
    for (unsigned x = 0; x < side; ++x)
        for (unsigned y = 0; y < side; ++y)
            for (unsigned z = 0; z < side; ++z)
                keys.push_back(afm_octomap_key(lo[0] + x, lo[1] + y, lo[2] + z));
}

template <typename Tree, typename Occupied>
std::vector<uint64_t> collect_keys(const Tree &t, Occupied occupied, const std::string &name, uint64_t max_points) {
    // Count first: one leaf near the root stands for up to 8^15 voxels.
    uint64_t total = 0;
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
        if (occupied(t, *it)) {
            uint64_t v = uint64_t(1) << (3 * (kMaxDepth - it.getDepth()));
            total += v;
            if (total > max_points)
                fail(AFM_ERANGE, "%s: the occupied voxels are more than max_points = %llu", name.c_str(),
                     static_cast<unsigned long long>(max_points));
        }
    if (total == 0)
        fail(AFM_EEMPTY, "%s: the OcTree has no occupied voxel", name.c_str());
    std::vector<uint64_t> keys;
    keys.reserve(static_cast<size_t>(total));
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
        if (occupied(t, *it))
            emit_leaf(it.getKey(), it.getDepth(), keys);
    std::sort(keys.begin(), keys.end());
    return keys;
}

// The voxel centres of packed keys[n], on the grid of a tree of resolution
// res (OctoMap's keyToCoord).
void centres_of(const uint64_t *keys, size_t n, double res, afm_cloud &out) {
    octomap::OcTree grid(res); // only its keyToCoord: no node is made
    std::vector<float> xyz;
    xyz.reserve(n * 3);
    for (size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
            xyz.push_back(static_cast<float>(grid.keyToCoord(static_cast<octomap::key_type>(keys[i] >> (16 * a)))));
    out.xyz.swap(xyz);
    out.normals.clear();
}

// A file's header and where its checked node data end.
struct Checked {
    OmHeader h;
    size_t end = 0; // one past the last node byte (data_offset when there are none)
};

// The header, the tree type and the whole node structure, checked before
// OctoMap reads a byte. With allow_empty false a tree without nodes is
// AFM_EEMPTY (a cloud needs points; a program restoring its tree takes an
// empty one).
Checked check_file(const Source &src, bool allow_empty) {
    const char *name = src.name.c_str();
    Checked c;
    c.h = parse_header(src);
    OmHeader &h = c.h;
    if (h.size == 0 && !allow_empty)
        fail(AFM_EEMPTY, "%s: the OcTree has no nodes", name);
    size_t node_bytes = 0;
    // A .bt holds only occupancy bits, the same for every occupancy tree
    // type (AbstractOccupancyOcTree::writeBinary), so any id reads as OcTree.
    if (h.kind == Kind::ot) {
        node_bytes = ot_node_bytes(h.id);
        if (node_bytes == 0)
            fail(AFM_EUNSUPPORTED, "%s: OcTree type '%s' (afm reads OcTree, OcTreeStamped, ColorOcTree, "
                                   "CountingOcTree)",
                 name, excerpt(h.id).c_str());
    }
    c.end = h.data_offset;
    if (h.size == 0)
        return c;
    StructureCheck check(src, h.data_offset, node_bytes);
    uint64_t nodes = h.kind == Kind::bt ? check.bt() : check.ot();
    if (nodes != h.size)
        fail(AFM_EFORMAT, "%s: the header says %llu nodes but the data holds %llu", name,
             static_cast<unsigned long long>(h.size), static_cast<unsigned long long>(nodes));
    c.end = check.end();
    return c;
}

// The occupied finest voxels of a tree file, packed and sorted; *res
// receives the tree's resolution.
std::vector<uint64_t> occupied_keys(const Source &src, uint64_t max_points, double *res) {
    const char *name = src.name.c_str();
    const Checked c = check_file(src, false);
    const OmHeader &h = c.h;
    *res = h.res;
    // OctoMap reads only the checked node bytes. The header was parsed
    // above, so its readData entry points are used rather than readBinary
    // and AbstractOcTree::read, which also print progress to stderr.
    MemBuf buf(src.data + h.data_offset, c.end - h.data_offset);
    std::istream in(&buf);
    const std::string &nm = src.name;
    try {
        if (h.kind == Kind::bt) {
            octomap::OcTree tree(h.res);
            tree.readBinaryData(in);
            if (!in || tree.size() != h.size)
                fail(AFM_EFORMAT, "%s: OctoMap could not read the .bt data", name);
            return collect_keys(
                tree, [](const octomap::OcTree &t, const octomap::OcTreeNode &n) { return t.isNodeOccupied(n); }, nm,
                max_points);
        }
        std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::createTree(h.id, h.res));
        if (!tree)
            fail(AFM_EUNSUPPORTED, "%s: OctoMap cannot create an OcTree of type '%s'", name, h.id.c_str());
        tree->readData(in);
        if (!in || tree->size() != h.size)
            fail(AFM_EFORMAT, "%s: OctoMap could not read the .ot data", name);
        auto occ = [](const auto &t, const auto &n) { return t.isNodeOccupied(n); };
        if (auto *t = dynamic_cast<octomap::OcTree *>(tree.get()))
            return collect_keys(*t, occ, nm, max_points);
        if (auto *t = dynamic_cast<octomap::ColorOcTree *>(tree.get()))
            return collect_keys(*t, occ, nm, max_points);
        if (auto *t = dynamic_cast<octomap::OcTreeStamped *>(tree.get()))
            return collect_keys(*t, occ, nm, max_points);
        if (auto *t = dynamic_cast<octomap::CountingOcTree *>(tree.get()))
            // Not an occupancy tree: a leaf that counted a hit is occupied.
            return collect_keys(*t, [](const auto &, const auto &n) { return n.getCount() > 0; }, nm, max_points);
        fail(AFM_EUNSUPPORTED, "%s: OcTree type '%s' is not an occupancy tree", name, h.id.c_str());
    } catch (const Error &) {
        throw;
    } catch (const std::bad_alloc &) {
        throw;
    } catch (const std::exception &e) {
        fail(AFM_EFORMAT, "%s: OctoMap failed: %s", name, e.what());
    }
}

} // namespace

void read_octomap(const Source &src, afm_format_t fmt, const afm_load_params_t &p, afm_cloud &out) {
    (void)fmt; // the first line says .bt or .ot; both values select this reader
    double res = 0;
    const std::vector<uint64_t> keys = occupied_keys(src, p.max_points, &res);
    afm_cloud tmp;
    centres_of(keys.data(), keys.size(), res, tmp);
    out.xyz.swap(tmp.xyz);
    out.normals.clear();
}

} // namespace io
} // namespace afm

using afm::fail;

extern "C" {

int afm_octomap_check(const void *data, size_t size, const char *name, afm_octomap_info_t *info) {
    return afm::guard([&] {
        if (!data || !info)
            fail(AFM_EINVAL, "afm_octomap_check: NULL argument");
        const afm::io::Source src{static_cast<const uint8_t *>(data), size, name ? name : "<buffer>"};
        const afm::io::Checked c = afm::io::check_file(src, true);
        afm_octomap_info_t out;
        std::memset(&out, 0, sizeof out);
        out.binary = c.h.kind == afm::io::Kind::bt ? 1 : 0;
        std::snprintf(out.type, sizeof out.type, "%s", c.h.id.c_str());
        out.nodes = c.h.size;
        out.resolution = c.h.res;
        out.data_offset = c.h.data_offset;
        out.data_size = c.end - c.h.data_offset;
        *info = out;
    });
}

int afm_octomap_occupied_keys(const void *data, size_t size, const char *name, uint64_t max_points, uint64_t **keys,
                              size_t *n) {
    return afm::guard([&] {
        if (!data || !keys || !n)
            fail(AFM_EINVAL, "afm_octomap_occupied_keys: NULL argument");
        const afm::io::Source src{static_cast<const uint8_t *>(data), size, name ? name : "<buffer>"};
        double res = 0;
        const std::vector<uint64_t> k = afm::io::occupied_keys(src, max_points, &res);
        auto *out = static_cast<uint64_t *>(std::malloc(k.size() * sizeof(uint64_t)));
        if (!out)
            throw std::bad_alloc();
        std::memcpy(out, k.data(), k.size() * sizeof(uint64_t));
        *keys = out;
        *n = k.size();
    });
}

afm_cloud_t *afm_cloud_from_octomap_keys(const uint64_t *keys, size_t n, double resolution) {
    return afm::guard_ptr<afm_cloud_t>([&]() -> afm_cloud_t * {
        if (!keys || n == 0)
            fail(AFM_EINVAL, "afm_cloud_from_octomap_keys: no keys");
        if (!(resolution >= 1e-6 && resolution <= 1e3))
            fail(AFM_EINVAL, "afm_cloud_from_octomap_keys: resolution %g is not in [1e-6, 1000] m", resolution);
        for (size_t i = 0; i < n; ++i)
            if (keys[i] >> 48)
                fail(AFM_EINVAL, "afm_cloud_from_octomap_keys: key %zu (%#llx) is not a packed OctoMap key", i,
                     static_cast<unsigned long long>(keys[i]));
        std::unique_ptr<afm_cloud> c(new afm_cloud);
        afm::io::centres_of(keys, n, resolution, *c);
        return c.release();
    });
}

} // extern "C"
