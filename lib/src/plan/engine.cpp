// The A* engine (thesis §7.4.1, eq. 7.2 as afm/plan.h defines the path
// cost): 8-connected moves on a grid padded with blocked cells, buffers
// kept between queries and stamped per query so that a query never clears
// a million-cell array.
//
// The open list is a ring of buckets of the key f. With the heuristic
// (1 − ε)·octile every step's reduced cost is at least ε·res, so with
// buckets that narrow every node of the lowest bucket is already final
// (Dinitz's rule) and buckets are plain FIFO arrays: O(1) per push and pop
// and exact. Only when w is so large that the ring would need more than
// 2^16 buckets are there fewer, wider ones, the lowest a 4-ary heap. On a million
// cells this is about twice as fast as a binary heap. With a social cost
// (w > 0) a path is searched from both ends at once (search_both).
//
// The two readings of eq. 7.2 (afm/plan.h). The line reading's step cost
// ℓ·(1 + w·(g_S(u) + g_S(v))/2) is the same both ways. The cell reading
// charges ℓ + w·g_S(v) for entering v, which is not: u→v and v→u differ by
// w·(g_S(v) − g_S(u)). But along any path s = u0, u1, …, un = t
//     Σ (ℓ + w·g_S(u_i+1)) = Σ (ℓ + w·(g_S(u_i) + g_S(u_i+1))/2) + (w/2)·(g_S(t) − g_S(s)),
// the last term fixed by the ends alone. So the search runs on the
// symmetric step cost ℓ + w·(g_S(u) + g_S(v))/2, whose minimal paths are
// exactly those of the cell reading, and adds (w/2)·(g_S(t) − g_S(s)) to
// the costs it reports (end_correction). Every step of it still costs at
// least ℓ, so the heuristic below stays admissible and consistent, every
// reduced step cost stays at least kEps·ℓ, and Dinitz's rule, the FIFO
// buckets and the bidirectional search (both sides on the one symmetric
// graph) hold unchanged; only the dearest step, which sizes the ring, is
// ℓ_max + 10·w instead of ℓ_max·(1 + 10·w). The reading is a template
// parameter of the inner loops (step_cost), so the line reading's loop is
// the one it was before the cell reading came.
#include "plan/planner_impl.h"

#include "common/internal.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>

namespace afm {
namespace plan {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
constexpr size_t kMaxBuckets = 1 << 16;
template <int d> using Dir = std::integral_constant<int, d>;

// Heap order: the smallest f first; among equal f, the largest g (the node
// nearer the goal), which expands fewer cells on plateaus. Every key is a
// pure function of the grid, so the order, and the path, is deterministic.
struct Worse {
    template <typename T> bool operator()(const T &a, const T &b) const {
        return a.f > b.f || (a.f == b.f && a.g < b.g);
    }
};

// A 4-ary min-heap of items under Worse: half the levels of a binary heap,
// and the four children of a node share a cache line.
template <typename T> void heap_push(std::vector<T> &h, const T &it) {
    size_t i = h.size();
    h.push_back(it);
    while (i > 0) {
        const size_t p = (i - 1) / 4;
        if (!Worse()(h[p], it))
            break;
        h[i] = h[p];
        i = p;
    }
    h[i] = it;
}

template <typename T> void sift_down(std::vector<T> &h, size_t i) {
    const size_t n = h.size();
    const T it = h[i];
    for (;;) {
        const size_t c0 = 4 * i + 1;
        if (c0 >= n)
            break;
        size_t best = c0;
        const size_t cend = std::min(c0 + 4, n);
        for (size_t c = c0 + 1; c < cend; ++c)
            if (Worse()(h[best], h[c]))
                best = c;
        if (!Worse()(it, h[best]))
            break;
        h[i] = h[best];
        i = best;
    }
    h[i] = it;
}

template <typename T> T heap_pop(std::vector<T> &h) {
    const T top = h.front();
    h.front() = h.back();
    h.pop_back();
    if (!h.empty())
        sift_down(h, 0);
    return top;
}

template <typename T> void heapify(std::vector<T> &h) {
    if (h.size() < 2)
        return;
    for (size_t i = (h.size() - 2) / 4 + 1; i-- > 0;)
        sift_down(h, i);
}

} // namespace

Engine::Engine(const afm_grid_t &obstacles, const afm_grid_t *social) {
    check_grid(&obstacles, "obstacle");
    nx_ = obstacles.nx;
    ny_ = obstacles.ny;
    if ((long long)(nx_ + 2) * (long long)(ny_ + 2) >= (1LL << 31))
        fail(AFM_EINVAL, "planner: %d x %d cells exceeds the planner's limit of 2^31", nx_, ny_);
    W_ = nx_ + 2;
    res_ = obstacles.resolution;
    ox_ = obstacles.origin_x;
    oy_ = obstacles.origin_y;
    const size_t n = size_t(nx_) * size_t(ny_), np = size_t(W_) * size_t(ny_ + 2);
    nodes_.assign(np, Node{{0.0, 0.0}, {kBlocked, kBlocked}, 0.0f, {0, 0}});
    obst_cells_.resize(n);
    for (int iy = 0; iy < ny_; ++iy)
        for (int ix = 0; ix < nx_; ++ix) {
            const size_t i = size_t(iy) * size_t(nx_) + size_t(ix);
            const bool free = cell_free(obstacles.cells[i]);
            Node &nd = nodes_[size_t(iy + 1) * size_t(W_) + size_t(ix + 1)];
            nd.stamp[0] = nd.stamp[1] = free ? 0u : kBlocked;
            obst_cells_[i] = free ? 0.0f : 1.0f;
        }
    obst_view_ = obstacles;
    obst_view_.cells = obst_cells_.data();
    social_view_ = obst_view_;
    set_social(social);
}

void Engine::set_social(const afm_grid_t *social) {
    const size_t n = size_t(nx_) * size_t(ny_);
    std::vector<float> cells(n, 0.0f);
    if (social) {
        check_grid(social, "social cost");
        if (!same_geometry(*social, obst_view_))
            fail(AFM_EMISMATCH,
                 "social cost grid: %d x %d cells of %g m at (%g, %g), the obstacle grid has %d x %d of %g m at "
                 "(%g, %g)",
                 social->nx, social->ny, social->resolution, social->origin_x, social->origin_y, nx_, ny_, res_, ox_,
                 oy_);
        for (size_t i = 0; i < n; ++i) {
            const float v = social->cells[i];
            if (!(v >= 0.0f && v <= float(AFM_PLAN_SOCIAL_MAX)))
                fail(AFM_EINVAL, "social cost grid: cell (%d, %d) holds %g, expected a value in [0, %g]",
                     int(i % size_t(nx_)), int(i / size_t(nx_)), double(v), AFM_PLAN_SOCIAL_MAX);
            cells[i] = v;
        }
    }
    for (int iy = 0; iy < ny_; ++iy)
        for (int ix = 0; ix < nx_; ++ix)
            nodes_[size_t(iy + 1) * size_t(W_) + size_t(ix + 1)].social = cells[size_t(iy) * size_t(nx_) + size_t(ix)];
    social_cells_.swap(cells);
    social_view_ = obst_view_;
    social_view_.cells = social_cells_.data();
}

uint32_t Engine::node_of(const double xy[2], const char *what) const {
    int ix, iy;
    if (afm_grid_cell_of(&obst_view_, xy[0], xy[1], &ix, &iy) != AFM_OK)
        fail(AFM_ERANGE, "%s (%g, %g) is outside the map [%g, %g] x [%g, %g]", what, xy[0], xy[1], ox_,
             ox_ + nx_ * res_, oy_, oy_ + ny_ * res_);
    const uint32_t node = uint32_t(iy + 1) * uint32_t(W_) + uint32_t(ix + 1);
    if (blocked(node))
        fail(AFM_EINVAL, "%s (%g, %g) lies in the blocked cell (%d, %d)", what, xy[0], xy[1], ix, iy);
    return node;
}

void Engine::node_xy(uint32_t node, double *x, double *y) const {
    const int ix = int(node % uint32_t(W_)) - 1, iy = int(node / uint32_t(W_)) - 1;
    *x = ox_ + (ix + 0.5) * res_;
    *y = oy_ + (iy + 0.5) * res_;
}

void Engine::begin() {
    expanded_ = 0;
    if (gen_ >= 0x7ffffffdu) { // stamps would wrap: start again from clean stamps
        for (Node &n : nodes_)
            for (uint32_t &st : n.stamp)
                if (st != kBlocked)
                    st = 0;
        gen_ = 0;
    }
    ++gen_;
}

// The open list when every step's reduced cost c(u, v) − h(u) + h(v) is at
// least Δ, the bucket width (Dinitz 1978; Thorup's "Dial with wide
// buckets"): every node in the lowest non-empty bucket already has its final
// g, so a bucket is a plain FIFO and no ordering is needed. Ring of K
// buckets; nothing is ever pushed more than K − 1 buckets ahead.
class FifoQueue {
  public:
    // K must be a power of two.
    FifoQueue(std::vector<std::vector<uint32_t>> &b, double delta, size_t K)
        : b_(b), inv_(1.0 / delta), mask_(K - 1) {
        if (b_.size() < K)
            b_.resize(K);
        for (size_t k = 0; k < K; ++k)
            b_[k].clear();
    }
    void start(double f) { cur_ = uint64_t(f * inv_); }
    void push(double f, float, uint32_t node) {
        uint64_t k = uint64_t(f * inv_);
        if (k < cur_) // only by rounding
            k = cur_;
        b_[k & mask_].push_back(node);
        ++queued_;
    }
    bool pop(uint32_t *node) {
        if (queued_ == 0)
            return false;
        for (;;) {
            std::vector<uint32_t> &b = b_[cur_ & mask_];
            if (i_ < b.size()) {
                *node = b[i_++];
                --queued_;
                return true;
            }
            b.clear();
            i_ = 0;
            ++cur_;
        }
    }
    bool empty() const { return queued_ == 0; }
    // The node the next pop returns if it is in the current bucket, else
    // UINT32_MAX: for prefetching its neighbourhood.
    uint32_t peek() const {
        const std::vector<uint32_t> &b = b_[cur_ & mask_];
        return i_ < b.size() ? b[i_] : UINT32_MAX;
    }
    // A lower bound on every key still queued (the queue must not be empty).
    double lower() {
        while (i_ >= b_[cur_ & mask_].size()) {
            b_[cur_ & mask_].clear();
            i_ = 0;
            ++cur_;
        }
        return double(cur_) / inv_;
    }

  private:
    std::vector<std::vector<uint32_t>> &b_;
    double inv_;
    uint64_t mask_;
    uint64_t cur_ = 0;
    size_t i_ = 0, queued_ = 0;
};

// The open list for any step costs: the same ring of buckets, but the
// lowest bucket is a 4-ary heap on (f, larger g first), so the order is
// exactly a priority queue's. Used when Δ would need too many buckets.
template <typename Item> class HeapQueue {
  public:
    HeapQueue(std::vector<std::vector<Item>> &b, std::vector<Item> &heap, double delta, size_t K)
        : b_(b), heap_(heap), inv_(1.0 / delta), K_(K) {
        if (b_.size() < K_)
            b_.resize(K_);
        for (size_t k = 0; k < K_; ++k)
            b_[k].clear();
        heap_.clear();
    }
    void start(double f) { cur_ = uint64_t(f * inv_); }
    void push(double f, float g, uint32_t node) {
        const Item it{f, g, node};
        const uint64_t k = uint64_t(f * inv_);
        if (k <= cur_)
            heap_push(heap_, it);
        else
            b_[k % K_].push_back(it);
        ++queued_;
    }
    bool pop(uint32_t *node) {
        if (queued_ == 0)
            return false;
        while (heap_.empty()) {
            ++cur_;
            std::vector<Item> &b = b_[cur_ % K_];
            if (!b.empty()) {
                heap_.swap(b);
                heapify(heap_);
            }
        }
        *node = heap_pop(heap_).node;
        --queued_;
        return true;
    }

  private:
    std::vector<std::vector<Item>> &b_;
    std::vector<Item> &heap_;
    double inv_;
    size_t K_;
    uint64_t cur_ = 0;
    size_t queued_ = 0;
};

// The heuristic of A*: (1 − kEps) times the octile distance. Admissible and
// consistent like the octile distance itself (no metre costs less than 1),
// and it leaves every step a reduced cost of at least kEps·ℓ >= kEps·res,
// which lets the FIFO buckets above replace a heap (Δ = kEps·res). The
// price is a slightly wider search when w = 0; the heap it saves is worth
// far more on a million cells.
constexpr double kEps = 0.03125;

// How many FIFO buckets (a power of two) a search at weight w needs: a push
// lands at most c_max (the dearest step) plus the heuristic's growth ahead
// of the key just popped, in buckets of the least reduced step cost.
void Engine::set_reading(int reading) {
    if (reading != AFM_PLAN_COST_LINE && reading != AFM_PLAN_COST_CELL)
        fail(AFM_EINVAL, "planner: cost reading %d, expected AFM_PLAN_COST_LINE (0) or AFM_PLAN_COST_CELL (1)",
             reading);
    reading_ = reading;
}

double Engine::end_correction(uint32_t s, uint32_t t, double w) const {
    if (reading_ != AFM_PLAN_COST_CELL)
        return 0.0;
    return 0.5 * w * (double(nodes_[t].social) - double(nodes_[s].social));
}

double Engine::dearest_step(double w) const {
    const double l = res_ * kSqrt2; // a diagonal between two cells of the largest g_S
    return reading_ == AFM_PLAN_COST_CELL ? l + w * AFM_PLAN_SOCIAL_MAX : l * (1.0 + w * AFM_PLAN_SOCIAL_MAX);
}

namespace {
// The cost of a step of length l between cells of social cost su and sv,
// hw = w/2: the line reading's ℓ·(1 + w·(su + sv)/2), or the cell reading's
// symmetric stand-in ℓ + w·(su + sv)/2. A template so that the line
// reading's inner loop is what it was before the cell reading existed.
template <bool kCell> inline double step_cost(double l, double hw, double su, double sv) {
    if constexpr (kCell)
        return l + hw * (su + sv);
    else
        return l * (1.0 + hw * (su + sv));
}
} // namespace

size_t Engine::fifo_buckets(double w, bool heuristic) const {
    const double c_max = dearest_step(w);
    const double ahead = c_max + (heuristic ? (1.0 - kEps) * res_ * kSqrt2 : 0.0);
    const double delta = heuristic ? kEps * res_ : res_;
    const double nb = std::ceil(ahead / delta) + 2;
    if (!(nb <= double(kMaxBuckets)))
        return kMaxBuckets + 1;
    size_t K = 1;
    while (double(K) < nb)
        K <<= 1;
    return K;
}

// One search from s. With heuristic it is A* towards t and stops when t is
// settled; without, Dijkstra that stops once n_targets nodes marked in
// target_mask are settled. Every move from u to v costs
// ℓ·(1 + w·(g_S(u) + g_S(v))/2) (line reading) or ℓ + w·(g_S(u) + g_S(v))/2
// (the cell reading's symmetric stand-in; see the top of this file).
void Engine::search(uint32_t s, uint32_t t, bool heuristic, const uint8_t *target_mask, size_t n_targets, double w) {
    begin();
    // The dearest step, and how far ahead of the key just popped a push can
    // land: c_max, plus ℓ_max for the heuristic's growth.
    const double c_max = dearest_step(w);
    const bool cell = reading_ == AFM_PLAN_COST_CELL;
    const double hscale = heuristic ? 1.0 - kEps : 0.0;
    const double delta = heuristic ? kEps * res_ : res_; // the least reduced step cost
    const size_t K = fifo_buckets(w, heuristic);
    if (K <= kMaxBuckets) {
        FifoQueue q(fifo_, delta, K);
        if (heuristic)
            cell ? run<true, true>(q, hscale, s, t, target_mask, n_targets, w)
                 : run<true, false>(q, hscale, s, t, target_mask, n_targets, w);
        else
            cell ? run<false, true>(q, hscale, s, t, target_mask, n_targets, w)
                 : run<false, false>(q, hscale, s, t, target_mask, n_targets, w);
    } else {
        // Very large w: as many buckets would not fit; fewer, wider buckets
        // with a heap in the lowest, and the full octile heuristic.
        constexpr size_t kHeapBuckets = 1024; // any number is exact here
        const double ahead1 = c_max + (heuristic ? res_ * kSqrt2 : 0.0);
        HeapQueue<Item> q(buckets_, heap_, ahead1 / double(kHeapBuckets - 2), kHeapBuckets);
        if (heuristic)
            cell ? run<true, true>(q, 1.0, s, t, target_mask, n_targets, w)
                 : run<true, false>(q, 1.0, s, t, target_mask, n_targets, w);
        else
            cell ? run<false, true>(q, 0.0, s, t, target_mask, n_targets, w)
                 : run<false, false>(q, 0.0, s, t, target_mask, n_targets, w);
    }
}

template <bool kHeuristic, bool kCell, typename Queue>
void Engine::run(Queue &q, double hscale, uint32_t s, uint32_t t, const uint8_t *target_mask, size_t n_targets,
                 double w) {
    const uint32_t open = 2 * gen_, closed = 2 * gen_ + 1; // closed < kBlocked
    const int W = W_;
    const int off[8] = {1, -1, W, -W, W + 1, W - 1, -W + 1, -W - 1};
    const double len[8] = {res_, res_, res_, res_, res_ * kSqrt2, res_ * kSqrt2, res_ * kSqrt2, res_ * kSqrt2};
    const double hw = 0.5 * w;
    const double h_straight = hscale * res_, h_diag = hscale * (kSqrt2 - 1.0) * res_;
    const int tx = int(t % uint32_t(W)), ty = int(t / uint32_t(W));
    Node *nodes = nodes_.data();
    auto h = [&](int x, int y) -> double {
        if (!kHeuristic)
            return 0.0;
        const int dx = std::abs(x - tx), dy = std::abs(y - ty);
        return h_straight * double(std::max(dx, dy)) + h_diag * double(std::min(dx, dy));
    };

    const double f0 = h(int(s % uint32_t(W)), int(s / uint32_t(W)));
    q.start(f0);
    nodes[s].g[0] = 0.0;
    nodes[s].stamp[0] = open;
    q.push(f0, 0.0f, s);
    size_t settled_targets = 0;
    uint32_t u;
    while (q.pop(&u)) {
        Node &nu = nodes[u];
        if (nu.stamp[0] == closed)
            continue; // a stale entry: u was settled through a cheaper one
        nu.stamp[0] = closed;
        ++expanded_;
        if (kHeuristic) {
            if (u == t)
                return;
        } else if (target_mask[u] && ++settled_targets == n_targets) {
            return;
        }
        const double gu = nu.g[0];
        const double su = nu.social;
        const int ux = int(u % uint32_t(W)), uy = int(u / uint32_t(W));
        // Which neighbours are blocked, for the corner-cutting rule.
        const unsigned blocked_bits = unsigned(nodes[u + 1].stamp[0] == kBlocked) |
                                      unsigned(nodes[u - 1].stamp[0] == kBlocked) << 1 |
                                      unsigned(nodes[u + uint32_t(W)].stamp[0] == kBlocked) << 2 |
                                      unsigned(nodes[u - uint32_t(W)].stamp[0] == kBlocked) << 3;
        // One move in direction d (kDx/kDy; off[d] in the padded grid).
        // Spelled out for each d so that the offsets, lengths and the
        // corner test are constants: about a fifth faster than a loop.
        auto relax = [&](auto dir) {
            constexpr int d = decltype(dir)::value;
            // Diagonal d = 4..7 passes between the cells of x-move (d & 1)
            // and y-move 2 + ((d >> 1) & 1): no corner cutting.
            if constexpr (d >= 4)
                if (blocked_bits & ((1u << (d & 1)) | (1u << (2 + ((d >> 1) & 1)))))
                    return;
            const uint32_t v = uint32_t(int(u) + off[d]);
            Node &nv = nodes[v];
            if (nv.stamp[0] >= closed) // closed in this query, or blocked
                return;
            const double gv = gu + step_cost<kCell>(len[d], hw, su, double(nv.social));
            if (nv.stamp[0] == open && gv >= nv.g[0])
                return;
            nv.g[0] = gv;
            nv.stamp[0] = open;
            nv.parent[0] = uint8_t(d);
            q.push(gv + h(ux + kDx[d], uy + kDy[d]), float(gv), v);
        };
        relax(Dir<0>()), relax(Dir<1>()), relax(Dir<2>()), relax(Dir<3>());
        relax(Dir<4>()), relax(Dir<5>()), relax(Dir<6>()), relax(Dir<7>());
    }
}

// Bidirectional A* (Ikeda et al. 1994; Goldberg & Harrelson 2005): one
// search from s on the potential p(v) = (1 − kEps)·(octile(v, t) −
// octile(v, s))/2 and one from t on −p, taking turns by the lower key. With
// both, every step's reduced cost is at least kEps·ℓ, so each side keeps the
// exact FIFO buckets of search(). μ is the cheapest s–t path seen where the
// two meet; once the two lowest keys add up to μ no path can be cheaper
// (the reduced costs of both sides are those of one graph). When the
// social cost makes the heuristic weak, A* from one side settles a disc
// around s that reaches t; the two sides settle two discs of half the
// radius between them: about half the cells.
template <bool kCell> uint32_t Engine::search_both(uint32_t s, uint32_t t, double w) {
    begin();
    const uint32_t open = 2 * gen_, closed = 2 * gen_ + 1;
    const int W = W_;
    const int off[8] = {1, -1, W, -W, W + 1, W - 1, -W + 1, -W - 1};
    const double len[8] = {res_, res_, res_, res_, res_ * kSqrt2, res_ * kSqrt2, res_ * kSqrt2, res_ * kSqrt2};
    const double hw = 0.5 * w;
    const double hs = 0.5 * (1.0 - kEps) * res_, hd = 0.5 * (1.0 - kEps) * (kSqrt2 - 1.0) * res_;
    const int sx = int(s % uint32_t(W)), sy = int(s / uint32_t(W));
    const int tx = int(t % uint32_t(W)), ty = int(t / uint32_t(W));
    auto octile = [&](int dx, int dy) {
        dx = std::abs(dx), dy = std::abs(dy);
        return hs * double(std::max(dx, dy)) + hd * double(std::min(dx, dy));
    };
    auto potential = [&](int x, int y) { return octile(x - tx, y - ty) - octile(x - sx, y - sy); };

    // Each side's pushes land as far ahead as one-sided A*'s: its potential
    // changes by at most (1 − kEps)·ℓ per step, as the heuristic does.
    const double delta = kEps * res_;
    const size_t K = fifo_buckets(w, true);
    // The keys are the reduced distances from s, g + p(v) − p(s), and to t,
    // g − p(v) + p(t), with p(t) = −p(s): both start at 0 and never fall.
    const double shift = potential(sx, sy);
    FifoQueue qf(fifo_, delta, K), qb(fifo_b_, delta, K);
    Node *const nodes = nodes_.data();
    FifoQueue *const queue[2] = {&qf, &qb};
    for (int side = 0; side < 2; ++side) {
        const uint32_t root = side ? t : s;
        nodes[root].g[side] = 0.0;
        nodes[root].stamp[side] = open;
        queue[side]->start(0.0);
        queue[side]->push(0.0, 0.0f, root);
    }
    double mu = std::numeric_limits<double>::infinity();
    uint32_t meet = s == t ? s : kNone;
    if (s == t)
        mu = 0;
    // Settles the lowest node of one side (a compile-time constant, so that
    // the side's fields and the sign of its potential are too).
    auto expand = [&](auto side_constant) {
        constexpr int side = decltype(side_constant)::value, other = 1 - side;
        constexpr double sign = side ? -1.0 : 1.0; // side 1 searches on −p
        uint32_t u = 0;
        queue[side]->pop(&u);
        // The next node's rows are far apart in memory: fetch them while
        // this one is expanded.
        const uint32_t next = queue[side]->peek();
        if (next != UINT32_MAX) {
            __builtin_prefetch(&nodes[next - uint32_t(W)]);
            __builtin_prefetch(&nodes[next]);
            __builtin_prefetch(&nodes[next + uint32_t(W)]);
        }
        Node &nu = nodes[u];
        if (nu.stamp[side] == closed)
            return; // a stale entry
        nu.stamp[side] = closed;
        ++expanded_;
        const double gu = nu.g[side], su = nu.social;
        const int ux = int(u % uint32_t(W)), uy = int(u / uint32_t(W));
        const unsigned blocked_bits = unsigned(nodes[u + 1].stamp[side] == kBlocked) |
                                      unsigned(nodes[u - 1].stamp[side] == kBlocked) << 1 |
                                      unsigned(nodes[u + uint32_t(W)].stamp[side] == kBlocked) << 2 |
                                      unsigned(nodes[u - uint32_t(W)].stamp[side] == kBlocked) << 3;
        auto relax = [&](auto dir) {
            constexpr int d = decltype(dir)::value;
            if constexpr (d >= 4)
                if (blocked_bits & ((1u << (d & 1)) | (1u << (2 + ((d >> 1) & 1)))))
                    return;
            const uint32_t v = uint32_t(int(u) + off[d]);
            Node &nv = nodes[v];
            if (nv.stamp[side] >= closed)
                return;
            const double gv = gu + step_cost<kCell>(len[d], hw, su, double(nv.social));
            if (nv.stamp[side] == open && gv >= nv.g[side])
                return;
            nv.g[side] = gv;
            nv.stamp[side] = open;
            nv.parent[side] = uint8_t(d);
            const uint32_t os = nv.stamp[other];
            if ((os == open || os == closed) && gv + nv.g[other] < mu) {
                mu = gv + nv.g[other];
                meet = v;
            }
            queue[side]->push(gv + sign * potential(ux + kDx[d], uy + kDy[d]) - shift, float(gv), v);
        };
        relax(Dir<0>()), relax(Dir<1>()), relax(Dir<2>()), relax(Dir<3>());
        relax(Dir<4>()), relax(Dir<5>()), relax(Dir<6>()), relax(Dir<7>());
    };
    while (!qf.empty() && !qb.empty()) {
        // μ in reduced terms is μ − p(s) + p(t); the margin covers the
        // rounding of the bucket bounds, so that no cheaper path is missed.
        const double lf = qf.lower(), lb = qb.lower();
        if (lf + lb >= mu - 2 * shift + 1e-9 * (1.0 + mu))
            break;
        if (lf <= lb)
            expand(Dir<0>());
        else
            expand(Dir<1>());
    }
    return meet;
}

bool Engine::plan(uint32_t s, uint32_t t, double w, afm_path_t *path) {
    const int W = W_;
    const int off[8] = {1, -1, W, -W, W + 1, W - 1, -W + 1, -W - 1};
    std::vector<uint32_t> nodes;
    // Bidirectional when a social cost weakens the heuristic; with w = 0 the
    // octile heuristic is nearly exact and one side expands fewer cells.
    if (w > 0 && fifo_buckets(w, true) <= kMaxBuckets) {
        const uint32_t m = reading_ == AFM_PLAN_COST_CELL ? search_both<true>(s, t, w) : search_both<false>(s, t, w);
        if (m == kNone)
            return false;
        for (uint32_t v = m; v != s; v = uint32_t(int(v) - off[nodes_[v].parent[0]]))
            nodes.push_back(v);
        nodes.push_back(s);
        std::reverse(nodes.begin(), nodes.end());
        for (uint32_t v = m; v != t;) {
            v = uint32_t(int(v) - off[nodes_[v].parent[1]]);
            nodes.push_back(v);
        }
    } else {
        search(s, t, true, nullptr, 0, w);
        if (nodes_[t].stamp[0] != 2 * gen_ + 1)
            return false;
        for (uint32_t v = t; v != s; v = uint32_t(int(v) - off[nodes_[v].parent[0]]))
            nodes.push_back(v);
        nodes.push_back(s);
        std::reverse(nodes.begin(), nodes.end());
    }
    double *xy = static_cast<double *>(std::malloc(nodes.size() * 2 * sizeof(double)));
    if (!xy)
        throw std::bad_alloc();
    double length = 0, social = 0, entered = 0;
    for (size_t i = 0; i < nodes.size(); ++i) {
        node_xy(nodes[i], &xy[2 * i], &xy[2 * i + 1]);
        if (i == 0)
            continue;
        const uint32_t a = nodes[i - 1], b = nodes[i];
        const int dx = int(b % uint32_t(W)) - int(a % uint32_t(W)), dy = int(b / uint32_t(W)) - int(a / uint32_t(W));
        const double l = (dx != 0 && dy != 0) ? res_ * kSqrt2 : res_;
        length += l;
        social += l * 0.5 * (double(nodes_[a].social) + double(nodes_[b].social));
        entered += double(nodes_[b].social);
    }
    path->xy = xy;
    path->n = nodes.size();
    path->length = length;
    path->social = social;
    path->cost = length + w * (reading_ == AFM_PLAN_COST_CELL ? entered : social);
    return true;
}

void Engine::costs(uint32_t s, const uint32_t *targets, size_t n, double w, double *out) {
    std::vector<uint8_t> mask(nodes_.size(), 0);
    size_t distinct = 0;
    for (size_t i = 0; i < n; ++i)
        if (!mask[targets[i]]) {
            mask[targets[i]] = 1;
            ++distinct;
        }
    if (distinct > 0)
        search(s, 0, false, mask.data(), distinct, w);
    else
        begin();
    const uint32_t closed = 2 * gen_ + 1;
    for (size_t i = 0; i < n; ++i)
        out[i] = nodes_[targets[i]].stamp[0] == closed ? nodes_[targets[i]].g[0] + end_correction(s, targets[i], w)
                                                       : std::numeric_limits<double>::infinity();
}


} // namespace plan
} // namespace afm
