// Internal A* engine behind afm_planner_t, shared by the navigator (Alg. 3)
// and by object search (tour lengths). Throws afm::Error; callers run it
// inside afm::guard.
#ifndef AFM_SRC_PLAN_PLANNER_IMPL_H
#define AFM_SRC_PLAN_PLANNER_IMPL_H

#include "afm/grid.h"
#include "afm/plan.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace afm {
namespace plan {

// Throws Error(AFM_EINVAL) unless g is a well-formed grid; `what` names it.
void check_grid(const afm_grid_t *g, const char *what);

// True when a and b have the same size, resolution and origin.
bool same_geometry(const afm_grid_t &a, const afm_grid_t &b);

// An obstacle grid's cell is free when its value is finite and in [0, 0.5).
inline bool cell_free(float v) { return v >= 0.0f && v < 0.5f; }

// Allocates out on the geometry of g, filled with value (throws on failure).
void create_like(const afm_grid_t &g, float value, afm_grid_t *out);

// A* over an 8-connected grid, padded by one blocked cell on every side so
// that the inner loop needs no bounds checks. Cell (ix, iy) of the grid is
// node (iy + 1)·W + ix + 1 with W = nx + 2.
class Engine {
  public:
    // Copies the grids (social may be NULL). Throws on bad input.
    Engine(const afm_grid_t &obstacles, const afm_grid_t *social);

    // Replaces the social cost (NULL: zero). Throws without changing it.
    void set_social(const afm_grid_t *social);

    // How a step's social cost is charged: AFM_PLAN_COST_LINE or
    // AFM_PLAN_COST_CELL (afm/plan.h). Throws AFM_EINVAL on another value.
    void set_reading(int reading);
    int reading() const { return reading_; }

    // The node of a map-frame point; throws AFM_ERANGE (outside) or
    // AFM_EINVAL (blocked), naming `what` ("start", "goal", "target 3").
    uint32_t node_of(const double xy[2], const char *what) const;

    // A* from s to t with weight w. Returns false when t cannot be reached;
    // otherwise fills path (cells in order), length, social and cost.
    bool plan(uint32_t s, uint32_t t, double w, afm_path_t *path);

    // Dijkstra from s until every target is settled: costs[i] for
    // targets[i], INFINITY when unreachable.
    void costs(uint32_t s, const uint32_t *targets, size_t n, double w, double *costs);

    size_t expanded() const { return expanded_; }
    const afm_grid_t &obstacles() const { return obst_view_; }
    const afm_grid_t &social() const { return social_view_; }
    int nx() const { return nx_; }
    int ny() const { return ny_; }

  private:
    // Per-node search state of both directions of search (0 from the
    // start, 1 from the goal; only bidirectional A* uses 1) and the social
    // cost, together so that a move, and the check where the two searches
    // meet, touch one 32-byte record. stamp: 2·gen = open in this query
    // (g valid), 2·gen + 1 = closed, kBlocked = never enterable; anything
    // else = not seen in this query. parent: the direction index 0..7 of
    // the move into the node.
    struct Node {
        double g[2];
        uint32_t stamp[2];
        float social;
        uint8_t parent[2];
    };
    static constexpr uint32_t kBlocked = 0xffffffffu;
    static constexpr uint32_t kNone = 0xffffffffu;
    struct Item {
        double f;
        float g; // only orders equal f (deeper first); never part of a cost
        uint32_t node;
    };
    // The dearest step at weight w in the current reading: a diagonal
    // between two cells of the largest g_S (it sizes the bucket ring).
    double dearest_step(double w) const;
    // What the cell reading's path cost adds to the symmetric cost the
    // search minimises between s and t: (w/2)·(g_S(t) − g_S(s)); 0 for the
    // line reading.
    double end_correction(uint32_t s, uint32_t t, double w) const;
    void begin();
    size_t fifo_buckets(double w, bool heuristic) const;
    // Bidirectional A* from s and t at once; returns the meeting node, or
    // kNone when t cannot be reached. Only for the bucket-queue case.
    // kCell: the cell reading's symmetric stand-in for the step cost.
    template <bool kCell> uint32_t search_both(uint32_t s, uint32_t t, double w);
    void search(uint32_t s, uint32_t t, bool heuristic, const uint8_t *target_mask, size_t n_targets, double w);
    template <bool kHeuristic, bool kCell, typename Queue>
    void run(Queue &q, double hscale, uint32_t s, uint32_t t, const uint8_t *target_mask, size_t n_targets,
             double w);
    void node_xy(uint32_t node, double *x, double *y) const;
    bool blocked(uint32_t node) const { return nodes_[node].stamp[0] == kBlocked; }

    int nx_, ny_, W_;
    double res_, ox_, oy_;
    std::vector<Node> nodes_; // padded; the border is kBlocked
    std::vector<float> obst_cells_, social_cells_; // unpadded, for the views
    afm_grid_t obst_view_, social_view_;
    // The open list, reused across queries (engine.cpp): buckets of node
    // indices, or, for very large w, buckets of items and a heap.
    std::vector<std::vector<uint32_t>> fifo_, fifo_b_;
    std::vector<std::vector<Item>> buckets_;
    std::vector<Item> heap_;
    uint32_t gen_ = 0;
    size_t expanded_ = 0;
    int reading_ = AFM_PLAN_COST_LINE;
};

} // namespace plan
} // namespace afm

#endif
