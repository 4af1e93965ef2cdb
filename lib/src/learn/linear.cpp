// Feature standardisation (linear.h).
#include "learn/linear.h"

#include <cmath>

namespace afm {
namespace learn {

Standardizer Standardizer::fit(const Dataset &d, size_t max_negatives) {
    const int n = d.dims();
    std::vector<double> s1(n, 0.0), s2(n, 0.0);
    std::vector<float> x(n);
    double count = 0;
    auto take = [&](size_t s, uint64_t i) {
        d.features(s, i, x.data());
        for (int k = 0; k < n; ++k) {
            s1[k] += x[k];
            s2[k] += static_cast<double>(x[k]) * x[k];
        }
        count += 1;
    };
    const uint64_t total = d.poses();
    const uint64_t stride = std::max<uint64_t>(1, total / std::max<size_t>(1, max_negatives));
    uint64_t offset = 0;
    for (size_t s = 0; s < d.size(); ++s) {
        const SceneData &sd = d.scene(s);
        for (uint32_t i : sd.positives)
            take(s, i);
        for (uint64_t i = (stride - offset % stride) % stride; i < sd.count(); i += stride)
            if (!sd.positive[i])
                take(s, i);
        offset += sd.count();
    }
    Standardizer z;
    z.mu.assign(n, 0.0);
    z.sigma.assign(n, 1.0);
    for (int k = 0; k < n && count > 0; ++k) {
        z.mu[k] = s1[k] / count;
        const double var = s2[k] / count - z.mu[k] * z.mu[k];
        z.sigma[k] = var > 1e-12 ? std::sqrt(var) : 1.0; // constant features stay as they are
    }
    return z;
}

LinearModel Standardizer::to_raw(const std::vector<double> &ws, double bias_feature) const {
    const size_t n = mu.size();
    LinearModel m;
    m.w.resize(n);
    double b = ws[n] * bias_feature;
    for (size_t k = 0; k < n; ++k) {
        const double wk = ws[k] / sigma[k];
        m.w[k] = static_cast<float>(wk);
        b -= wk * mu[k];
    }
    m.b = static_cast<float>(b);
    return m;
}

std::vector<double> Standardizer::from_raw(const LinearModel &m, double bias_feature) const {
    const size_t n = mu.size();
    std::vector<double> ws(n + 1, 0.0);
    double b = m.b;
    for (size_t k = 0; k < n && k < m.w.size(); ++k) {
        ws[k] = static_cast<double>(m.w[k]) * sigma[k];
        b += static_cast<double>(m.w[k]) * mu[k];
    }
    ws[n] = b / bias_feature;
    return ws;
}

} // namespace learn
} // namespace afm
