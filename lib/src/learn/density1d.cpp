// One-dimensional density estimates (density1d.h).
#include "learn/density1d.h"

#include <algorithm>
#include <cmath>

namespace afm {
namespace learn {

double Weighted1d::total() const {
    double t = 0;
    for (double x : w)
        t += x;
    return t;
}

Weighted1d compress_1d(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    Weighted1d out;
    for (double x : values) {
        if (!out.v.empty() && out.v.back() == x) {
            out.w.back() += 1;
        } else {
            out.v.push_back(x);
            out.w.push_back(1);
        }
    }
    return out;
}

void mean_sd_1d(const Weighted1d &x, double *mean, double *sd) {
    double w = 0, s = 0;
    for (size_t i = 0; i < x.v.size(); ++i) {
        w += x.w[i];
        s += x.w[i] * x.v[i];
    }
    if (w <= 0) {
        *mean = *sd = 0;
        return;
    }
    const double m = s / w;
    double ss = 0; // two passes: no cancellation for features far from 0
    for (size_t i = 0; i < x.v.size(); ++i)
        ss += x.w[i] * (x.v[i] - m) * (x.v[i] - m);
    *mean = m;
    *sd = std::sqrt(ss / w);
}

namespace {

// The value at 0-based order-statistic position p of the weighted sample,
// interpolating between the two order statistics around p.
double order_stat(const Weighted1d &x, double p) {
    auto at = [&x](double rank) { // the value whose cumulative weight first exceeds rank
        double cum = 0;
        for (size_t i = 0; i < x.v.size(); ++i) {
            cum += x.w[i];
            if (cum > rank)
                return x.v[i];
        }
        return x.v.back();
    };
    const double lo = std::floor(p);
    const double a = at(lo), b = at(lo + 1);
    return a + (p - lo) * (b - a);
}

} // namespace

double iqr_1d(const Weighted1d &x) {
    const double w = x.total();
    if (x.v.empty() || w <= 1)
        return 0;
    return order_stat(x, 0.75 * (w - 1)) - order_stat(x, 0.25 * (w - 1));
}

double silverman_bandwidth(double sd, double iqr, double n) {
    const double spread = iqr > 0 ? std::min(sd, iqr / 1.34) : sd;
    return 0.9 * spread * std::pow(std::max(n, 1.0), -0.2);
}

Weighted1d kmeans_1d(const Weighted1d &x, size_t k, int max_iterations) {
    const size_t u = x.v.size();
    if (k == 0 || u == 0)
        return Weighted1d{};
    if (u <= k)
        return x;
    // Prefix sums of weight and weight·value: a run's centre in O(1).
    std::vector<double> cw(u + 1, 0.0), cs(u + 1, 0.0);
    for (size_t i = 0; i < u; ++i) {
        cw[i + 1] = cw[i] + x.w[i];
        cs[i + 1] = cs[i] + x.w[i] * x.v[i];
    }
    // Runs [b[j], b[j+1]) of the sorted distinct values; all non-empty.
    std::vector<size_t> b(k + 1);
    for (size_t j = 0; j <= k; ++j)
        b[j] = j * u / k;
    auto centre = [&](size_t j) { return (cs[b[j + 1]] - cs[b[j]]) / (cw[b[j + 1]] - cw[b[j]]); };
    for (int iter = 0; iter < max_iterations; ++iter) {
        // Assignment step: in 1D the points nearest centre j form the run
        // between the midpoints to its neighbours (ties go to the left).
        std::vector<size_t> nb(b.size());
        nb.front() = 0;
        nb.back() = u;
        for (size_t j = 0; j + 2 < b.size(); ++j) {
            const double mid = 0.5 * (centre(j) + centre(j + 1));
            nb[j + 1] = static_cast<size_t>(std::upper_bound(x.v.begin(), x.v.end(), mid) - x.v.begin());
        }
        // A run that emptied has no centre any more.
        std::vector<size_t> kept{0};
        for (size_t j = 1; j < nb.size(); ++j)
            if (nb[j] > kept.back())
                kept.push_back(nb[j]);
        if (kept == b)
            break;
        b.swap(kept);
    }
    Weighted1d out;
    for (size_t j = 0; j + 1 < b.size(); ++j) {
        out.v.push_back(centre(j));
        out.w.push_back(cw[b[j + 1]] - cw[b[j]]);
    }
    return out;
}

std::vector<double> kde_grid_1d(const Weighted1d &c, double h, double lo, double hi, int n) {
    std::vector<double> out(static_cast<size_t>(n), 0.0);
    const double total = c.total();
    if (total <= 0 || n < 2 || !(hi > lo) || !(h > 0))
        return out;
    const double step = (hi - lo) / (n - 1);
    // The fine grid: node j of the output is fine point j·k.
    const long k = std::min(256L, std::max(1L, static_cast<long>(std::ceil(8 * step / h))));
    const double fs = step / k;
    const long f = (n - 1) * k + 1;
    std::vector<double> g(static_cast<size_t>(f), 0.0);
    for (size_t i = 0; i < c.v.size(); ++i) {
        const double t = std::min(std::max((c.v[i] - lo) / fs, 0.0), static_cast<double>(f - 1));
        const long j = std::min(static_cast<long>(t), f - 2);
        const double fr = t - j;
        g[j] += c.w[i] * (1 - fr);
        g[j + 1] += c.w[i] * fr;
    }
    std::vector<long> nz;
    for (long i = 0; i < f; ++i)
        if (g[i] != 0)
            nz.push_back(i);
    const long reach = std::min(f - 1, static_cast<long>(std::ceil(5 * h / fs)));
    std::vector<double> kern(static_cast<size_t>(reach + 1));
    const double norm = 1.0 / (h * std::sqrt(2 * M_PI) * total);
    for (long d = 0; d <= reach; ++d) {
        const double z = d * fs / h;
        kern[d] = std::exp(-0.5 * z * z) * norm;
    }
    size_t first = 0; // the first non-zero fine point not left of the window
    for (long m = 0; m < n; ++m) {
        const long q = m * k;
        while (first < nz.size() && nz[first] < q - reach)
            ++first;
        double s = 0;
        for (size_t i = first; i < nz.size() && nz[i] <= q + reach; ++i)
            s += g[nz[i]] * kern[std::labs(nz[i] - q)];
        out[m] = s;
    }
    return out;
}

} // namespace learn
} // namespace afm
