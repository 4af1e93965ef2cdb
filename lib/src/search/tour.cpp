// A visiting order for the viewpoints (thesis §6.2.2 poses it as a
// travelling-salesman problem and uses nearest neighbour): an open tour from
// node 0 over a cost matrix. Small instances are solved exactly (Held–Karp);
// larger ones start from nearest neighbour and are improved by 2-opt and
// Or-opt moves, each costed exactly in the direction travelled.
#include "afm/search.h"

#include "common/internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

extern "C" void afm_tour_params_default(afm_tour_params_t *p) {
    if (!p)
        return;
    p->exact_max = 12;
    p->improve = 1;
}

namespace {

constexpr size_t kEnd = size_t(-1); // the virtual end of an open tour: every edge into it costs 0

struct Costs {
    const double *c;
    size_t n;
    double operator()(size_t i, size_t j) const { return j == kEnd ? 0.0 : c[i * n + j]; }
};

double tour_cost(const Costs &c, const std::vector<size_t> &t) {
    double s = 0;
    for (size_t i = 1; i < t.size(); ++i)
        s += c(t[i - 1], t[i]);
    return s;
}

// Held–Karp over subsets of nodes 1..n−1: best[mask][j] is the cheapest path
// from 0 through exactly the nodes of mask, ending at j.
std::vector<size_t> held_karp(const Costs &c) {
    const size_t n = c.n, m = n - 1, full = (size_t(1) << m) - 1;
    std::vector<size_t> t{0};
    if (m == 0)
        return t;
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> best((full + 1) * m, inf);
    std::vector<uint8_t> prev((full + 1) * m, 0);
    for (size_t j = 0; j < m; ++j)
        best[(size_t(1) << j) * m + j] = c(0, j + 1);
    for (size_t mask = 1; mask <= full; ++mask)
        for (size_t j = 0; j < m; ++j) {
            if (!(mask & (size_t(1) << j)))
                continue;
            const double here = best[mask * m + j];
            if (here == inf)
                continue;
            for (size_t k = 0; k < m; ++k) {
                if (mask & (size_t(1) << k))
                    continue;
                const size_t next = mask | (size_t(1) << k);
                const double v = here + c(j + 1, k + 1);
                if (v < best[next * m + k]) {
                    best[next * m + k] = v;
                    prev[next * m + k] = uint8_t(j);
                }
            }
        }
    size_t end = 0;
    for (size_t j = 1; j < m; ++j)
        if (best[full * m + j] < best[full * m + end])
            end = j;
    std::vector<size_t> rev;
    for (size_t mask = full, j = end;;) {
        rev.push_back(j + 1);
        const size_t pj = prev[mask * m + j];
        mask &= ~(size_t(1) << j);
        if (!mask)
            break;
        j = pj;
    }
    t.insert(t.end(), rev.rbegin(), rev.rend());
    return t;
}

std::vector<size_t> nearest_neighbour(const Costs &c) {
    std::vector<size_t> t{0};
    std::vector<bool> seen(c.n, false);
    seen[0] = true;
    for (size_t step = 1; step < c.n; ++step) {
        size_t best = kEnd;
        for (size_t j = 0; j < c.n; ++j)
            if (!seen[j] && (best == kEnd || c(t.back(), j) < c(t.back(), best)))
                best = j;
        seen[best] = true;
        t.push_back(best);
    }
    return t;
}

// One improving 2-opt move (reverse t[i..j]), costed with prefix sums of the
// forward and backward step costs so that asymmetric costs are exact.
bool two_opt(const Costs &c, std::vector<size_t> &t, double eps) {
    const size_t n = t.size();
    std::vector<double> fwd(n, 0.0), bwd(n, 0.0);
    for (size_t k = 1; k < n; ++k) {
        fwd[k] = fwd[k - 1] + c(t[k - 1], t[k]);
        bwd[k] = bwd[k - 1] + c(t[k], t[k - 1]);
    }
    for (size_t i = 1; i + 1 < n; ++i)
        for (size_t j = i + 1; j < n; ++j) {
            const size_t after = j + 1 < n ? t[j + 1] : kEnd;
            const double old_cost = c(t[i - 1], t[i]) + (fwd[j] - fwd[i]) + c(t[j], after);
            const double new_cost = c(t[i - 1], t[j]) + (bwd[j] - bwd[i]) + c(t[i], after);
            if (new_cost < old_cost - eps) {
                std::reverse(t.begin() + long(i), t.begin() + long(j) + 1);
                return true;
            }
        }
    return false;
}

// One improving Or-opt move: a run of 1–3 nodes moved, in its order, to
// another place.
bool or_opt(const Costs &c, std::vector<size_t> &t, double eps) {
    const size_t n = t.size();
    for (size_t L = 1; L <= 3; ++L)
        for (size_t i = 1; i + L <= n; ++i) {
            const size_t a = t[i - 1], s0 = t[i], sL = t[i + L - 1];
            const size_t b = i + L < n ? t[i + L] : kEnd;
            const double removed = c(a, s0) + c(sL, b) - c(a, b);
            for (size_t p = 0; p < n; ++p) {
                if (p + 1 >= i && p <= i + L - 1)
                    continue; // inside the run, or just before it
                const size_t x = t[p], y = p + 1 < n ? t[p + 1] : kEnd;
                const double added = c(x, s0) + c(sL, y) - c(x, y);
                if (added - removed < -eps) {
                    std::vector<size_t> run(t.begin() + long(i), t.begin() + long(i + L));
                    std::vector<size_t> rest;
                    for (size_t k = 0; k < n; ++k) {
                        if (k < i || k >= i + L)
                            rest.push_back(t[k]);
                        if (k == p)
                            rest.insert(rest.end(), run.begin(), run.end());
                    }
                    t.swap(rest);
                    return true;
                }
            }
        }
    return false;
}

} // namespace

extern "C" int afm_search_tour_order(const double *cost, size_t n, const afm_tour_params_t *params, size_t *order,
                                     double *total) {
    return afm::guard([&] {
        if (!cost || !order || !total || n == 0)
            afm::fail(AFM_EINVAL, "afm_search_tour_order: NULL argument or n = 0");
        afm_tour_params_t p;
        afm_tour_params_default(&p);
        if (params)
            p = *params;
        if (p.exact_max > 16)
            afm::fail(AFM_EINVAL, "tour: exact_max = %zu, expected 0..16", p.exact_max);
        if (p.improve != 0 && p.improve != 1)
            afm::fail(AFM_EINVAL, "tour: improve = %d, expected 0 or 1", p.improve);
        if (n > 100000)
            afm::fail(AFM_EINVAL, "tour: %zu nodes, at most 100000", n);
        for (size_t i = 0; i < n * n; ++i)
            if (!(cost[i] >= 0) || !std::isfinite(cost[i]))
                afm::fail(AFM_EINVAL, "tour: cost[%zu][%zu] = %g, expected a finite value >= 0", i / n, i % n,
                          cost[i]);
        const Costs c{cost, n};
        std::vector<size_t> t;
        if (n <= p.exact_max) {
            t = held_karp(c);
        } else {
            t = nearest_neighbour(c);
            if (p.improve) {
                // Moves must gain more than rounding; the loop ends because
                // every move shortens the tour by at least eps.
                const double eps = 1e-12 * (1.0 + tour_cost(c, t));
                while (two_opt(c, t, eps) || or_opt(c, t, eps)) {
                }
            }
        }
        for (size_t i = 0; i < n; ++i)
            order[i] = t[i];
        *total = tour_cost(c, t);
    });
}
