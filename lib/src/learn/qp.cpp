// Pairwise coordinate ascent for the cutting-plane dual (qp.h): move weight
// from the coordinate with the lowest gradient that has any to the one with
// the highest, by the exact maximiser along that line, until the gap closes.
#include "learn/qp.h"

#include <algorithm>

namespace afm {
namespace learn {

double solve_dual(const Eigen::MatrixXd &g, const Eigen::VectorXd &delta, double c, Eigen::VectorXd &alpha) {
    const int k = static_cast<int>(delta.size());
    // Coordinate k is the slack of Σ α ≤ C: zero loss, zero Gram row.
    Eigen::VectorXd a(k + 1);
    a.head(k) = alpha.size() == k ? alpha : Eigen::VectorXd::Zero(k);
    a.head(k) = a.head(k).cwiseMax(0.0);
    const double used = a.head(k).sum();
    if (used > c)
        a.head(k) *= c / used;
    a[k] = c - a.head(k).sum();
    Eigen::VectorXd ga = g * a.head(k); // (Gα)_i for i < k
    auto grad = [&](int i) { return i < k ? delta[i] - ga[i] : 0.0; };
    auto gii = [&](int i) { return i < k ? g(i, i) : 0.0; };
    auto gij = [&](int i, int j) { return i < k && j < k ? g(i, j) : 0.0; };
    for (int iter = 0; iter < 100000; ++iter) {
        int up = 0, down = -1;
        for (int i = 1; i <= k; ++i)
            if (grad(i) > grad(up))
                up = i;
        for (int i = 0; i <= k; ++i)
            if (a[i] > 0 && (down < 0 || grad(i) < grad(down)))
                down = i;
        if (down < 0 || grad(up) - grad(down) < 1e-10 * (1.0 + std::abs(grad(up))))
            break;
        const double curv = gii(up) + gii(down) - 2 * gij(up, down);
        double step = a[down];
        if (curv > 0)
            step = std::min(step, (grad(up) - grad(down)) / curv);
        if (step <= 0)
            break;
        a[up] += step;
        a[down] -= step;
        if (up < k)
            ga += step * g.col(up);
        if (down < k)
            ga -= step * g.col(down);
    }
    alpha = a.head(k);
    return alpha.dot(delta) - 0.5 * alpha.dot(g * alpha);
}

} // namespace learn
} // namespace afm
