// Learning benchmarks.
//
// 1. The S-SVM's loss-augmented argmax (thesis Alg. 2) at 1 000 positives
//    and 1 M negatives: the sort-based exact argmax of afm (lib/src/learn/
//    f1_argmax.h) beside Alg. 2 as printed, which tries every pair (a, b)
//    over sorted scores — O(P·N), SVM^perf's loop. Scores are drawn from two
//    normal distributions as a half-trained classifier gives them.
// 2. S-SVM training (lib/src/learn/ssvm.h) on four rooms of the benchmark
//    set (office, living, workshop, kitchen, seed 0: the *-00 rooms of
//    afm-synth --benchmark), standing-working, a fixed number of cutting-
//    plane iterations: wall time, where it goes per iteration, and peak
//    memory. Beside it, for scale, liblinear's L2-loss dual SVM — the solver
//    of the SVM baselines — on all positives and 50 000 negatives of the
//    same rooms. They solve different problems, so they are not paired as
//    peers: the line says what a baseline's training costs next to the
//    S-SVM's.
//
// Memory: peak resident set growth, read from VmHWM in /proc/self/status
// after resetting it (writing 5 to /proc/self/clear_refs, Linux ≥ 4.0), and
// the peak of C++ heap bytes live beyond the start (operator new is counted
// in this program; liblinear's and Eigen's malloc are not, the RSS figure
// sees them).
#include "bench_util.h"

#include "afm/afm.h"
#include "learn/f1_argmax.h"
#include "learn/liblinear_problem.h"
#include "learn/ssvm.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <string>
#include <vector>

// --- counted C++ heap: live and peak bytes through operator new ------------
namespace {
std::atomic<int64_t> g_live{0}, g_peak{0};

void *counted_alloc(size_t n, size_t align) {
    // A header before the block keeps its size (16 bytes, or the alignment).
    const size_t head = std::max<size_t>(16, align);
    void *raw = nullptr;
    if (align <= 16)
        raw = std::malloc(n + head);
    else if (posix_memalign(&raw, align, n + head) != 0)
        raw = nullptr;
    if (!raw)
        throw std::bad_alloc();
    char *p = static_cast<char *>(raw) + head;
    reinterpret_cast<size_t *>(p)[-1] = n;
    reinterpret_cast<size_t *>(p)[-2] = head;
    const int64_t live = g_live += static_cast<int64_t>(n);
    int64_t peak = g_peak.load();
    while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
    }
    return p;
}

void counted_free(void *p) {
    if (!p)
        return;
    const size_t n = static_cast<size_t *>(p)[-1], head = static_cast<size_t *>(p)[-2];
    g_live -= static_cast<int64_t>(n);
    std::free(static_cast<char *>(p) - head);
}
} // namespace

void *operator new(size_t n) { return counted_alloc(n, 16); }
void *operator new[](size_t n) { return counted_alloc(n, 16); }
void *operator new(size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<size_t>(a)); }
void *operator new[](size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<size_t>(a)); }
void *operator new(size_t n, const std::nothrow_t &) noexcept {
    try {
        return counted_alloc(n, 16);
    } catch (...) {
        return nullptr;
    }
}
void *operator new[](size_t n, const std::nothrow_t &) noexcept {
    try {
        return counted_alloc(n, 16);
    } catch (...) {
        return nullptr;
    }
}
void operator delete(void *p) noexcept { counted_free(p); }
void operator delete[](void *p) noexcept { counted_free(p); }
void operator delete(void *p, size_t) noexcept { counted_free(p); }
void operator delete[](void *p, size_t) noexcept { counted_free(p); }
void operator delete(void *p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void *p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void *p, size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void *p, size_t, std::align_val_t) noexcept { counted_free(p); }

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

// --- memory probes -----------------------------------------------------------

// A field of /proc/self/status in kB (VmRSS, VmHWM), or -1.
long status_kb(const char *field) {
    std::ifstream f("/proc/self/status");
    std::string line;
    const size_t n = std::strlen(field);
    while (std::getline(f, line))
        if (line.compare(0, n, field) == 0 && line.size() > n && line[n] == ':')
            return std::atol(line.c_str() + n + 1);
    return -1;
}

// Measures the peak memory of a stretch of code: construct, run, read.
struct MemoryProbe {
    long rss0 = 0;
    int64_t heap0 = 0;
    bool reset = false;
    MemoryProbe() {
        std::ofstream c("/proc/self/clear_refs");
        c << "5" << std::flush; // reset VmHWM to the current RSS
        reset = c.good();
        rss0 = status_kb("VmRSS");
        heap0 = g_live.load();
        g_peak.store(heap0);
    }
    // Peak RSS growth (MB; NaN when VmHWM could not be reset) and peak C++
    // heap growth (MB) since construction.
    double rss_mb() const { return reset ? (status_kb("VmHWM") - rss0) / 1024.0 : NAN; }
    double heap_mb() const { return static_cast<double>(g_peak.load() - heap0) / (1024.0 * 1024.0); }
};

// --- the rooms ---------------------------------------------------------------

// office, living, workshop and kitchen of seed 0 with expanded labels,
// exactly as afm-synth --benchmark makes them (default parameters).
struct Rooms {
    std::vector<afm_synth_room_t *> synth;
    std::vector<afm_scene_t *> scenes;
    std::vector<afm_labels_t *> labels;
    double seconds = 0;
    Rooms() {
        const auto t0 = std::chrono::steady_clock::now();
        afm_skeleton_t sk[3];
        for (int i = 0; i < 3; ++i)
            afm_skeleton_builtin(i, &sk[i]);
        for (int kind = 0; kind < AFM_ROOM_KIND_COUNT; ++kind) {
            afm_synth_params_t p;
            afm_synth_params_default(&p);
            p.kind = kind;
            p.seed = 0;
            afm_synth_room_t *room = afm_synth_room_create(&p);
            if (!room)
                afm_bench::die("cannot generate a %s: %s", afm_room_kind_name(kind), afm_error_detail());
            afm_labels_t *l = afm_labels_create();
            afm_scene_t *s = afm_scene_create(afm_synth_room_cloud(room), nullptr);
            if (!l || !s || afm_synth_room_labels(room, l) != AFM_OK || afm_labels_expand(l, s, sk, 3, nullptr) != AFM_OK)
                afm_bench::die("cannot label the %s: %s", afm_room_kind_name(kind), afm_error_detail());
            synth.push_back(room);
            scenes.push_back(s);
            labels.push_back(l);
        }
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "bench_learn: generated 4 benchmark rooms in %.1f s\n", seconds);
    }
    afm::learn::Dataset dataset(const char *affordance) const {
        afm_skeleton_t sk;
        afm_skeleton_builtin_by_name(affordance, &sk);
        afm::learn::Dataset d(sk, nullptr, nullptr);
        for (size_t i = 0; i < scenes.size(); ++i)
            d.add(scenes[i], labels[i], afm_room_kind_name(static_cast<int>(i)));
        return d;
    }
};

Rooms &rooms() {
    static Rooms r;
    return r;
}

constexpr int kSsvmIterations = 10;

// state.range(0): 0 = plain cutting planes (SsvmParams' default), 1 = with
// the line search, here from w = 0 (where it stalls: docs/results.md).
void ssvm_training(benchmark::State &state) {
    const afm::learn::Dataset train = rooms().dataset("standing-working");
    const afm::learn::Dataset none(train.skeleton(), nullptr, nullptr);
    afm::learn::SsvmParams p;
    p.line_search = state.range(0) != 0;
    p.max_iterations = kSsvmIterations;
    p.epsilon = 0; // run every iteration
    p.nthreads = 1;
    afm::learn::SsvmResult r;
    double rss = 0, heap = 0;
    for (auto _ : state) {
        MemoryProbe probe;
        const auto t0 = std::chrono::steady_clock::now();
        r = afm::learn::train_ssvm(train, none, p);
        state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        rss = probe.rss_mb();
        heap = probe.heap_mb();
    }
    double t_score = 0, t_argmax = 0, t_line = 0, t_plane = 0, t_qp = 0;
    for (const afm::learn::SsvmIteration &it : r.history) {
        t_score += it.t_score;
        t_argmax += it.t_argmax;
        t_line += it.t_line;
        t_plane += it.t_plane;
        t_qp += it.t_qp;
    }
    const double n = static_cast<double>(std::max<size_t>(1, r.history.size()));
    state.counters["ms/iteration"] = r.history.empty() ? 0 : 1e3 * r.history.back().seconds / n;
    state.counters["score_ms/iteration"] = 1e3 * t_score / n;
    state.counters["argmax_ms/iteration"] = 1e3 * t_argmax / n;
    state.counters["line_ms/iteration"] = 1e3 * t_line / n;
    state.counters["plane_ms/iteration"] = 1e3 * t_plane / n;
    state.counters["qp_ms/iteration"] = 1e3 * t_qp / n;
    state.counters["peak_rss_MB"] = rss;
    state.counters["peak_heap_MB"] = heap;
    state.counters["poses"] = static_cast<double>(train.poses());
    std::fprintf(stderr,
                 "bench_learn: S-SVM on %llu poses (%llu positive), %zu iterations: training F1 %.3f, objective %.5g, "
                 "gap %.3g at the last; peak RSS +%.1f MB, C++ heap +%.1f MB\n",
                 static_cast<unsigned long long>(train.poses()), static_cast<unsigned long long>(train.positives()),
                 r.history.size(), r.history.empty() ? 0.0 : r.history.back().train.f1(),
                 r.history.empty() ? 0.0 : r.history.back().objective, r.history.empty() ? 0.0 : r.history.back().gap,
                 rss, heap);
}

void liblinear_svm(benchmark::State &state) {
    using namespace afm::learn;
    const Dataset train = rooms().dataset("standing-working");
    double rss = 0, heap = 0, build_s = 0;
    size_t rows = 0;
    for (auto _ : state) {
        MemoryProbe probe;
        auto t0 = std::chrono::steady_clock::now();
        const std::vector<RowRef> r = sample_rows(train, 50000, 1);
        const std::vector<double> scale = feature_scale(train);
        SparseProblem sp(train, r, scale, 10.0);
        build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rows = sp.rows();
        LinearTrainOptions o; // L2R_L2LOSS_SVC_DUAL, C = 1, eps 0.1: the baselines' solver
        t0 = std::chrono::steady_clock::now();
        const std::vector<double> w = train_liblinear(sp, o);
        state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        benchmark::DoNotOptimize(w.data());
        rss = probe.rss_mb();
        heap = probe.heap_mb();
    }
    state.counters["build_ms"] = 1e3 * build_s;
    state.counters["rows"] = static_cast<double>(rows);
    state.counters["peak_rss_MB"] = rss;
    state.counters["peak_heap_MB"] = heap;
}

const bool registered = [] {
    benchmark::RegisterBenchmark("ssvm_argmax/afm_sorted/1k_pos_1M_neg", sorted_argmax)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark("ssvm_argmax/alg2_quadratic/1k_pos_1M_neg", quadratic_argmax)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
    afm_bench::peer("ssvm_argmax/afm_sorted/1k_pos_1M_neg", "ssvm_argmax/alg2_quadratic/1k_pos_1M_neg");
    benchmark::RegisterBenchmark("ssvm_train/afm_1thread/4rooms_standing_10it", ssvm_training)
        ->Arg(0)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);
    benchmark::RegisterBenchmark("ssvm_train/afm_1thread/4rooms_standing_10it_line_search", ssvm_training)
        ->Arg(1)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);
    benchmark::RegisterBenchmark("linear_svm/liblinear_l2dual/4rooms_standing_50k", liblinear_svm)
        ->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);
    return true;
}();

} // namespace
