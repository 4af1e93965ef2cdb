// The learner on the extremely imbalanced peer sets (issue #16):
// ../shared/tools/gen_imbalanced.py's gauss and mixture kinds, 1 M rows of
// 30 features, 999 positives (scripts/peer-data.sh writes
// $BUILD/peer/KIND_s{1,2,3}.svm: train, validation, test). A kind whose
// files are absent is skipped.
//
//   ssvm_train/afm/KIND_1M        afm's S-SVM for F1 (learn/ssvm_matrix.h),
//                                  C = 1000, ε = 0.1, bias 1: SVM^perf's
//                                  `svm_perf_learn -c 1000 -l 1 -w 3 --b 1`
//   linear_svm/liblinear/KIND_1M  liblinear's L2-regularised logistic
//                                  regression (-s 0, C = 1, eps 0.01) on the
//                                  same rows: the plug-in learner's solver.
// They solve different problems; the pair says what the F1 learner costs
// beside the standard linear solver on the same data. SVM^perf itself may
// not be shipped or built here (its licence): docs/benchmarks.md quotes the
// issue's measurement of it on this machine, 135 cpu-s. Parsing the files
// is not timed. Counters: iterations, the certified gap, test F1 at the
// model's own threshold and at the one tuned on the validation file.
#include "bench_util.h"

#include "learn/feature_matrix.h"
#include "learn/ssvm_matrix.h"

#include <linear.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

using namespace afm::learn;

std::string peer_dir() {
    const char *d = std::getenv("AFM_PEER_DATA");
    const char *b = std::getenv("BUILD");
    return d ? d : std::string(b ? b : "build") + "/peer";
}

bool exists(const std::string &p) {
    struct stat st;
    return stat(p.c_str(), &st) == 0;
}

struct PeerSet {
    FeatureMatrix train, valid, test;
};

// The set of a kind, read once; the last one read is dropped first (each
// holds 360 MB of floats).
const PeerSet &peer_set(const std::string &kind) {
    static std::string held;
    static std::unique_ptr<PeerSet> set;
    if (held != kind) {
        set.reset();
        set = std::make_unique<PeerSet>();
        const std::string d = peer_dir() + "/" + kind;
        std::fprintf(stderr, "bench_peer_set: reading %s_s{1,2,3}.svm\n", d.c_str());
        set->train = read_svmlight(d + "_s1.svm");
        set->valid = read_svmlight(d + "_s2.svm", set->train.dims);
        set->test = read_svmlight(d + "_s3.svm", set->train.dims);
        held = kind;
    }
    return *set;
}

// Test F1 at the model's threshold (0) and at the validation-tuned one.
void report_f1(benchmark::State &state, const PeerSet &s, const MatrixModel &m) {
    const double own = count_at(score_rows(s.test, m, 0), s.test.y, m.threshold).f1();
    const double t = best_threshold(score_rows(s.valid, m, 0), s.valid.y, nullptr);
    const double tuned = count_at(score_rows(s.test, m, 0), s.test.y, t).f1();
    state.counters["f1_test_own_threshold"] = own;
    state.counters["f1_test_tuned_threshold"] = tuned;
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void afm_ssvm(benchmark::State &state, const std::string &kind) {
    const PeerSet &s = peer_set(kind);
    MatrixSsvmResult r;
    double cpu = 0;
    for (auto _ : state) {
        MatrixSsvmParams p;
        p.c = 1000;
        p.epsilon = 0.1;
        p.bias = 1;
        const double c0 = cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        r = train_matrix_ssvm(s.train, p);
        state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        cpu = cpu_seconds() - c0;
    }
    state.counters["cpu_s"] = cpu;
    state.counters["iterations"] = static_cast<double>(r.history.size());
    state.counters["gap"] = r.history.back().gap;
    state.counters["converged"] = r.converged;
    report_f1(state, s, r.model);
}

void liblinear_logreg(benchmark::State &state, const std::string &kind) {
    const PeerSet &s = peer_set(kind);
    const int d = s.train.dims;
    // liblinear's sparse rows: d features, a bias term, a terminator.
    std::vector<feature_node> nodes(s.train.rows * static_cast<uint64_t>(d + 2));
    std::vector<feature_node *> rows(s.train.rows);
    std::vector<double> y(s.train.rows);
    for (uint64_t i = 0; i < s.train.rows; ++i) {
        feature_node *n = &nodes[i * static_cast<uint64_t>(d + 2)];
        rows[i] = n;
        for (int j = 0; j < d; ++j)
            n[j] = {j + 1, s.train.row(i)[j]};
        n[d] = {d + 1, 1.0};
        n[d + 1] = {-1, 0.0};
        y[i] = s.train.y[i];
    }
    problem prob{};
    prob.l = static_cast<int>(s.train.rows);
    prob.n = d + 1;
    prob.y = y.data();
    prob.x = rows.data();
    prob.bias = -1; // the bias is the constant feature above
    parameter param{};
    param.solver_type = L2R_LR;
    param.C = 1;
    param.eps = 0.01;
    MatrixModel m;
    double cpu = 0;
    for (auto _ : state) {
        const double c0 = cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        model *lm = train(&prob, &param);
        state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        cpu = cpu_seconds() - c0;
        // liblinear orders its labels as it meets them: w scores label[0].
        const double sign = lm->label[0] > 0 ? 1.0 : -1.0;
        m.w.assign(d, 0.0);
        for (int j = 0; j < d; ++j)
            m.w[j] = sign * lm->w[j];
        m.b = sign * lm->w[d];
        free_and_destroy_model(&lm);
    }
    state.counters["cpu_s"] = cpu;
    report_f1(state, s, m);
}

void silence(const char *) {}

const bool registered = [] {
    set_print_string_function(silence);
    for (const std::string kind : {"gauss", "mixture"}) {
        const std::string f = peer_dir() + "/" + kind;
        if (!exists(f + "_s1.svm") || !exists(f + "_s2.svm") || !exists(f + "_s3.svm")) {
            std::fprintf(stderr, "bench_peer_set: no %s_s{1,2,3}.svm (scripts/peer-data.sh): skipped\n", f.c_str());
            continue;
        }
        const std::string afm = "ssvm_train/afm/" + kind + "_1M", peer = "linear_svm/liblinear/" + kind + "_1M";
        benchmark::RegisterBenchmark(afm.c_str(), afm_ssvm, kind)
            ->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);
        benchmark::RegisterBenchmark(peer.c_str(), liblinear_logreg, kind)
            ->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);
        afm_bench::peer(afm, peer);
    }
    return true;
}();

} // namespace
