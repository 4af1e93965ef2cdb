// Classifiers, samples and threshold tuning (classifier.h).
#include "learn/classifier.h"

#include "afm/score.h"
#include "learn/metrics.h"
#include "common/splitmix64.h"

#include <algorithm>
#include <cmath>

namespace afm {
namespace learn {

void Classifier::score_scene(const Dataset &d, size_t s, float *out, int nthreads) const {
    LinearModel m;
    if (linear(&m)) {
        d.score(s, m.w.data(), m.b, out, nthreads);
        return;
    }
    // Pose by pose would be simplest; batches of poses let a learner keep
    // its tables in cache across poses (naive Bayes: 2.4× faster).
    const size_t batch = 64, dims = static_cast<size_t>(d.dims());
    std::vector<float> x(batch * dims);
    const uint64_t n = d.scene(s).count();
    for (uint64_t first = 0; first < n; first += batch) {
        const size_t m = static_cast<size_t>(std::min<uint64_t>(batch, n - first));
        for (size_t k = 0; k < m; ++k)
            d.features(s, first + k, &x[k * dims]);
        score_many(x.data(), m, out + first);
    }
    (void)nthreads; // non-linear learners score on one thread for now
}

void Classifier::score_many(const float *x, size_t n, float *out) const {
    const size_t d = dims();
    for (size_t k = 0; k < n; ++k)
        out[k] = score(x + k * d);
}

float LinearClassifier::score(const float *x) const {
    return afm_score_features(m_.w.data(), m_.b, x, static_cast<int>(m_.w.size()));
}

Sample draw_sample(const Dataset &d, size_t max_negatives, uint64_t seed) {
    Sample out;
    out.dims = d.dims();
    // Negatives: a uniform sample without replacement by selection sampling
    // (Knuth's Algorithm S), deterministic for the seed, in pose order.
    const uint64_t total_neg = d.poses() - d.positives();
    out.negatives_total = static_cast<double>(total_neg);
    uint64_t need = std::min<uint64_t>(max_negatives, total_neg), left = total_neg;
    afm::SplitMix64 rng(seed * 0x9E3779B97F4A7C15ull + 1);
    std::vector<float> row(out.dims);
    for (size_t s = 0; s < d.size(); ++s) {
        const SceneData &sd = d.scene(s);
        for (uint64_t i = 0; i < sd.count(); ++i) {
            bool take;
            if (sd.positive[i]) {
                take = true;
            } else {
                take = need > 0 && rng.uniform() * static_cast<double>(left) < static_cast<double>(need);
                --left;
                need -= take;
            }
            if (!take)
                continue;
            d.features(s, i, row.data());
            out.x.insert(out.x.end(), row.begin(), row.end());
            out.y.push_back(sd.positive[i] ? 1 : -1);
        }
    }
    return out;
}

float tune_threshold(const Classifier &c, const Dataset &d, double tolerance, double *f1, int nthreads) {
    std::vector<std::vector<float>> scores(d.size());
    std::vector<float> pool;
    for (size_t s = 0; s < d.size(); ++s) {
        scores[s].resize(d.scene(s).count());
        c.score_scene(d, s, scores[s].data(), nthreads);
        // Candidate thresholds come from the high end of the scores: every
        // positive's score and the top of the negatives.
        for (uint32_t i : d.scene(s).positives)
            pool.push_back(scores[s][i]);
    }
    if (pool.empty()) {
        *f1 = 0;
        return c.threshold;
    }
    std::sort(pool.begin(), pool.end());
    std::vector<float> cand;
    const size_t steps = std::min<size_t>(pool.size(), 64);
    for (size_t k = 0; k < steps; ++k)
        cand.push_back(std::nextafter(pool[k * (pool.size() - 1) / std::max<size_t>(1, steps - 1)], -INFINITY));
    float best_t = cand.front();
    double best = -1;
    for (float t : cand) {
        Counts total;
        for (size_t s = 0; s < d.size(); ++s) {
            int dims[4];
            afm_pose_iter_dims(d.scene(s).it.get(), dims, nullptr);
            total += evaluate(dims, scores[s].data(), d.scene(s).positive.data(), t, tolerance, d.scene(s).ignore());
        }
        if (total.f1() > best) {
            best = total.f1();
            best_t = t;
        }
    }
    *f1 = best;
    return best_t;
}

} // namespace learn
} // namespace afm
