// insert_scan (octree_insert.h): OctoMap's discretized insertPointCloud,
// on a bitmap instead of hash sets, one descent per voxel, on threads,
// with optional hysteresis and surface margin.
#include "octree_insert.h"

#include "afm_support/parallel.h"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace afmd {

namespace {

using octomap::OcTree;
using octomap::OcTreeKey;
using octomap::OcTreeNode;
using octomap::point3d;

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The keys' box: a bit per voxel of it.
struct KeyBox {
    int lo[3] = {0, 0, 0}, n[3] = {0, 0, 0};
    bool contains(const OcTreeKey &k) const {
        return k[0] >= lo[0] && k[1] >= lo[1] && k[2] >= lo[2] && k[0] < lo[0] + n[0] && k[1] < lo[1] + n[1] &&
               k[2] < lo[2] + n[2];
    }
    size_t index(const OcTreeKey &k) const {
        return static_cast<size_t>(k[0] - lo[0]) +
               static_cast<size_t>(n[0]) * (static_cast<size_t>(k[1] - lo[1]) + static_cast<size_t>(n[1]) * (k[2] - lo[2]));
    }
    OcTreeKey key(size_t i) const {
        const size_t x = i % static_cast<size_t>(n[0]), yz = i / static_cast<size_t>(n[0]);
        const size_t y = yz % static_cast<size_t>(n[1]), z = yz / static_cast<size_t>(n[1]);
        return OcTreeKey(static_cast<octomap::key_type>(lo[0] + static_cast<int>(x)),
                         static_cast<octomap::key_type>(lo[1] + static_cast<int>(y)),
                         static_cast<octomap::key_type>(lo[2] + static_cast<int>(z)));
    }
    size_t cells() const { return static_cast<size_t>(n[0]) * static_cast<size_t>(n[1]) * static_cast<size_t>(n[2]); }
};

struct Bits {
    std::vector<uint64_t> w;
    explicit Bits(size_t cells) : w((cells + 63) / 64, 0) {}
    void set(size_t i) { w[i >> 6] |= uint64_t{1} << (i & 63); }
    bool test(size_t i) const { return (w[i >> 6] >> (i & 63)) & 1; }
};

// dst |= src moved by k bits (k < 0: towards bit 0); bits moved off either
// end are dropped.
void or_shifted(Bits &dst, const Bits &src, long k) {
    const long n = static_cast<long>(src.w.size());
    const long words = (k >= 0 ? k : -k) / 64;
    const unsigned bits = static_cast<unsigned>((k >= 0 ? k : -k) % 64);
    for (long i = 0; i < n; ++i) {
        uint64_t v;
        if (k >= 0) { // bit j of src lands on bit j + k
            const long a = i - words, b = a - 1;
            v = a >= 0 ? src.w[a] << bits : 0;
            if (bits && b >= 0)
                v |= src.w[b] >> (64 - bits);
        } else {
            const long a = i + words, b = a + 1;
            v = a < n ? src.w[a] >> bits : 0;
            if (bits && b < n)
                v |= src.w[b] << (64 - bits);
        }
        dst.w[i] |= v;
    }
}

// The voxels within Chebyshev distance m of a set bit, one axis at a time.
// Moving the flat bitmap by one voxel along x carries a row's last voxel
// onto the next row's first, so the set bits must stay m voxels clear of
// the box's faces (insert_scan's box leaves that margin round every end).
Bits dilate(const Bits &b, const KeyBox &box, int m) {
    Bits cur = b;
    const long step[3] = {1, box.n[0], static_cast<long>(box.n[0]) * box.n[1]};
    for (int a = 0; a < 3; ++a) {
        Bits next = cur;
        for (int d = 1; d <= m; ++d) {
            or_shifted(next, cur, d * step[a]);
            or_shifted(next, cur, -d * step[a]);
        }
        cur = std::move(next);
    }
    return cur;
}

// Beyond this many voxels in the scan's box (32 MB a bitmap), hash sets.
constexpr size_t kMaxBoxCells = size_t{1} << 28;

// Where a ray to the centre of end voxel k stops, and whether k itself is
// hit: OctoMap's computeUpdate, to the float.
bool ray_end(const OcTree &tree, const point3d &o, const OcTreeKey &k, double max_range, point3d &end) {
    const point3d p = tree.keyToCoord(k);
    if (max_range < 0.0 || (p - o).norm() <= max_range) {
        end = p;
        return true;
    }
    end = o + (p - o).normalized() * static_cast<float>(max_range);
    return false;
}

// The free voxels of the ray from o to end into ray, as OctoMap's
// computeRayKeys finds them; false if either end is off the tree. A ray
// shorter than a micrometre (its end cut by a max_range that small) frees
// nothing, as when both ends share a voxel: OctoMap divides by the ray's
// length in float, whose square underflows to 0 below ~1e-19 m, and then
// steps without end past the KeyRay's capacity (an assert, or with NDEBUG
// writes past its buffer). fuzz_afmd_scan found it (issue #21).
bool cast_ray(const OcTree &tree, const point3d &o, const point3d &end, octomap::KeyRay &ray) {
    const double d[3] = {double(end.x()) - o.x(), double(end.y()) - o.y(), double(end.z()) - o.z()};
    if (std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) < 1e-6) {
        ray.reset();
        OcTreeKey a, b;
        return tree.coordToKeyChecked(o, a) && tree.coordToKeyChecked(end, b);
    }
    return tree.computeRayKeys(o, end, ray);
}

// A voxel to update once the tree has grown to hold it: absent (unknown) or
// inside a pruned leaf (known, with that leaf's log-odds).
struct Deferred {
    OcTreeKey key;
    float prev;
    bool known;
};

// Applies the hysteresis to a known voxel updated from prev; true if its
// occupancy changed.
bool settle(OcTreeNode *n, float prev, float thres, float h, float lo, float hi) {
    const float now = n->getLogOdds();
    const bool was = prev >= thres, is = now >= thres;
    if (was == is)
        return false;
    if (h > 0)
        n->setLogOdds(is ? std::min(now + h, hi) : std::max(now - h, lo));
    return true;
}

// Adds delta to every voxel of keys (a set: no key twice). Voxels with a
// leaf at full depth are updated in parallel (distinct leaves, no node
// created); the others after, one by one, through OcTree::updateNode.
// Counts the known voxels whose occupancy changed in st.flips, and appends
// every voxel that became occupied or free (new ones included) to st.
void update_keys(OcTree &tree, const std::vector<OcTreeKey> &keys, float delta, float h, int threads,
                 InsertStats &st) {
    const float thres = tree.getOccupancyThresLog();
    const float lo = tree.getClampingThresMinLog(), hi = tree.getClampingThresMaxLog();
    const unsigned depth = tree.getTreeDepth();
    struct Part {
        std::vector<Deferred> deferred;
        std::vector<OcTreeKey> occupied, freed;
        size_t flips = 0;
        void record(const OcTreeKey &k, bool now_occupied) {
            ++flips;
            (now_occupied ? occupied : freed).push_back(k);
        }
    };
    std::vector<Part> parts(static_cast<size_t>(std::max(threads, 1)));
    afm_support::parallel_for(keys.size(), threads, [&](size_t b, size_t e, int t) {
        Part &part = parts[static_cast<size_t>(t)];
        for (size_t i = b; i < e; ++i) {
            const OcTreeKey &k = keys[i];
            OcTreeNode *n = tree.getRoot();
            unsigned d = 0;
            for (; n && d < depth; ++d) {
                if (!tree.nodeHasChildren(n))
                    break; // a pruned leaf stands for this voxel
                const unsigned pos = octomap::computeChildIdx(k, static_cast<int>(depth - 1 - d));
                n = tree.nodeChildExists(n, pos) ? tree.getNodeChild(n, pos) : nullptr;
            }
            if (!n) {
                part.deferred.push_back({k, 0.f, false});
            } else if (d < depth) {
                part.deferred.push_back({k, n->getLogOdds(), true});
            } else {
                const float prev = n->getLogOdds();
                tree.updateNodeLogOdds(n, delta); // what updateNode does at the leaf
                if (settle(n, prev, thres, h, lo, hi))
                    part.record(k, n->getLogOdds() >= thres);
            }
        }
    });
    for (Part &part : parts) {
        for (const Deferred &q : part.deferred) {
            OcTreeNode *n = tree.updateNode(q.key, delta, true);
            if (!n)
                continue;
            if (q.known ? settle(n, q.prev, thres, h, lo, hi) : n->getLogOdds() >= thres) {
                const bool occupied = n->getLogOdds() >= thres;
                (occupied ? part.occupied : part.freed).push_back(q.key);
                part.flips += q.known;
            }
        }
        st.flips += part.flips;
        st.now_occupied.insert(st.now_occupied.end(), part.occupied.begin(), part.occupied.end());
        st.now_free.insert(st.now_free.end(), part.freed.begin(), part.freed.end());
    }
}

// A KeyRay for this thread, kept: OctoMap's constructor zero-fills room for
// 100 000 keys (600 kB) each time, which a small scan does not need to pay
// for on every insertion. cast_ray resets it before each ray.
octomap::KeyRay &thread_ray() {
    static thread_local octomap::KeyRay ray;
    return ray;
}

// The free and occupied voxels of one scan, as OctoMap's
// computeDiscreteUpdate finds them, with hash sets: for scans whose box
// is too large for a bitmap.
void collect_sparse(const OcTree &tree, const point3d &o, const std::vector<OcTreeKey> &ends, double max_range,
                    int margin, std::vector<OcTreeKey> &free_keys, std::vector<OcTreeKey> &margin_keys,
                    std::vector<OcTreeKey> &occ_keys, size_t &n_ends) {
    octomap::KeySet seen, free_set, occ_set;
    octomap::KeyRay &ray = thread_ray();
    for (const OcTreeKey &k : ends) {
        if (!seen.insert(k).second)
            continue;
        point3d end;
        const bool hit = ray_end(tree, o, k, max_range, end);
        if (cast_ray(tree, o, end, ray))
            free_set.insert(ray.begin(), ray.end());
        if (hit)
            occ_set.insert(k);
    }
    n_ends = seen.size();
    octomap::KeySet near; // the voxels within the margin of a hit
    for (const OcTreeKey &k : occ_set)
        for (int dz = -margin; dz <= margin; ++dz)
            for (int dy = -margin; dy <= margin; ++dy)
                for (int dx = -margin; dx <= margin; ++dx) {
                    const int q[3] = {k[0] + dx, k[1] + dy, k[2] + dz};
                    if (std::min({q[0], q[1], q[2]}) >= 0 && std::max({q[0], q[1], q[2]}) <= 65535)
                        near.insert(OcTreeKey(static_cast<octomap::key_type>(q[0]), static_cast<octomap::key_type>(q[1]),
                                              static_cast<octomap::key_type>(q[2])));
                }
    for (const OcTreeKey &k : free_set)
        if (!occ_set.count(k))
            (margin > 0 && near.count(k) ? margin_keys : free_keys).push_back(k);
    occ_keys.assign(occ_set.begin(), occ_set.end());
}

// The same on a bitmap over the box, the rays cast on threads.
void collect_dense(const OcTree &tree, const point3d &o, const std::vector<OcTreeKey> &ends, const KeyBox &box,
                   double max_range, int margin, int threads, std::vector<OcTreeKey> &free_keys,
                   std::vector<OcTreeKey> &margin_keys, std::vector<OcTreeKey> &occ_keys, size_t &n_ends) {
    std::vector<OcTreeKey> uniq;
    Bits seen(box.cells());
    for (const OcTreeKey &k : ends) {
        const size_t i = box.index(k);
        if (!seen.test(i))
            seen.set(i), uniq.push_back(k);
    }
    n_ends = uniq.size();
    const size_t nt = static_cast<size_t>(std::max(1, threads));
    std::vector<Bits> free_bits(nt, Bits(0));
    std::vector<std::vector<OcTreeKey>> outside(nt); // ray voxels off the box: never expected, kept exact
    std::vector<uint8_t> hit(uniq.size(), 0);
    afm_support::parallel_for(uniq.size(), threads, [&](size_t b, size_t e, int worker) {
        const size_t t = static_cast<size_t>(worker);
        Bits bits(box.cells());
        octomap::KeyRay &ray = thread_ray();
        for (size_t i = b; i < e; ++i) {
            point3d end;
            hit[i] = ray_end(tree, o, uniq[i], max_range, end);
            if (!cast_ray(tree, o, end, ray))
                continue;
            for (const OcTreeKey &k : ray) {
                if (box.contains(k))
                    bits.set(box.index(k));
                else
                    outside[t].push_back(k);
            }
        }
        free_bits[t] = std::move(bits);
    });
    // The occupied end voxels win over free ones (OctoMap's rule).
    Bits occ(box.cells());
    for (size_t i = 0; i < uniq.size(); ++i)
        if (hit[i]) {
            occ.set(box.index(uniq[i]));
            occ_keys.push_back(uniq[i]);
        }
    std::vector<uint64_t> &f = free_bits[0].w;
    for (size_t t = 1; t < nt; ++t)
        for (size_t w = 0; w < f.size(); ++w)
            f[w] |= free_bits[t].w[w];
    const Bits near = margin > 0 ? dilate(occ, box, margin) : Bits(0);
    const auto keys_of = [&](std::vector<OcTreeKey> &out, size_t w, uint64_t bits) {
        while (bits) {
            const int b = __builtin_ctzll(bits);
            bits &= bits - 1;
            out.push_back(box.key(w * 64 + static_cast<size_t>(b)));
        }
    };
    for (size_t w = 0; w < f.size(); ++w) {
        const uint64_t crossed = f[w] & ~occ.w[w], in_margin = margin > 0 ? near.w[w] : 0;
        keys_of(free_keys, w, crossed & ~in_margin);
        keys_of(margin_keys, w, crossed & in_margin);
    }
    octomap::KeySet extra; // off the box, so farther than the margin from every hit
    for (const auto &v : outside)
        for (const OcTreeKey &k : v)
            if (extra.insert(k).second)
                free_keys.push_back(k);
}

} // namespace

void insert_scan(OcTree &tree, const std::vector<float> &xyz, const double origin[3], const InsertParams &p,
                 InsertStats *stats) {
    if (!(p.hysteresis >= 0) || p.threads < 1)
        throw std::invalid_argument("insert_scan: hysteresis must be >= 0 and threads >= 1");
    if (p.surface_margin < 0 || p.surface_margin > 8 || !(p.margin_miss_scale >= 0 && p.margin_miss_scale <= 1))
        throw std::invalid_argument("insert_scan: surface_margin must be in [0, 8] and margin_miss_scale in [0, 1]");
    auto t0 = std::chrono::steady_clock::now();
    const point3d o(static_cast<float>(origin[0]), static_cast<float>(origin[1]), static_cast<float>(origin[2]));
    OcTreeKey ko;
    if (!tree.coordToKeyChecked(o, ko))
        throw std::runtime_error("sensor origin (" + std::to_string(origin[0]) + ", " + std::to_string(origin[1]) +
                                 ", " + std::to_string(origin[2]) + ") m is outside the OctoMap's range");
    // Every ray runs from the origin's voxel to an end voxel, so the box of
    // those holds them all (a voxel of margin for rounding at its faces,
    // and at least the surface margin, which dilate() needs).
    std::vector<OcTreeKey> ends;
    ends.reserve(xyz.size() / 3);
    int lo[3] = {ko[0], ko[1], ko[2]}, hi[3] = {ko[0], ko[1], ko[2]};
    for (size_t i = 0; i + 2 < xyz.size(); i += 3) {
        OcTreeKey k;
        if (!tree.coordToKeyChecked(point3d(xyz[i], xyz[i + 1], xyz[i + 2]), k))
            continue;
        ends.push_back(k);
        for (int a = 0; a < 3; ++a)
            lo[a] = std::min<int>(lo[a], k[a]), hi[a] = std::max<int>(hi[a], k[a]);
    }
    KeyBox box;
    const int pad = std::max(1, p.surface_margin);
    bool clear_of_faces = true; // no end within the margin of the key range's faces
    for (int a = 0; a < 3; ++a) {
        box.lo[a] = std::max(lo[a] - pad, 0);
        box.n[a] = std::min(hi[a] + pad, 65535) - box.lo[a] + 1;
        clear_of_faces = clear_of_faces && lo[a] - pad >= 0 && hi[a] + pad <= 65535;
    }
    std::vector<OcTreeKey> free_keys, margin_keys, occ_keys;
    size_t n_ends = 0;
    if (box.cells() <= kMaxBoxCells && clear_of_faces) {
        collect_dense(tree, o, ends, box, p.max_range, p.surface_margin, p.threads, free_keys, margin_keys, occ_keys,
                      n_ends);
    } else {
        collect_sparse(tree, o, ends, p.max_range, p.surface_margin, free_keys, margin_keys, occ_keys, n_ends);
    }
    const double ms_rays = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    InsertStats st;
    update_keys(tree, free_keys, tree.getProbMissLog(), p.hysteresis, p.threads, st);
    if (p.margin_miss_scale > 0) // each voxel is in one of the three sets: the order is free
        update_keys(tree, margin_keys, tree.getProbMissLog() * p.margin_miss_scale, p.hysteresis, p.threads, st);
    update_keys(tree, occ_keys, tree.getProbHitLog(), p.hysteresis, p.threads, st);
    if (stats) {
        st.end_voxels = n_ends;
        st.free = free_keys.size() + (p.margin_miss_scale > 0 ? margin_keys.size() : 0);
        st.margin = margin_keys.size();
        st.occupied = occ_keys.size();
        st.ms_rays = ms_rays;
        st.ms_update = ms_since(t0);
        *stats = std::move(st);
    }
}

} // namespace afmd
