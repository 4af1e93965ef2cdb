// The sort-based exact argmax over contingency tables (f1_argmax.h).
#include "learn/f1_argmax.h"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace afm {
namespace learn {
namespace {

// A key whose unsigned order is the descending order of the float (−0 and
// +0 equal, as they compare).
uint32_t descending_key(float f) {
    if (f == 0.0f)
        f = 0.0f;
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    u = (u & 0x80000000u) ? ~u : (u | 0x80000000u); // ascending
    return ~u;
}

// Indices of v sorted by descending score, ties by ascending index (so the
// result is deterministic). idx arrives in ascending order. An LSD radix
// sort (stable, so ties keep that order): when the classifier does not
// separate yet, every negative is a candidate and a comparison sort of a
// million indices took 0.2 s per argmax.
std::vector<uint32_t> order_desc(const float *v, std::vector<uint32_t> idx) {
    if (idx.size() < 4096) {
        std::sort(idx.begin(), idx.end(), [v](uint32_t a, uint32_t b) { return v[a] != v[b] ? v[a] > v[b] : a < b; });
        return idx;
    }
    struct Item {
        uint32_t key, index;
    };
    std::vector<Item> a(idx.size()), b(idx.size());
    for (size_t i = 0; i < idx.size(); ++i)
        a[i] = {descending_key(v[idx[i]]), idx[i]};
    for (int shift = 0; shift < 32; shift += 8) {
        size_t count[257] = {0};
        for (const Item &it : a)
            ++count[((it.key >> shift) & 0xffu) + 1];
        for (int k = 0; k < 256; ++k)
            count[k + 1] += count[k];
        for (const Item &it : a)
            b[count[(it.key >> shift) & 0xffu]++] = it;
        a.swap(b);
    }
    for (size_t i = 0; i < idx.size(); ++i)
        idx[i] = a[i].index;
    return idx;
}

} // namespace

double f1_of(size_t a, size_t b, size_t p) {
    if (p == 0)
        return b == 0 ? 1.0 : 0.0;
    if (a == 0)
        return 0.0;
    return 2.0 * static_cast<double>(a) / static_cast<double>(p + a + b);
}

F1Argmax f1_argmax(const float *pos, size_t p, const float *neg, size_t n) {
    // Which negatives can ever be labelled +1: adding the b-th changes H by
    // [F1(a, b−1) − F1(a, b)] + 2·s_b. The F1 drop is largest for the first
    // one, 2a/((P+a)(P+a+1)), which grows with a up to 1/(2P+1) at a = P
    // (and is 1 for P = 0, where F1 falls from 1 to 0). So a negative scoring
    // at most −1/(2(2P+1)) never pays (−½ for P = 0). Sorting only the
    // others keeps a million negatives at a few milliseconds once the
    // classifier separates them. The bound is relaxed by a relative 1e-6 so
    // that rounding can only keep a candidate too many, never drop one.
    const double bound = (p == 0 ? -0.5 : -0.5 / (2.0 * static_cast<double>(p) + 1.0)) * (1 + 1e-6);
    std::vector<uint32_t> cand;
    for (size_t i = 0; i < n; ++i)
        if (static_cast<double>(neg[i]) > bound)
            cand.push_back(static_cast<uint32_t>(i));
    cand = order_desc(neg, std::move(cand));
    std::vector<uint32_t> pidx(p);
    std::iota(pidx.begin(), pidx.end(), 0u);
    pidx = order_desc(pos, std::move(pidx));

    // Prefix sums of sorted scores, in double.
    std::vector<double> sp(p + 1, 0.0), sn(cand.size() + 1, 0.0);
    for (size_t i = 0; i < p; ++i)
        sp[i + 1] = sp[i] + pos[pidx[i]];
    for (size_t i = 0; i < cand.size(); ++i)
        sn[i + 1] = sn[i] + neg[cand[i]];

    auto h = [&](size_t a, size_t b) { return (1.0 - f1_of(a, b, p)) - 2.0 * (sp[p] - sp[a]) + 2.0 * sn[b]; };
    F1Argmax best;
    best.value = -1e300;
    for (size_t a = 0; a <= p; ++a) {
        // Largest b whose increment H(a, b) − H(a, b − 1) is positive; the
        // increments decrease in b, so binary search.
        size_t lo = 0, hi = cand.size();
        while (lo < hi) {
            size_t mid = lo + (hi - lo + 1) / 2;
            double inc = (f1_of(a, mid - 1, p) - f1_of(a, mid, p)) + 2.0 * neg[cand[mid - 1]];
            if (inc > 0)
                lo = mid;
            else
                hi = mid - 1;
        }
        const double v = h(a, lo);
        if (v > best.value) {
            best.value = v;
            best.tp = a;
            best.fp = lo;
        }
    }
    best.loss = 1.0 - f1_of(best.tp, best.fp, p);
    best.missed.assign(pidx.begin() + static_cast<long>(best.tp), pidx.end());
    best.chosen.assign(cand.begin(), cand.begin() + static_cast<long>(best.fp));
    return best;
}

} // namespace learn
} // namespace afm
