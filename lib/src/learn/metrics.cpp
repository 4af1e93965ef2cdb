// The thesis's matching rule (metrics.h).
#include "learn/metrics.h"

#include <cmath>

namespace afm {
namespace learn {

Counts &Counts::operator+=(const Counts &o) {
    predicted += o.predicted;
    tp += o.tp;
    truth += o.truth;
    found += o.found;
    cells += o.cells;
    tn += o.tn;
    return *this;
}

Counts evaluate(const int dims[4], const float *scores, const uint8_t *positive, float threshold,
                double tolerance, const uint8_t *ignore) {
    const int nx = dims[0], ny = dims[1], nz = dims[2], nt = dims[3];
    // Headings within the tolerance of each other, as a step count.
    const int reach = static_cast<int>(std::floor(tolerance / (2 * M_PI / nt) + 1e-9));
    Counts c;
    std::vector<uint8_t> pred(nt), truth(nt), dont(nt, 0);
    for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix) {
            const uint64_t base = (static_cast<uint64_t>(iy) * nx + ix) * nz * nt;
            for (int t = 0; t < nt; ++t) {
                float best = -INFINITY;
                uint8_t any = 0, skip = 0;
                for (int iz = 0; iz < nz; ++iz) {
                    const uint64_t i = base + static_cast<uint64_t>(iz) * nt + t;
                    best = std::fmax(best, scores[i]);
                    any |= positive[i];
                    skip |= ignore ? ignore[i] : 0;
                }
                pred[t] = best > threshold;
                truth[t] = any;
                dont[t] = skip;
            }
            for (int t = 0; t < nt; ++t) {
                bool near_truth = false, near_pred = false, near_dont = false;
                for (int d = -reach; d <= reach; ++d) {
                    const int u = ((t + d) % nt + nt) % nt;
                    near_truth = near_truth || truth[u];
                    near_pred = near_pred || pred[u];
                    near_dont = near_dont || dont[u];
                }
                c.cells++;
                if (pred[t] && !near_truth && near_dont)
                    continue; // a prediction at a don't-care place: neither right nor wrong
                if (pred[t]) {
                    c.predicted++;
                    c.tp += near_truth;
                }
                if (truth[t]) {
                    c.truth++;
                    c.found += near_pred;
                }
                c.tn += !pred[t] && !truth[t];
            }
        }
    return c;
}

afm_eval_t to_eval(const Counts &c) {
    afm_eval_t e{};
    e.predicted = c.predicted;
    e.true_positives = c.tp;
    e.truth = c.truth;
    e.found = c.found;
    e.precision = c.precision();
    e.recall = c.recall();
    e.f1 = c.f1();
    e.cells = c.cells;
    e.true_negatives = c.tn;
    e.accuracy = c.accuracy();
    return e;
}

Counts from_eval(const afm_eval_t &e) {
    Counts c;
    c.predicted = e.predicted;
    c.tp = e.true_positives;
    c.truth = e.truth;
    c.found = e.found;
    c.cells = e.cells;
    c.tn = e.true_negatives;
    return c;
}

} // namespace learn
} // namespace afm
