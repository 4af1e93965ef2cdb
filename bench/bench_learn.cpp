// The S-SVM's loss-augmented argmax (thesis Alg. 2) at 1 000 positives and
// 1 M negatives: the sort-based exact argmax of afm (lib/src/learn/
// f1_argmax.h) beside Alg. 2 as printed, which tries every pair (a, b) over
// sorted scores — O(P·N), SVM^perf's loop. Scores are drawn from two normal
// distributions as a half-trained classifier gives them.
#include "bench_util.h"

#include "learn/f1_argmax.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace {

struct Data {
    std::vector<float> pos, neg;
    Data() : pos(1000), neg(1000000) {
        uint64_t s = 12345;
        auto normal = [&s] { // Box–Muller on a splitmix64 stream
            auto u = [&s] {
                s += 0x9E3779B97F4A7C15ull;
                uint64_t z = s;
                z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
                z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
                return (static_cast<double>((z ^ (z >> 31)) >> 11) + 0.5) / 9007199254740992.0;
            };
            return std::sqrt(-2 * std::log(u())) * std::cos(2 * M_PI * u());
        };
        for (float &v : pos)
            v = static_cast<float>(0.5 + 0.5 * normal());
        for (float &v : neg)
            v = static_cast<float>(-1.5 + 0.6 * normal());
    }
};

Data &data() {
    static Data d;
    return d;
}

void sorted_argmax(benchmark::State &state) {
    const Data &d = data();
    double v = 0;
    for (auto _ : state)
        v = afm::learn::f1_argmax(d.pos.data(), d.pos.size(), d.neg.data(), d.neg.size()).value;
    benchmark::DoNotOptimize(v);
}

// Alg. 2: sort both, then every (a, b).
void quadratic_argmax(benchmark::State &state) {
    const Data &d = data();
    double best = 0;
    for (auto _ : state) {
        std::vector<float> p = d.pos, n = d.neg;
        std::sort(p.rbegin(), p.rend());
        std::sort(n.rbegin(), n.rend());
        std::vector<double> sp(p.size() + 1, 0), sn(n.size() + 1, 0);
        for (size_t i = 0; i < p.size(); ++i)
            sp[i + 1] = sp[i] + p[i];
        for (size_t i = 0; i < n.size(); ++i)
            sn[i + 1] = sn[i] + n[i];
        const size_t np = p.size();
        best = -1e300;
        for (size_t a = 0; a <= np; ++a)
            for (size_t b = 0; b <= n.size(); ++b) {
                const double f1 = a ? 2.0 * a / static_cast<double>(np + a + b) : 0.0;
                best = std::max(best, (1 - f1) - 2 * (sp[np] - sp[a]) + 2 * sn[b]);
            }
    }
    benchmark::DoNotOptimize(best);
    const double fast = afm::learn::f1_argmax(d.pos.data(), d.pos.size(), d.neg.data(), d.neg.size()).value;
    if (std::abs(fast - best) > 1e-6 * std::max(1.0, std::abs(best)))
        afm_bench::die("the sorted argmax (%g) and Alg. 2 (%g) disagree", fast, best);
}

const bool registered = [] {
    benchmark::RegisterBenchmark("ssvm_argmax/afm_sorted/1k_pos_1M_neg", sorted_argmax)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark("ssvm_argmax/alg2_quadratic/1k_pos_1M_neg", quadratic_argmax)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
    afm_bench::peer("ssvm_argmax/afm_sorted/1k_pos_1M_neg", "ssvm_argmax/alg2_quadratic/1k_pos_1M_neg");
    return true;
}();

} // namespace
