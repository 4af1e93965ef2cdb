// afm-train: train the affordance classifiers of the thesis on labelled rooms
// and write a model file (docs/formats.md). The default learner is the
// structural SVM optimised for F1 (ch. 5); the linear baselines of ch. 3–4 and
// the plug-in logistic regression are available by name. Every iteration and
// every C is reported, and the model keeps the one that scores best on the
// validation rooms (§5.3).
//
// This tool uses the library's internal C++ learning interface
// (lib/src/learn/): the C API for learning is not designed yet, and a
// training tool is the place to settle what it needs.
#include "afm/afm.h"
#include "common/internal.h"
#include "learn/classifier.h"
#include "learn/liblinear_learners.h"
#include "learn/platt.h"
#include "learn/ssvm.h"
#include "learn/ssvm_cv.h"

#include <getopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace afm::learn;

namespace {

const char kUsage[] =
    "usage: afm-train [options] --out MODEL ROOM_DIR...\n"
    "\n"
    "Trains one linear classifier per affordance on labelled rooms and writes a\n"
    "model file. Each ROOM_DIR holds room.ply (or room.pcd) and labels.json with\n"
    "expanded poses (afm-synth writes both; afm-label expands labels of a real\n"
    "scan). Every VALID-th room is held out for validation: the iteration and C\n"
    "with the best validation F1 (thesis protocol, §3.4.2) are kept, and the Platt\n"
    "calibration is fitted there. With --cv K the S-SVM's C is instead chosen by\n"
    "K-fold cross-validation over the training rooms, and the validation rooms\n"
    "choose only the iteration.\n"
    "\n"
    "options:\n"
    "  -o, --out MODEL          the model file to write (required)\n"
    "  -a, --affordance NAME    train this affordance (repeatable; default: all three)\n"
    "  -l, --learner NAME       ssvm (default), logreg-f1, svm-undersample, svm-cost,\n"
    "                           svm-focused or zsvm\n"
    "  -c, --c LIST             C values to try, comma-separated (ssvm default 1;\n"
    "                           the others search 2^-5 .. 2^15 as in the thesis)\n"
    "      --iterations N       ssvm: cutting-plane iterations (default 40)\n"
    "      --cv K               ssvm: choose C among --c by K-fold cross-validation\n"
    "                           over the training rooms (pooled held-out F1 of each\n"
    "                           fold's best iteration; prints every fold's slack)\n"
    "      --ssvm-init NAME     ssvm: warm start, regularised towards the model of\n"
    "                           learner NAME (logreg-f1) trained on the same rooms\n"
    "                           with its default C grid, threshold folded into the bias\n"
    "      --ssvm-threshold T   ssvm: 'zero' (default) or 'tune' (the F1-best\n"
    "                           threshold on the validation rooms)\n"
    "      --ssvm-epsilon E     ssvm: stop when the duality gap is at most C*E\n"
    "                           (default 0.01)\n"
    "      --ssvm-offset MU     ssvm: cut the next plane at lambda + MU (1 - lambda)\n"
    "                           along the line search (default 0.1; 0: at the best\n"
    "                           iterate)\n"
    "      --ssvm-plain         ssvm: no line search even with --ssvm-init (the line\n"
    "                           search runs only from a warm start: from w = 0 it\n"
    "                           stalls, docs/results.md)\n"
    "      --valid-every K      hold out every K-th room (default 4)\n"
    "      --threads N          threads for scoring rooms (default 0 = all cores)\n"
    "  -q, --quiet              no progress on stderr\n"
    "  -h, --help               show this help\n"
    "\n"
    "exit status: 0 on success, 1 when training or writing fails, 2 on bad usage.\n";

[[noreturn]] void usage_error(const std::string &msg) {
    std::fprintf(stderr, "afm-train: %s\nTry 'afm-train --help'.\n", msg.c_str());
    std::exit(2);
}

[[noreturn]] void die(const std::string &msg) {
    std::fprintf(stderr, "afm-train: %s\n", msg.c_str());
    std::exit(1);
}

std::vector<double> parse_list(const char *s) {
    std::vector<double> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) {
        char *end = nullptr;
        double v = std::strtod(item.c_str(), &end);
        if (end == item.c_str() || *end || !(v > 0) || !std::isfinite(v))
            usage_error("--c needs positive numbers, got '" + item + "'");
        out.push_back(v);
    }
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

std::string now_utc() {
    char buf[32];
    std::time_t t = std::time(nullptr);
    std::tm tm;
    gmtime_r(&t, &tm);
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

struct Trained {
    std::unique_ptr<Classifier> classifier;
    double c = 0;
    double valid_f1 = 0;
};

struct SsvmOptions {
    int iterations = 40;
    int threads = 0;
    bool quiet = false;
    int cv = 0;              // --cv K (0: choose C on the validation rooms)
    std::string init;        // --ssvm-init
    bool tune = false;       // --ssvm-threshold tune
    bool plain = false;      // --ssvm-plain
    double offset = 0.1;     // --ssvm-offset
    double epsilon = 0.01;   // --ssvm-epsilon

    SsvmParams params(double c) const {
        SsvmParams p;
        p.c = c;
        p.max_iterations = iterations;
        p.nthreads = threads;
        p.line_search = !plain && !init.empty(); // see SsvmParams::line_search
        p.plane_offset = offset;
        p.epsilon = epsilon;
        return p;
    }
};

Trained train_ssvm_c(const Dataset &train, const Dataset &valid, std::vector<double> cs, const SsvmOptions &o) {
    const bool quiet = o.quiet;
    Trained best;
    best.valid_f1 = -1;
    LinearModel w0;
    bool have_init = false;
    if (!o.init.empty()) {
        LinearLearnerParams lp;
        lp.nthreads = o.threads;
        std::unique_ptr<Classifier> c = train_linear_learner(o.init, train, valid, lp);
        if (!c || !c->linear(&w0))
            die("--ssvm-init " + o.init + ": not a linear learner");
        w0.b -= c->threshold; // decision at 0
        have_init = true;
        if (!quiet)
            std::fprintf(stderr, "  warm start from %s (threshold %.4g folded into the bias)\n", o.init.c_str(),
                         c->threshold);
    }
    if (o.cv > 0 && cs.size() > 1) {
        SsvmParams p = o.params(1.0);
        if (have_init)
            p.init = &w0;
        if (static_cast<size_t>(o.cv) > train.size())
            die(afm::format("--cv %d: only %zu training rooms", o.cv, train.size()));
        const SsvmCvResult cv = select_ssvm_c(train, o.cv, cs, p, [&](const std::string &m) {
            if (!quiet)
                std::fprintf(stderr, "  cv: %s\n", m.c_str());
        });
        if (!quiet)
            std::fprintf(stderr, "  cv: C %g chosen (pooled held-out F1 %.3f over %d folds)\n", cv.points[cv.best].c,
                         cv.points[cv.best].f1(), o.cv);
        cs = {cv.points[cv.best].c};
    }
    for (double c : cs) {
        SsvmParams p = o.params(c);
        if (have_init)
            p.init = &w0;
        bool slack_positive = false;
        SsvmResult r = train_ssvm(train, valid, p, [&](const SsvmIteration &it) {
            slack_positive = slack_positive || it.slack > 1e-9;
            if (!quiet)
                std::fprintf(stderr,
                             "  C %-8g it %3d  objective %.5g  gap %.3g  risk %.4f  slack %.4f  |w-w0| %.4g  "
                             "lambda %.4f (%d evals)  F1 train %.3f  valid %.3f  %6.1f s (score %.1f line %.1f "
                             "plane %.1f valid %.1f)\n",
                             c, it.iteration, it.objective, it.gap, it.risk, it.slack, it.norm, it.lambda,
                             it.line_evaluations,
                             it.train.f1(), it.valid.f1(), it.seconds, it.t_score, it.t_line, it.t_plane, it.t_valid);
        });
        const SsvmIteration &b = r.history[r.best];
        const double f1 = valid.size() ? b.valid.f1() : b.train.f1();
        if (!quiet)
            std::fprintf(stderr, "  C %g: best iteration %d, validation F1 %.3f, slack %.4f, |w-w0| %.4g%s%s\n", c,
                         b.iteration, f1, b.slack, b.norm, r.converged ? " (converged)" : "",
                         slack_positive ? ""
                         : o.plain      ? " (slack 0 at every iteration: C does not bind; a larger C gives the same model)"
                                        : " (QP slack 0 at every iteration: C acts only through the line search)");
        if (f1 > best.valid_f1) {
            best.valid_f1 = f1;
            best.c = c;
            best.classifier = std::make_unique<LinearClassifier>("ssvm", b.model);
        }
    }
    if (o.tune && valid.size()) {
        double f1 = 0;
        best.classifier->threshold = tune_threshold(*best.classifier, valid, M_PI / 6, &f1, o.threads);
        if (!quiet)
            std::fprintf(stderr, "  threshold %.4g: validation F1 %.3f\n", best.classifier->threshold, f1);
    }
    return best;
}

} // namespace

int main(int argc, char **argv) {
    const char *out = nullptr;
    std::vector<std::string> affordances;
    std::string learner = "ssvm";
    std::vector<double> cs;
    int iterations = 40, valid_every = 4, threads = 0;
    bool quiet = false;
    SsvmOptions so;
    enum { kIterations = 256, kValidEvery, kThreads, kCv, kSsvmInit, kSsvmThreshold, kSsvmPlain, kSsvmOffset,
           kSsvmEpsilon };
    static const option opts[] = {{"out", required_argument, nullptr, 'o'},
                                  {"affordance", required_argument, nullptr, 'a'},
                                  {"learner", required_argument, nullptr, 'l'},
                                  {"c", required_argument, nullptr, 'c'},
                                  {"iterations", required_argument, nullptr, kIterations},
                                  {"valid-every", required_argument, nullptr, kValidEvery},
                                  {"threads", required_argument, nullptr, kThreads},
                                  {"cv", required_argument, nullptr, kCv},
                                  {"ssvm-init", required_argument, nullptr, kSsvmInit},
                                  {"ssvm-threshold", required_argument, nullptr, kSsvmThreshold},
                                  {"ssvm-plain", no_argument, nullptr, kSsvmPlain},
                                  {"ssvm-offset", required_argument, nullptr, kSsvmOffset},
                                  {"ssvm-epsilon", required_argument, nullptr, kSsvmEpsilon},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int ch;
    while ((ch = getopt_long(argc, argv, "o:a:l:c:qh", opts, nullptr)) != -1) {
        switch (ch) {
        case 'o': out = optarg; break;
        case 'a': affordances.push_back(optarg); break;
        case 'l': learner = optarg; break;
        case 'c': cs = parse_list(optarg); break;
        case kIterations: iterations = std::atoi(optarg); break;
        case kValidEvery: valid_every = std::atoi(optarg); break;
        case kThreads: threads = std::atoi(optarg); break;
        case kCv:
            so.cv = std::atoi(optarg);
            if (so.cv < 2)
                usage_error("--cv needs at least 2 folds");
            break;
        case kSsvmInit: so.init = optarg; break;
        case kSsvmThreshold:
            if (std::strcmp(optarg, "zero") != 0 && std::strcmp(optarg, "tune") != 0)
                usage_error("--ssvm-threshold is 'zero' or 'tune'");
            so.tune = std::strcmp(optarg, "tune") == 0;
            break;
        case kSsvmPlain: so.plain = true; break;
        case kSsvmOffset:
            so.offset = std::atof(optarg);
            if (!(so.offset >= 0 && so.offset <= 1))
                usage_error("--ssvm-offset is in [0, 1]");
            break;
        case kSsvmEpsilon:
            so.epsilon = std::atof(optarg);
            if (!(so.epsilon >= 0))
                usage_error("--ssvm-epsilon is >= 0");
            break;
        case 'q': quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: std::fputs("Try 'afm-train --help'.\n", stderr); return 2;
        }
    }
    if (!out)
        usage_error("--out is required");
    if (optind >= argc)
        usage_error("give at least one ROOM_DIR");
    if (iterations < 1 || valid_every < 2)
        usage_error("--iterations must be at least 1 and --valid-every at least 2");
    const char *known[] = {"ssvm", "logreg-f1", "svm-undersample", "svm-cost", "svm-focused", "zsvm"};
    bool ok = false;
    for (const char *k : known)
        ok = ok || learner == k;
    if (!ok)
        usage_error("unknown learner '" + learner + "'");
    if (!so.init.empty()) {
        const auto &names = linear_learner_names();
        if (std::find(names.begin(), names.end(), so.init) == names.end())
            usage_error("--ssvm-init needs a linear baseline (logreg-f1, svm-undersample, svm-cost, svm-focused, zsvm)");
    }
    if ((so.cv || !so.init.empty() || so.tune) && learner != "ssvm")
        usage_error("--cv, --ssvm-init and --ssvm-threshold are for the ssvm learner");
    if (so.cv && cs.size() < 2)
        usage_error("--cv needs at least two C values (--c LIST)");
    so.iterations = iterations;
    so.threads = threads;
    so.quiet = quiet;
    if (affordances.empty())
        for (int i = 0; i < afm_skeleton_builtin_count(); ++i) {
            afm_skeleton_t sk;
            afm_skeleton_builtin(i, &sk);
            affordances.push_back(sk.name);
        }

    std::vector<Room> rooms;
    for (int i = optind; i < argc; ++i) {
        if (!quiet)
            std::fprintf(stderr, "afm-train: loading %s (%d of %d)\n", argv[i], i - optind + 1, argc - optind);
        rooms.push_back(load_room(argv[i]));
    }
    afm_model_t *model = afm_model_create();
    const auto t0 = std::chrono::steady_clock::now();
    for (const std::string &name : affordances) {
        afm_skeleton_t sk;
        if (afm_skeleton_builtin_by_name(name.c_str(), &sk) != AFM_OK)
            die("unknown affordance '" + name + "' (the built-in skeletons are sitting-relaxing, sitting-working, "
                "standing-working)");
        Dataset train(sk, nullptr, nullptr), valid(sk, nullptr, nullptr);
        try {
            for (size_t i = 0; i < rooms.size(); ++i)
                ((i % valid_every) == static_cast<size_t>(valid_every - 1) ? valid : train)
                    .add(rooms[i].scene, rooms[i].labels, rooms[i].dir);
        } catch (const std::exception &e) {
            die(e.what());
        }
        if (!quiet)
            std::fprintf(stderr, "afm-train: %s with %s: %zu training rooms (%llu poses, %llu positive), %zu validation\n",
                         name.c_str(), learner.c_str(), train.size(), static_cast<unsigned long long>(train.poses()),
                         static_cast<unsigned long long>(train.positives()), valid.size());
        if (train.positives() == 0)
            die(name + ": the training rooms hold no positive pose");
        Trained t;
        try {
            if (learner == "ssvm") {
                t = train_ssvm_c(train, valid, cs.empty() ? std::vector<double>{1.0} : cs, so);
            } else {
                LinearLearnerParams lp;
                if (!cs.empty())
                    lp.c_grid = cs;
                lp.nthreads = threads;
                if (!quiet)
                    lp.progress = [](const std::string &s) { std::fprintf(stderr, "  %s\n", s.c_str()); };
                LinearLearnerReport rep;
                t.classifier = train_linear_learner(learner, train, valid, lp, &rep);
                t.c = rep.c;
            }
        } catch (const std::exception &e) {
            die(name + ": training failed: " + e.what());
        }
        LinearModel lm;
        if (!t.classifier || !t.classifier->linear(&lm))
            die(name + ": the learner gave no linear classifier");
        // The decision threshold and its F1 on the validation rooms.
        const Dataset &sel = valid.size() ? valid : train;
        const Counts counts = evaluate_linear(sel, lm, t.classifier->threshold, M_PI / 6, threads);
        const PlattModel platt = platt_fit_dataset(*t.classifier, sel, 0, threads);

        afm_model_affordance_t a;
        std::memset(&a, 0, sizeof a);
        a.skeleton = sk;
        a.layout = train.layout();
        a.theta_steps = 63;
        a.z_levels = 1;
        a.weights = lm.w.data();
        a.bias = lm.b;
        a.threshold = t.classifier->threshold;
        a.platt_a = platt.a;
        a.platt_b = platt.b;
        std::snprintf(a.learner, sizeof a.learner, "%s", learner.c_str());
        a.c = t.c;
        a.valid_f1 = valid.size() ? counts.f1() : NAN;
        std::snprintf(a.trained_on, sizeof a.trained_on, "%zu training and %zu validation rooms from %s", train.size(),
                      valid.size(), rooms.front().dir.c_str());
        std::snprintf(a.trained_at, sizeof a.trained_at, "%s", now_utc().c_str());
        if (afm_model_add(model, &a) != AFM_OK)
            die(afm_error_detail());
        std::printf("%-18s %-16s C %-8g validation P %.3f R %.3f F1 %.3f  (Platt A %.3f B %.3f)\n", name.c_str(),
                    learner.c_str(), t.c, counts.precision(), counts.recall(), counts.f1(), platt.a, platt.b);
        std::fflush(stdout);
    }
    if (afm_model_save(model, out) != AFM_OK)
        die(afm_error_detail());
    if (!quiet)
        std::fprintf(stderr, "afm-train: wrote %s in %.0f s\n", out,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    afm_model_destroy(model);
    for (Room &r : rooms) {
        afm_labels_destroy(r.labels);
        afm_scene_destroy(r.scene);
    }
    return 0;
}
