// afm-eval: k-fold cross-validation over rooms with the thesis's protocol
// (§3.4.2: max over z; a predicted (x, y, θ) is a true positive when a
// ground-truth skeleton stands at that x, y within ±π/6), for any of afm's
// learners, printed in the shape of Tables 3.1 and 5.2 and written as CSV.
//
// Folds: the rooms are dealt round-robin into k folds (sorted by path, so
// kinds spread over the folds). For each fold, the other rooms train; one of
// them in every `valid_every` is held out of training for validation (model
// and threshold selection), and the fold's rooms test.
//
// Uses the library's internal C++ learning interface, like afm-train.
#include "afm/afm.h"
#include "learn/classifier.h"
#include "learn/liblinear_learners.h"
#include "learn/naive_bayes.h"
#include "learn/ssvm.h"

#include <getopt.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace afm::learn;

namespace {

const char kUsage[] =
    "usage: afm-eval [options] ROOM_DIR...\n"
    "\n"
    "K-fold cross-validation over rooms (each ROOM_DIR with room.ply or room.pcd\n"
    "and labels.json with expanded poses) with the thesis's protocol. Prints, per\n"
    "affordance and learner, precision, recall, F1 and accuracy pooled over the\n"
    "test folds, and the mean and spread of the per-fold F1.\n"
    "\n"
    "options:\n"
    "  -k, --folds K            folds (default 4)\n"
    "  -a, --affordance NAME    evaluate this affordance (repeatable; default all three)\n"
    "  -l, --learner LIST       comma-separated learners (default ssvm,logreg-f1);\n"
    "                           known: ssvm, logreg-f1, svm-undersample, svm-cost,\n"
    "                           svm-focused, zsvm, nb-gauss, nb-kde\n"
    "      --iterations N       ssvm cutting-plane iterations (default 40)\n"
    "      --valid-every K      hold out every K-th training room for validation (default 4)\n"
    "      --csv FILE           also write the per-fold results as CSV\n"
    "      --threads N          threads for scoring rooms (default 0 = all cores)\n"
    "  -q, --quiet              no progress on stderr\n"
    "  -h, --help               show this help\n"
    "\n"
    "exit status: 0 on success, 1 when evaluation fails, 2 on bad usage.\n";

[[noreturn]] void usage_error(const std::string &msg) {
    std::fprintf(stderr, "afm-eval: %s\nTry 'afm-eval --help'.\n", msg.c_str());
    std::exit(2);
}

[[noreturn]] void die(const std::string &msg) {
    std::fprintf(stderr, "afm-eval: %s\n", msg.c_str());
    std::exit(1);
}

std::vector<std::string> split(const std::string &s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty())
            out.push_back(item);
    return out;
}

struct Room {
    std::string dir;
    afm_scene_t *scene = nullptr;
    afm_labels_t *labels = nullptr;
};

Room load_room(const std::string &dir) {
    Room r;
    r.dir = dir;
    if (afm_labels_load_room(dir.c_str(), nullptr, &r.scene, &r.labels) != AFM_OK)
        die(afm_error_detail());
    return r;
}

struct Options {
    int iterations = 40;
    int threads = 0;
    bool quiet = false;
};

std::unique_ptr<Classifier> train(const std::string &learner, const Dataset &tr, const Dataset &va, const Options &o) {
    if (learner == "ssvm") {
        SsvmParams p;
        p.max_iterations = o.iterations;
        p.nthreads = o.threads;
        SsvmResult r = train_ssvm(tr, va, p);
        return std::make_unique<LinearClassifier>("ssvm", r.history[r.best].model);
    }
    if (learner == "nb-gauss" || learner == "nb-kde") {
        NaiveBayesParams p;
        p.nthreads = 1;
        p.tune = va.size() ? &va : nullptr;
        return learner == "nb-gauss" ? fit_nb_gauss(tr, p) : fit_nb_kde(tr, p);
    }
    LinearLearnerParams p;
    p.nthreads = o.threads;
    return train_linear_learner(learner, tr, va, p);
}

Counts test(const Classifier &c, const Dataset &d, int threads) {
    Counts total;
    std::vector<float> scores;
    for (size_t s = 0; s < d.size(); ++s) {
        scores.resize(d.scene(s).count());
        c.score_scene(d, s, scores.data(), threads);
        int dims[4];
        afm_pose_iter_dims(d.scene(s).it.get(), dims, nullptr);
        total += evaluate(dims, scores.data(), d.scene(s).positive.data(), c.threshold, M_PI / 6);
    }
    return total;
}

} // namespace

int main(int argc, char **argv) {
    int folds = 4, valid_every = 4;
    std::vector<std::string> affordances, learners = {"ssvm", "logreg-f1"};
    const char *csv_path = nullptr;
    Options o;
    enum { kIterations = 256, kValidEvery, kCsv, kThreads };
    static const option opts[] = {{"folds", required_argument, nullptr, 'k'},
                                  {"affordance", required_argument, nullptr, 'a'},
                                  {"learner", required_argument, nullptr, 'l'},
                                  {"iterations", required_argument, nullptr, kIterations},
                                  {"valid-every", required_argument, nullptr, kValidEvery},
                                  {"csv", required_argument, nullptr, kCsv},
                                  {"threads", required_argument, nullptr, kThreads},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int ch;
    while ((ch = getopt_long(argc, argv, "k:a:l:qh", opts, nullptr)) != -1) {
        switch (ch) {
        case 'k': folds = std::atoi(optarg); break;
        case 'a': affordances.push_back(optarg); break;
        case 'l': learners = split(optarg); break;
        case kIterations: o.iterations = std::atoi(optarg); break;
        case kValidEvery: valid_every = std::atoi(optarg); break;
        case kCsv: csv_path = optarg; break;
        case kThreads: o.threads = std::atoi(optarg); break;
        case 'q': o.quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: std::fputs("Try 'afm-eval --help'.\n", stderr); return 2;
        }
    }
    const int n_rooms = argc - optind;
    if (folds < 2 || folds > n_rooms)
        usage_error("need at least 2 folds and one room per fold");
    if (valid_every < 2 || o.iterations < 1)
        usage_error("--valid-every must be at least 2 and --iterations at least 1");
    const std::vector<std::string> known = {"ssvm",        "logreg-f1", "svm-undersample", "svm-cost",
                                            "svm-focused", "zsvm",      "nb-gauss",        "nb-kde"};
    for (const std::string &l : learners) {
        bool ok = false;
        for (const std::string &k : known)
            ok = ok || l == k;
        if (!ok)
            usage_error("unknown learner '" + l + "'");
    }
    if (affordances.empty())
        for (int i = 0; i < afm_skeleton_builtin_count(); ++i) {
            afm_skeleton_t sk;
            afm_skeleton_builtin(i, &sk);
            affordances.push_back(sk.name);
        }
    std::vector<Room> rooms;
    for (int i = optind; i < argc; ++i) {
        if (!o.quiet)
            std::fprintf(stderr, "afm-eval: loading %s\n", argv[i]);
        rooms.push_back(load_room(argv[i]));
    }
    FILE *csv = nullptr;
    if (csv_path) {
        csv = std::fopen(csv_path, "w");
        if (!csv)
            die(std::string("cannot write ") + csv_path);
        std::fprintf(csv, "affordance,learner,fold,test_rooms,predicted,tp,truth,found,precision,recall,f1,accuracy,seconds\n");
    }

    std::printf("%d-fold cross-validation over %d rooms (thesis protocol, ±30°)\n", folds, n_rooms);
    std::printf("%-18s %-16s %9s %9s %9s %9s %14s\n", "affordance", "learner", "precision", "recall", "F1", "accuracy",
                "F1 per fold");
    for (const std::string &name : affordances) {
        afm_skeleton_t sk;
        if (afm_skeleton_builtin_by_name(name.c_str(), &sk) != AFM_OK)
            die("unknown affordance '" + name + "'");
        for (const std::string &learner : learners) {
            Counts pooled;
            std::vector<double> per_fold;
            for (int f = 0; f < folds; ++f) {
                const auto t0 = std::chrono::steady_clock::now();
                Dataset tr(sk, nullptr, nullptr), va(sk, nullptr, nullptr), te(sk, nullptr, nullptr);
                int seen = 0;
                try {
                    for (int i = 0; i < n_rooms; ++i) {
                        if (i % folds == f)
                            te.add(rooms[i].scene, rooms[i].labels, rooms[i].dir);
                        else
                            (++seen % valid_every == 0 ? va : tr).add(rooms[i].scene, rooms[i].labels, rooms[i].dir);
                    }
                } catch (const std::exception &e) {
                    die(e.what());
                }
                if (tr.positives() == 0) {
                    std::fprintf(stderr, "afm-eval: %s fold %d: no positive training pose; skipped\n", name.c_str(), f);
                    continue;
                }
                std::unique_ptr<Classifier> c;
                try {
                    c = train(learner, tr, va, o);
                } catch (const std::exception &e) {
                    die(name + " " + learner + ": " + e.what());
                }
                if (!c)
                    die(name + " " + learner + ": training failed");
                const Counts r = test(*c, te, o.threads);
                const double secs =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                pooled += r;
                per_fold.push_back(r.f1());
                if (!o.quiet)
                    std::fprintf(stderr, "afm-eval: %s %s fold %d: P %.3f R %.3f F1 %.3f (%.0f s)\n", name.c_str(),
                                 learner.c_str(), f, r.precision(), r.recall(), r.f1(), secs);
                if (csv)
                    std::fprintf(csv, "%s,%s,%d,%zu,%llu,%llu,%llu,%llu,%.4f,%.4f,%.4f,%.6f,%.1f\n", name.c_str(),
                                 learner.c_str(), f, te.size(), static_cast<unsigned long long>(r.predicted),
                                 static_cast<unsigned long long>(r.tp), static_cast<unsigned long long>(r.truth),
                                 static_cast<unsigned long long>(r.found), r.precision(), r.recall(), r.f1(),
                                 r.accuracy(), secs);
            }
            double mean = 0, sd = 0;
            for (double v : per_fold)
                mean += v / per_fold.size();
            for (double v : per_fold)
                sd += (v - mean) * (v - mean) / per_fold.size();
            std::printf("%-18s %-16s %9.3f %9.3f %9.3f %9.4f %8.3f ± %.3f\n", name.c_str(), learner.c_str(),
                        pooled.precision(), pooled.recall(), pooled.f1(), pooled.accuracy(), mean, std::sqrt(sd));
            std::fflush(stdout);
        }
    }
    if (csv)
        std::fclose(csv);
    for (Room &r : rooms) {
        afm_labels_destroy(r.labels);
        afm_scene_destroy(r.scene);
    }
    return 0;
}
