// quadratic_features: an experiment, not part of afm. Does the plug-in
// learner (logistic regression with an F1-tuned threshold, as logreg-f1)
// close its gap to naive Bayes on standing-working when it also sees
// squared features? Three feature maps on one fold of afm-eval's 4-fold
// protocol (rooms dealt round-robin, every 4th training room validates):
//   logreg      the 3 030 features
//   logreg+d2   and the 15 squared joint distances d_j^2
//   logreg+x2   and every feature squared (6 060): the function class of a
//               Gaussian naive Bayes (a quadratic per feature), but trained
//               discriminatively
// Training as logreg-f1 (lib/src/learn/liblinear_learners.cpp): all
// positives and 50 000 negatives, negatives weighted back to their share,
// features scaled by their RMS, liblinear L2R_LR, the C with the best
// validation F1 at its F1-best threshold. Scores of the squared maps are
// computed pose by pose (the library's scorer has no squared channels).
//
//   make experiments
//   build/experiments/quadratic_features FOLD ROOM_DIR...   (docs/results.md)
//
// Prints one line per feature map: the C chosen, validation F1, and the
// test rooms' precision, recall and F1 by the thesis's protocol.
#include "afm/afm.h"
#include "learn/classifier.h"
#include "learn/dataset.h"
#include "learn/metrics.h"

#include <linear.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace afm::learn;

struct Room {
    std::string dir;
    afm_scene_t *scene;
    afm_labels_t *labels;
};

// Per scene: the 15 distances of every pose.
std::vector<std::vector<float>> distances(const Dataset &d) {
    std::vector<std::vector<float>> out(d.size());
    std::vector<float> x(d.dims());
    for (size_t s = 0; s < d.size(); ++s) {
        const uint64_t n = d.scene(s).count();
        out[s].resize(n * 15);
        for (uint64_t i = 0; i < n; ++i) {
            d.features(s, i, x.data());
            std::copy(x.begin(), x.begin() + 15, out[s].begin() + i * 15);
        }
    }
    return out;
}

// Scores w·x + b (+ Σ v_j d_j² when v is non-empty) of every pose.
std::vector<std::vector<float>> scores(const Dataset &d, const std::vector<float> &w, float b,
                                       const std::vector<float> &v, const std::vector<std::vector<float>> &dist) {
    std::vector<std::vector<float>> out(d.size());
    for (size_t s = 0; s < d.size(); ++s) {
        out[s].resize(d.scene(s).count());
        d.score(s, w.data(), b, out[s].data(), 0);
        if (!v.empty())
            for (uint64_t i = 0; i < out[s].size(); ++i) {
                float q = 0;
                for (int j = 0; j < 15; ++j) {
                    const float dj = dist[s][i * 15 + j];
                    q += v[j] * dj * dj;
                }
                out[s][i] += q;
            }
    }
    return out;
}

// Scores w·x + Σ v_k x_k² + b of every pose, features computed per pose.
std::vector<std::vector<float>> scores_all(const Dataset &d, const std::vector<float> &w, float b,
                                           const std::vector<float> &v) {
    std::vector<std::vector<float>> out(d.size());
    std::vector<float> x(d.dims());
    for (size_t s = 0; s < d.size(); ++s) {
        out[s].resize(d.scene(s).count());
        for (uint64_t i = 0; i < out[s].size(); ++i) {
            d.features(s, i, x.data());
            double a = b;
            for (int k = 0; k < d.dims(); ++k)
                a += (w[k] + v[k] * x[k]) * x[k];
            out[s][i] = static_cast<float>(a);
        }
    }
    return out;
}

Counts counts_at(const Dataset &d, const std::vector<std::vector<float>> &sc, float t) {
    Counts total;
    for (size_t s = 0; s < d.size(); ++s) {
        int dims[4];
        afm_pose_iter_dims(d.scene(s).it.get(), dims, nullptr);
        total += evaluate(dims, sc[s].data(), d.scene(s).positive.data(), t, M_PI / 6);
    }
    return total;
}

float tune(const Dataset &d, const std::vector<std::vector<float>> &sc, double *f1) {
    std::vector<float> pool;
    for (size_t s = 0; s < d.size(); ++s)
        for (uint32_t i : d.scene(s).positives)
            pool.push_back(sc[s][i]);
    std::sort(pool.begin(), pool.end());
    const size_t steps = std::min<size_t>(pool.size(), 64);
    float best_t = 0;
    double best = -1;
    for (size_t k = 0; k < steps; ++k) {
        const float t = std::nextafter(pool[k * (pool.size() - 1) / std::max<size_t>(1, steps - 1)], -INFINITY);
        const double f = counts_at(d, sc, t).f1();
        if (f > best) {
            best = f;
            best_t = t;
        }
    }
    *f1 = best;
    return best_t;
}

void quiet(const char *) {}

int main(int argc, char **argv) {
    if (argc < 6 || std::strcmp(argv[1], "--help") == 0) {
        std::fprintf(stderr, "usage: quadratic_features FOLD ROOM_DIR...   (fold 0-3 of 4; at least 4 rooms)\n"
                             "environment: MODES_FROM=1 or 2 skips the first feature maps;\n"
                             "             AFFORDANCE=NAME (default standing-working)\n");
        return argc >= 2 && std::strcmp(argv[1], "--help") == 0 ? 0 : 2;
    }
    const int fold = std::atoi(argv[1]);
    std::vector<Room> rooms;
    for (int i = 2; i < argc; ++i) {
        Room r{argv[i], nullptr, nullptr};
        if (afm_labels_load_room(argv[i], nullptr, &r.scene, &r.labels) != AFM_OK) {
            std::fprintf(stderr, "%s\n", afm_error_detail());
            return 1;
        }
        rooms.push_back(r);
    }
    const char *affordance = std::getenv("AFFORDANCE") ? std::getenv("AFFORDANCE") : "standing-working";
    afm_skeleton_t sk;
    if (afm_skeleton_builtin_by_name(affordance, &sk) != AFM_OK) {
        std::fprintf(stderr, "quadratic_features: unknown affordance %s\n", affordance);
        return 2;
    }
    Dataset tr(sk, nullptr, nullptr), va(sk, nullptr, nullptr), te(sk, nullptr, nullptr);
    int seen = 0;
    for (size_t i = 0; i < rooms.size(); ++i) {
        if (static_cast<int>(i % 4) == fold)
            te.add(rooms[i].scene, rooms[i].labels, rooms[i].dir);
        else
            (++seen % 4 == 0 ? va : tr).add(rooms[i].scene, rooms[i].labels, rooms[i].dir);
    }
    std::fprintf(stderr, "%s fold %d: %zu train, %zu valid, %zu test rooms\n", affordance, fold, tr.size(), va.size(),
                 te.size());
    const Sample smp = draw_sample(tr, 50000, 1);
    const int D = smp.dims;
    std::fprintf(stderr, "sample %zu rows, %.0f negatives in the data\n", smp.rows(), smp.negatives_total);
    const int first_mode = std::getenv("MODES_FROM") ? std::atoi(std::getenv("MODES_FROM")) : 0;
    const auto dva = first_mode < 2 ? distances(va) : std::vector<std::vector<float>>(),
               dte = first_mode < 2 ? distances(te) : std::vector<std::vector<float>>();
    std::fprintf(stderr, "distances cached\n");
    set_print_string_function(quiet);
    for (int mode = first_mode; mode < 3; ++mode) {
        const int E = mode == 1 ? 15 : mode == 2 ? D : 0; // extra features
        const int DD = D + E;
        // Scale by RMS (as liblinear_problem.h), rows sparse.
        std::vector<double> scale(DD, 0.0);
        const size_t R = smp.rows();
        auto val = [&](size_t r, int k) -> double {
            const float *x = smp.x.data() + r * D;
            return k < D ? x[k] : static_cast<double>(x[k - D]) * x[k - D];
        };
        for (size_t r = 0; r < R; ++r)
            for (int k = 0; k < DD; ++k) {
                const double v = val(r, k);
                scale[k] += v * v;
            }
        for (int k = 0; k < DD; ++k)
            scale[k] = scale[k] > 0 ? std::sqrt(scale[k] / R) : 1.0;
        std::vector<std::vector<feature_node>> rows(R);
        std::vector<feature_node *> xp(R);
        std::vector<double> y(R);
        for (size_t r = 0; r < R; ++r) {
            for (int k = 0; k < DD; ++k) {
                const double v = val(r, k);
                if (v != 0)
                    rows[r].push_back({k + 1, v / scale[k]});
            }
            rows[r].push_back({DD + 1, 10.0});
            rows[r].push_back({-1, 0});
            xp[r] = rows[r].data();
            y[r] = smp.y[r] > 0 ? 1 : -1;
        }
        size_t npos = 0;
        for (auto v : smp.y)
            npos += v > 0;
        problem prob{};
        prob.l = static_cast<int>(R);
        prob.n = DD + 1;
        prob.y = y.data();
        prob.x = xp.data();
        prob.bias = -1; // the bias node is in the rows
        int labels[2] = {1, -1};
        double weights[2] = {1.0, smp.negatives_total / static_cast<double>(R - npos)};
        double best_f1 = -1, best_c = 0;
        float best_t = 0;
        std::vector<float> best_w, best_v;
        float best_b = 0;
        for (double c : mode == 2 ? std::vector<double>{0.5, 8.0} : std::vector<double>{0.125, 0.5, 2.0, 8.0, 32.0}) {
            parameter p{};
            p.solver_type = L2R_LR;
            p.eps = 0.01;
            p.C = c;
            p.nr_weight = 2;
            p.weight_label = labels;
            p.weight = weights;
            srand(1);
            model *m = train(&prob, &p);
            const double sign = m->label[0] == 1 ? 1.0 : -1.0;
            std::vector<float> w(D), v(E);
            for (int k = 0; k < D; ++k)
                w[k] = static_cast<float>(sign * m->w[k] / scale[k]);
            for (int k = 0; k < E; ++k)
                v[k] = static_cast<float>(sign * m->w[D + k] / scale[D + k]);
            const float b = static_cast<float>(sign * m->w[DD] * 10.0);
            free_and_destroy_model(&m);
            double f1 = 0;
            const float t = tune(va, mode == 2 ? scores_all(va, w, b, v) : scores(va, w, b, v, dva), &f1);
            std::fprintf(stderr, "  mode %d C %g: valid F1 %.4f\n", mode, c, f1);
            if (f1 > best_f1) {
                best_f1 = f1;
                best_c = c;
                best_t = t;
                best_w = w;
                best_v = v;
                best_b = b;
            }
        }
        const auto test_scores =
            mode == 2 ? scores_all(te, best_w, best_b, best_v) : scores(te, best_w, best_b, best_v, dte);
        const Counts tc = counts_at(te, test_scores, best_t);
        std::printf("%s fold %d %s: C %g valid F1 %.4f test P %.4f R %.4f F1 %.4f "
                    "(predicted %llu tp %llu truth %llu found %llu)\n",
                    affordance, fold, mode == 2 ? "logreg+x2" : mode ? "logreg+d2" : "logreg", best_c, best_f1,
                    tc.precision(), tc.recall(), tc.f1(),
                    (unsigned long long)tc.predicted, (unsigned long long)tc.tp, (unsigned long long)tc.truth,
                    (unsigned long long)tc.found);
        std::fflush(stdout);
    }
    return 0;
}
