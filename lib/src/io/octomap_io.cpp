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
#include "io/cursor.h"

#include <octomap/ColorOcTree.h>
#include <octomap/CountingOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include <algorithm>
#include <cmath>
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
                keys.push_back(pack_key(lo[0] + x, lo[1] + y, lo[2] + z));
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

// The voxel centres of sorted packed keys, on the grid of a tree of
// resolution res (OctoMap's keyToCoord).
void centres_of(const std::vector<uint64_t> &keys, double res, afm_cloud &out) {
    octomap::OcTree grid(res); // only its keyToCoord: no node is made
    std::vector<float> xyz;
    xyz.reserve(keys.size() * 3);
    for (uint64_t k : keys)
        for (int a = 0; a < 3; ++a)
            xyz.push_back(static_cast<float>(grid.keyToCoord(static_cast<octomap::key_type>(k >> (16 * a)))));
    out.xyz.swap(xyz);
    out.normals.clear();
}

template <typename Tree, typename Occupied>
void collect(const Tree &t, Occupied occupied, const Source &src, const afm_load_params_t &p, afm_cloud &out) {
    centres_of(collect_keys(t, occupied, src.name, p.max_points), t.getResolution(), out);
}

} // namespace

std::vector<uint64_t> occupied_keys(const octomap::OcTree &tree, const std::string &name, uint64_t max_points) {
    return collect_keys(tree, [](const octomap::OcTree &t, const octomap::OcTreeNode &n) { return t.isNodeOccupied(n); },
                        name, max_points);
}

void cloud_from_keys(const std::vector<uint64_t> &keys, double resolution, afm_cloud &out) {
    afm_cloud tmp;
    centres_of(keys, resolution, tmp);
    out.xyz.swap(tmp.xyz);
    out.normals.clear();
    out.labels.clear();
    out.has_origin = false;
}

void cloud_from_octree(const octomap::OcTree &tree, const std::string &name, uint64_t max_points, afm_cloud &out) {
    cloud_from_keys(occupied_keys(tree, name, max_points), tree.getResolution(), out);
}

std::unique_ptr<octomap::OcTree> read_octree(const Source &src) {
    const char *name = src.name.c_str();
    OmHeader h = parse_header(src);
    if (h.kind == Kind::ot && h.id != "OcTree")
        fail(AFM_EUNSUPPORTED, "%s: OcTree type '%s', expected OcTree", name, excerpt(h.id).c_str());
    StructureCheck check(src, h.data_offset, h.kind == Kind::ot ? ot_node_bytes(h.id) : 0);
    const uint64_t nodes = h.size == 0 ? 0 : (h.kind == Kind::bt ? check.bt() : check.ot());
    if (nodes != h.size)
        fail(AFM_EFORMAT, "%s: the header says %llu nodes but the data holds %llu", name,
             static_cast<unsigned long long>(h.size), static_cast<unsigned long long>(nodes));
    auto tree = std::make_unique<octomap::OcTree>(h.res);
    if (h.size == 0)
        return tree;
    MemBuf buf(src.data + h.data_offset, check.end() - h.data_offset);
    std::istream in(&buf);
    try {
        if (h.kind == Kind::bt)
            tree->readBinaryData(in);
        else
            tree->readData(in);
    } catch (const std::exception &e) {
        fail(AFM_EFORMAT, "%s: OctoMap failed: %s", name, e.what());
    }
    if (!in || tree->size() != h.size)
        fail(AFM_EFORMAT, "%s: OctoMap could not read the tree", name);
    return tree;
}

void read_octomap(const Source &src, afm_format_t fmt, const afm_load_params_t &p, afm_cloud &out) {
    (void)fmt; // the first line says .bt or .ot; both values select this reader
    const char *name = src.name.c_str();
    OmHeader h = parse_header(src);
    if (h.size == 0)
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
    StructureCheck check(src, h.data_offset, node_bytes);
    uint64_t nodes = h.kind == Kind::bt ? check.bt() : check.ot();
    if (nodes != h.size)
        fail(AFM_EFORMAT, "%s: the header says %llu nodes but the data holds %llu", name,
             static_cast<unsigned long long>(h.size), static_cast<unsigned long long>(nodes));

    // OctoMap reads only the checked node bytes. The header was parsed
    // above, so its readData entry points are used rather than readBinary
    // and AbstractOcTree::read, which also print progress to stderr.
    MemBuf buf(src.data + h.data_offset, check.end() - h.data_offset);
    std::istream in(&buf);
    afm_cloud tmp;
    try {
        if (h.kind == Kind::bt) {
            octomap::OcTree tree(h.res);
            tree.readBinaryData(in);
            if (!in || tree.size() != h.size)
                fail(AFM_EFORMAT, "%s: OctoMap could not read the .bt data", name);
            collect(tree, [](const octomap::OcTree &t, const octomap::OcTreeNode &n) { return t.isNodeOccupied(n); },
                    src, p, tmp);
        } else {
            std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::createTree(h.id, h.res));
            if (!tree)
                fail(AFM_EUNSUPPORTED, "%s: OctoMap cannot create an OcTree of type '%s'", name, h.id.c_str());
            tree->readData(in);
            if (!in || tree->size() != h.size)
                fail(AFM_EFORMAT, "%s: OctoMap could not read the .ot data", name);
            auto occ = [](const auto &t, const auto &n) { return t.isNodeOccupied(n); };
            if (auto *t = dynamic_cast<octomap::OcTree *>(tree.get()))
                collect(*t, occ, src, p, tmp);
            else if (auto *t = dynamic_cast<octomap::ColorOcTree *>(tree.get()))
                collect(*t, occ, src, p, tmp);
            else if (auto *t = dynamic_cast<octomap::OcTreeStamped *>(tree.get()))
                collect(*t, occ, src, p, tmp);
            else if (auto *t = dynamic_cast<octomap::CountingOcTree *>(tree.get()))
                // Not an occupancy tree: a leaf that counted a hit is occupied.
                collect(*t, [](const auto &, const auto &n) { return n.getCount() > 0; }, src, p, tmp);
            else
                fail(AFM_EUNSUPPORTED, "%s: OcTree type '%s' is not an occupancy tree", name, h.id.c_str());
        }
    } catch (const Error &) {
        throw;
    } catch (const std::bad_alloc &) {
        throw;
    } catch (const std::exception &e) {
        fail(AFM_EFORMAT, "%s: OctoMap failed: %s", name, e.what());
    }
    out.xyz.swap(tmp.xyz);
    out.normals.clear();
}

} // namespace io
} // namespace afm
