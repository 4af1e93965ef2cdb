// The loss-augmented argmax of the F1 structural SVM (thesis §5.2.3, Alg. 2;
// Joachims, "A Support Vector Method for Multivariate Performance Measures",
// ICML 2005): the labelling ȳ of one example that maximises
//     Δ(y, ȳ) + w·ψ(x, ȳ) − w·ψ(x, y),   ψ(x, y) = Σ_i y_i x_i, y_i ∈ {−1, +1},
// with Δ = 1 − F1 of ȳ against y. Only the contingency table matters: with a
// of the P positives and b of the N negatives labelled +1, the best choice is
// the a highest-scoring positives and the b highest-scoring negatives, so
//     H(a, b) = 1 − F1(a, b) − 2·Σ_{positives below the top a} s + 2·Σ_{top b negatives} s.
// Alg. 2 as printed tries every (a, b): O(P·N). For a fixed a, H is concave in
// b (the F1 term is −2a/(P+a+b), concave; the score term a prefix sum of
// decreasing values), so the best b is where its increment changes sign, a
// binary search: O(n log n) overall, dominated by sorting the few negatives
// that can be chosen at all (those scoring above −½, see f1_argmax.cpp).
#ifndef AFM_SRC_LEARN_F1_ARGMAX_H
#define AFM_SRC_LEARN_F1_ARGMAX_H

#include <cstddef>
#include <cstdint>
#include <vector>

namespace afm {
namespace learn {

struct F1Argmax {
    size_t tp = 0, fp = 0;          // a and b: positives and negatives labelled +1
    double value = 0;               // H(a, b), the maximum
    double loss = 0;                // Δ = 1 − F1(a, b)
    std::vector<uint32_t> missed;   // indices (into pos) of the P − a positives labelled −1
    std::vector<uint32_t> chosen;   // indices (into neg) of the b negatives labelled +1
};

// F1 of a labelling with a true positives and b false positives among P
// positives. Conventions: F1 = 0 when a = 0 < P; when P = 0, F1 = 1 for b = 0
// (nothing to find, nothing claimed) and 0 otherwise.
double f1_of(size_t a, size_t b, size_t p);

// The argmax for scores pos[P] of the positives and neg[N] of the negatives.
F1Argmax f1_argmax(const float *pos, size_t p, const float *neg, size_t n);

} // namespace learn
} // namespace afm

#endif
