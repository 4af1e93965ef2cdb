// afm-eval: k-fold cross-validation over rooms with the thesis's protocol
// (§3.4.2: max over z; a predicted (x, y, θ) is a true positive when a
// ground-truth skeleton stands at that x, y with an orientation within ±π/6),
// for any of afm's learners, printed in the shape of Tables 3.1 and 5.2 and
// written as CSV. Two more experiments of the thesis ride on the same folds:
// the class-imbalance sweep of the baselines (Figs. 4.1–4.5, --sweep) and the
// S-SVM's training curve (Fig. 5.1, --curve), both as CSV and as PNG plots.
//
// Folds: the rooms are dealt round-robin into k folds in the order given
// (so kinds spread over the folds), or, with --group-by-parent, the groups of
// rooms sharing a parent directory (several scans of one real room stay in
// one fold). For each fold, the other rooms train; one group in every
// `valid_every` is held out of training for validation (model and threshold
// selection), and the fold's rooms test. --train-also rooms only ever train.
//
// Trains with afm_classifier_train (afm/learn.h), which takes every learner
// of the thesis, the naive Bayes baselines too.
#include "afm/afm.h"
#include "eval.h"

#include "../common/room_dirs.h"
#include "../common/validation_split.h"
#include "../common/cli.h"

#include <getopt.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using afm_eval::CurveRow;
using afm_eval::SweepPoint;

using afm_tools::usage_error;
using afm_tools::die;
using afm_tools::format;

namespace {

struct SetDeleter {
    void operator()(afm_trainset_t *s) const { afm_trainset_destroy(s); }
};
using Set = std::unique_ptr<afm_trainset_t, SetDeleter>;
struct ClassifierDeleter {
    void operator()(afm_classifier_t *c) const { afm_classifier_destroy(c); }
};
using Classifier = std::unique_ptr<afm_classifier_t, ClassifierDeleter>;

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
    "      --fold F             run only fold F (0-based; repeatable; default all)\n"
    "  -a, --affordance NAME    evaluate this affordance (repeatable; default all three)\n"
    "  -l, --learner LIST       comma-separated learners (default ssvm,logreg-f1;\n"
    "                           with --sweep svm-undersample,svm-focused,zsvm,\n"
    "                           svm-cost,logreg-f1); known: ssvm, logreg-f1,\n"
    "                           svm-undersample, svm-cost, svm-focused, zsvm,\n"
    "                           nb-gauss, nb-kde\n"
    "  -c, --c LIST             C values, comma-separated: the ssvm tries each and\n"
    "                           keeps the best on the validation rooms (default 1);\n"
    "                           the liblinear learners search this grid instead\n"
    "                           of 2^-5, 2^-3 .. 2^15\n"
    "  -f, --features MAP       raw (default): the thesis's features; squares: each\n"
    "                           distance and normal component also squared; choose:\n"
    "                           per fold, train on both and keep the one with the\n"
    "                           better validation F1 (not with --sweep)\n"
    "      --iterations N       ssvm cutting-plane iterations (default 40)\n"
    "      --ssvm-init NAME     ssvm: warm start, regularised towards the model of\n"
    "                           learner NAME (logreg-f1) trained on the same rooms\n"
    "                           with its default C grid, its threshold folded into\n"
    "                           the bias\n"
    "      --ssvm-threshold T   ssvm: 'zero' (default, the S-SVM's own rule) or\n"
    "                           'tune' (the F1-best threshold on the validation rooms)\n"
    "      --ssvm-plain         ssvm: no line search even with --ssvm-init (the line\n"
    "                           search runs only from a warm start: from w = 0 it\n"
    "                           stalls, docs/results.md)\n"
    "      --valid-every K      hold out every K-th training room (group) for\n"
    "                           validation (default 4)\n"
    "      --valid-stratified   count every K-th separately among the groups with\n"
    "                           positives of the affordance and those without, and\n"
    "                           validate on one with positives whenever two or more\n"
    "                           training groups have some (few real rooms)\n"
    "      --group-by-parent    rooms in one parent directory are one group and share\n"
    "                           a fold (the scans of one real room): K folds of groups\n"
    "      --train-also DIR     a room that trains in every fold and never validates or\n"
    "                           tests (repeatable; e.g. synthetic rooms beside real ones)\n"
    "      --csv FILE           the per-fold results as CSV (with --sweep: the\n"
    "                           sweep's rows)\n"
    "      --sweep K            the class-imbalance sweep (thesis Figs. 4.1-4.5)\n"
    "                           instead of the table: each learner trains at 2^0,\n"
    "                           2^1 .. 2^K negatives per positive and at the\n"
    "                           training rooms' own ratio, and is tested on the\n"
    "                           fold's rooms (ssvm is not swept)\n"
    "      --sweep-cap N        most negative rows a swept learner holds; beyond,\n"
    "                           rows are weighted (liblinear learners) or capped\n"
    "                           (naive Bayes) (default 50000)\n"
    "      --curve              record the S-SVM's training curve (thesis Fig. 5.1):\n"
    "                           per cutting-plane iteration the objective, slack,\n"
    "                           and F1 on the training, validation and test rooms\n"
    "      --curve-csv FILE     write the curve's rows as CSV (implies --curve)\n"
    "      --plots DIR          draw PNG plots into DIR: sweep-AFFORDANCE.png,\n"
    "                           curve-AFFORDANCE.png (the first fold run), and\n"
    "                           write sweep.csv / curve.csv there unless --csv /\n"
    "                           --curve-csv name other files\n"
    "      --threads N          threads for scoring rooms (default 0 = all cores)\n"
    "  -q, --quiet              no progress on stderr\n"
    "  -h, --help               show this help\n"
    "\n"
    "exit status: 0 on success, 1 when evaluation fails, 2 on bad usage.\n";

std::vector<std::string> split(const std::string &s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty())
            out.push_back(item);
    return out;
}

std::vector<double> parse_cs(const char *s) {
    std::vector<double> out;
    for (const std::string &item : split(s)) {
        char *end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (end == item.c_str() || *end || !(v > 0) || !std::isfinite(v))
            usage_error("--c needs positive numbers, got '" + item + "'");
        out.push_back(v);
    }
    if (out.empty())
        usage_error("--c needs at least one value");
    return out;
}

int parse_int(const char *s, const char *opt) {
    char *end = nullptr;
    const long v = std::strtol(s, &end, 10);
    if (end == s || *end || v < -1000000000L || v > 1000000000L)
        usage_error(std::string(opt) + " needs an integer, got '" + s + "'");
    return static_cast<int>(v);
}

struct Room {
    std::string dir;
    afm_scene_t *scene = nullptr;
    afm_labels_t *labels = nullptr;
    int group = 0;           // rooms of one group share a fold
    bool train_only = false; // --train-also: never validates or tests
};

using afm_tools::assign_groups;
using afm_tools::parent_of;
using afm_tools::groups_with_positives;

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
    std::vector<double> cs;    // -c
    std::string ssvm_init;     // --ssvm-init
    bool ssvm_tune = false;    // --ssvm-threshold tune
    bool ssvm_plain = false;   // --ssvm-plain
    bool curve = false;
    size_t sweep_cap = 50000;
    int squares = 0; // --features: 0 raw, 1 squares, -1 choose
};

// The learner's name in tables and CSV: with its feature map unless raw.
std::string label(const std::string &learner, const Options &o) {
    return learner + (o.squares > 0 ? "+squares" : o.squares < 0 ? "+choose" : "");
}

// The classifier's counts on a set's rooms at its threshold.
afm_eval_t test(const afm_classifier_t *c, const afm_trainset_t *d, int threads) {
    afm_eval_t out;
    if (afm_classifier_evaluate(c, d, threads, &out) != AFM_OK)
        die(afm_error_detail());
    return out;
}

void say(const Options &o, const std::string &msg) {
    if (!o.quiet)
        std::fprintf(stderr, "afm-eval: %s\n", msg.c_str());
}

// What one training gave: the classifier and, for the S-SVM with --curve,
// every iteration of the C that was kept.
struct Trained {
    Classifier classifier;
    afm_train_report_t report{};
    double c = 0;
    std::vector<CurveRow> curve;
    std::string note; // one line for the progress output
};

// The parameters of learner (kept by the caller) on the feature map of
// --features.
afm_train_params_t params_of(const char *learner, const Options &o) {
    afm_train_params_t p;
    afm_train_params_default(&p);
    p.learner = learner;
    p.nthreads = o.threads;
    p.squares = o.squares;
    if (!o.cs.empty() && std::strncmp(learner, "nb-", 3) != 0) {
        p.c = o.cs.data();
        p.n_c = o.cs.size();
    }
    return p;
}

// Trains with p; throws std::runtime_error with the library's detail (the
// callers name the affordance and learner).
Classifier train_or_throw(const afm_trainset_t *tr, const afm_trainset_t *va, const afm_train_params_t &p,
                          afm_train_report_t *rep) {
    afm_classifier_t *c = nullptr;
    if (afm_classifier_train(tr, va, &p, &c, rep) != AFM_OK)
        throw std::runtime_error(afm_error_detail());
    return Classifier(c);
}

// A baseline, at `imbalance` negatives per positive when > 0 (the sweep).
Classifier train_baseline(const std::string &learner, const afm_trainset_t *tr, const afm_trainset_t *va,
                          const Options &o, double imbalance, afm_train_report_t *rep) {
    afm_train_params_t p = params_of(learner.c_str(), o);
    if (imbalance > 0) {
        p.imbalance = imbalance;
        p.max_negatives = o.sweep_cap;
    }
    return train_or_throw(tr, va, p, rep);
}

// The S-SVM's iterations as they come: the progress line, and the rows of
// every C and feature map trained (a C's run starts at iteration 0).
struct Curve {
    const Options *o;
    std::vector<std::pair<int, CurveRow>> rows; // (feature map, row)
};

void on_iteration(const afm_train_iteration_t *it, void *user) {
    Curve &cv = *static_cast<Curve *>(user);
    const Options &o = *cv.o;
    CurveRow row;
    row.c = it->c;
    row.iteration = it->iteration;
    row.objective = it->objective;
    row.slack = it->slack;
    row.risk = it->risk;
    row.dual = it->dual;
    row.gap = it->gap;
    row.lambda = it->lambda;
    row.violation = it->violation;
    row.loss = it->loss;
    row.norm = it->norm;
    row.train_f1 = it->train.f1;
    row.valid_f1 = it->valid.f1;
    row.test_f1 = it->monitor.f1;
    row.seconds = it->seconds;
    row.kept = it->kept;
    cv.rows.emplace_back(it->squares, row);
    if (!o.quiet)
        std::fprintf(stderr,
                     "  C %-6g it %3d  objective %.5g  gap %.3g  slack %.4f  |w-w0| %.4g  lambda %.4f  "
                     "F1 train %.3f  valid %.3f%s  %6.1f s\n",
                     it->c, it->iteration, it->objective, it->gap, it->slack, it->norm, it->lambda, it->train.f1,
                     it->valid.f1, o.curve ? format("  test %.3f", it->monitor.f1).c_str() : "", it->seconds);
}

// The S-SVM: each C, the iteration with the best validation F1 (§5.3);
// with --ssvm-threshold tune, the threshold then tuned on the validation
// rooms.
Trained train_ssvm(const afm_trainset_t *tr, const afm_trainset_t *va, const afm_trainset_t *te, int fold,
                   const Options &o) {
    Trained out;
    afm_train_params_t p = params_of("ssvm", o);
    p.iterations = o.iterations;
    p.ssvm_plain = o.ssvm_plain;
    p.ssvm_init = o.ssvm_init.empty() ? nullptr : o.ssvm_init.c_str();
    const bool tune = o.ssvm_tune && afm_trainset_rooms(va) > 0;
    p.ssvm_tune_threshold = tune;
    Curve cv{&o, {}};
    p.iteration = on_iteration;
    p.user = &cv;
    p.monitor = o.curve ? te : nullptr;
    afm_train_report_t &rep = out.report;
    out.classifier = train_or_throw(tr, va, p, &rep);
    out.c = rep.c;
    if (!o.ssvm_init.empty())
        out.note = format("warm start from %s; ", o.ssvm_init.c_str());
    // Each C's run of the feature map kept: the iteration it kept.
    const bool valid = afm_trainset_rooms(va) > 0;
    bool curve_taken = false;
    for (size_t b = 0; b < cv.rows.size();) {
        size_t e = b + 1;
        while (e < cv.rows.size() && cv.rows[e].second.iteration != 0)
            ++e;
        if (cv.rows[b].first == rep.squares) {
            const CurveRow &k = cv.rows[b + static_cast<size_t>(cv.rows[e - 1].second.kept)].second;
            out.note += format("C %g: iteration %d of %zu, validation F1 %.3f, slack %.4f; ", k.c, k.iteration, e - b,
                               valid ? k.valid_f1 : k.train_f1, k.slack);
            if (o.curve && !curve_taken && cv.rows[b].second.c == rep.c) {
                curve_taken = true;
                for (size_t i = b; i < e; ++i) {
                    CurveRow row = cv.rows[i].second;
                    row.fold = fold;
                    row.selected = row.iteration == rep.ssvm_iteration;
                    out.curve.push_back(row);
                }
            }
        }
        b = e;
    }
    if (tune) {
        // The test rooms' F1 at the S-SVM's own threshold, for the note.
        const float t = afm_classifier_threshold(out.classifier.get());
        afm_classifier_set_threshold(out.classifier.get(), 0.0f);
        const afm_eval_t at0 = test(out.classifier.get(), te, o.threads);
        afm_classifier_set_threshold(out.classifier.get(), t);
        const afm_eval_t v = test(out.classifier.get(), va, o.threads);
        out.note += format("threshold %.4g (validation F1 %.3f; test F1 at 0: %.3f); ", t, v.f1, at0.f1);
    }
    return out;
}

// The learner on the feature map of --features; with choose, on both,
// keeping the one with the better validation F1 (raw on a tie).
Trained train(const std::string &learner, const afm_trainset_t *tr, const afm_trainset_t *va,
              const afm_trainset_t *te, int fold, const Options &o) {
    Trained out;
    if (learner == "ssvm") {
        out = train_ssvm(tr, va, te, fold, o);
    } else {
        out.classifier = train_baseline(learner, tr, va, o, 0, &out.report);
        out.c = out.report.c;
    }
    const afm_train_report_t &rep = out.report;
    if (o.squares < 0)
        out.note = format("raw validation F1 %.3f; squares validation F1 %.3f; kept %s; ", rep.f1_raw, rep.f1_squares,
                          rep.squares ? "squares" : "raw") +
                   out.note;
    return out;
}

std::string file_safe(std::string s) {
    for (char &ch : s)
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_'))
            ch = '_';
    return s;
}

FILE *open_csv(const std::string &path, const char *header) {
    FILE *f = std::fopen(path.c_str(), "w");
    if (!f)
        die("cannot write " + path);
    std::fprintf(f, "%s\n", header);
    return f;
}

// One fold's training, validation and test sets.
struct Split {
    Set tr, va, te;
    explicit Split(const afm_skeleton_t &sk)
        : tr(afm_trainset_create(&sk, nullptr)), va(afm_trainset_create(&sk, nullptr)),
          te(afm_trainset_create(&sk, nullptr)) {
        if (!tr || !va || !te)
            die(afm_error_detail());
    }
};

// The fold's training groups, every valid_every-th validating
// (validation_split.h); the fold's own group tests.
void fill_split(Split &s, const std::vector<Room> &rooms, int folds, int f, int valid_every, bool stratified,
                const std::string &name) {
    std::map<int, bool> has; // group -> holds positives (stratified only)
    if (stratified)
        has = groups_with_positives(rooms, name);
    std::set<int> training; // the fold's training groups, ascending
    for (const Room &r : rooms)
        if (!r.train_only && r.group % folds != f)
            training.insert(r.group);
    const std::set<int> validates = afm_tools::validating_groups(training, has, valid_every, stratified);
    for (const Room &r : rooms) {
        afm_trainset_t *to = r.train_only              ? s.tr.get()
                             : r.group % folds == f     ? s.te.get()
                             : validates.count(r.group) ? s.va.get()
                                                        : s.tr.get();
        if (afm_trainset_add(to, r.scene, r.labels, r.dir.c_str()) != AFM_OK)
            die(afm_error_detail());
    }
}

// "trains on N rooms (P positives), validates on A, B (P), tests on C (P)".
std::string describe(const Split &s) {
    const auto names = [](const Set &d) {
        std::string out;
        for (size_t i = 0; i < afm_trainset_rooms(d.get()); ++i)
            out += (i ? ", " : "") + std::string(afm_trainset_room_name(d.get(), i));
        return out.empty() ? std::string("none") : out;
    };
    const auto pos = [](const Set &d) { return static_cast<unsigned long long>(afm_trainset_positives(d.get())); };
    return format("trains on %zu rooms (%llu positives), validates on %s (%llu), tests on %s (%llu)",
                  afm_trainset_rooms(s.tr.get()), pos(s.tr), names(s.va).c_str(), pos(s.va), names(s.te).c_str(),
                  pos(s.te));
}

double secs_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

unsigned long long ull(uint64_t v) { return static_cast<unsigned long long>(v); }

// The command line: what to run, on which rooms, and where to write it.
struct Args {
    int folds = 4, valid_every = 4, sweep = -1;
    bool valid_stratified = false;
    std::vector<int> only_folds;
    std::vector<std::string> affordances, learners;
    std::string csv_path, curve_csv_path, plots_dir;
    bool learners_given = false, group_by_parent = false;
    std::vector<std::string> rooms, train_also;
    Options o;
};

// The options as given (--help prints the usage and exits 0; an unknown
// option exits 2).
Args parse_options(int argc, char **argv) {
    Args a;
    Options &o = a.o;
    enum {
        kIterations = 256,
        kValidEvery,
        kValidStratified,
        kCsv,
        kThreads,
        kFold,
        kSweep,
        kSweepCap,
        kCurve,
        kCurveCsv,
        kPlots,
        kSsvmInit,
        kSsvmThreshold,
        kSsvmPlain,
        kGroupByParent,
        kTrainAlso
    };
    static const option opts[] = {{"folds", required_argument, nullptr, 'k'},
                                  {"fold", required_argument, nullptr, kFold},
                                  {"affordance", required_argument, nullptr, 'a'},
                                  {"learner", required_argument, nullptr, 'l'},
                                  {"c", required_argument, nullptr, 'c'},
                                  {"features", required_argument, nullptr, 'f'},
                                  {"iterations", required_argument, nullptr, kIterations},
                                  {"ssvm-init", required_argument, nullptr, kSsvmInit},
                                  {"ssvm-threshold", required_argument, nullptr, kSsvmThreshold},
                                  {"ssvm-plain", no_argument, nullptr, kSsvmPlain},
                                  {"valid-every", required_argument, nullptr, kValidEvery},
                                  {"valid-stratified", no_argument, nullptr, kValidStratified},
                                  {"csv", required_argument, nullptr, kCsv},
                                  {"sweep", required_argument, nullptr, kSweep},
                                  {"sweep-cap", required_argument, nullptr, kSweepCap},
                                  {"curve", no_argument, nullptr, kCurve},
                                  {"curve-csv", required_argument, nullptr, kCurveCsv},
                                  {"plots", required_argument, nullptr, kPlots},
                                  {"threads", required_argument, nullptr, kThreads},
                                  {"group-by-parent", no_argument, nullptr, kGroupByParent},
                                  {"train-also", required_argument, nullptr, kTrainAlso},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int ch;
    while ((ch = getopt_long(argc, argv, "k:a:l:c:f:qh", opts, nullptr)) != -1) {
        switch (ch) {
        case 'k': a.folds = parse_int(optarg, "--folds"); break;
        case kFold: a.only_folds.push_back(parse_int(optarg, "--fold")); break;
        case 'a': a.affordances.push_back(optarg); break;
        case 'l':
            a.learners = split(optarg);
            a.learners_given = true;
            break;
        case 'c': o.cs = parse_cs(optarg); break;
        case 'f':
            if (std::string(optarg) == "raw")
                o.squares = 0;
            else if (std::string(optarg) == "squares")
                o.squares = 1;
            else if (std::string(optarg) == "choose")
                o.squares = -1;
            else
                usage_error(std::string("--features is raw, squares or choose, got '") + optarg + "'");
            break;
        case kIterations: o.iterations = parse_int(optarg, "--iterations"); break;
        case kSsvmInit: o.ssvm_init = optarg; break;
        case kSsvmThreshold:
            if (std::string(optarg) != "zero" && std::string(optarg) != "tune")
                usage_error("--ssvm-threshold is 'zero' or 'tune'");
            o.ssvm_tune = std::string(optarg) == "tune";
            break;
        case kSsvmPlain: o.ssvm_plain = true; break;
        case kValidEvery: a.valid_every = parse_int(optarg, "--valid-every"); break;
        case kValidStratified: a.valid_stratified = true; break;
        case kCsv: a.csv_path = optarg; break;
        case kSweep: a.sweep = parse_int(optarg, "--sweep"); break;
        case kSweepCap: o.sweep_cap = static_cast<size_t>(std::max(1, parse_int(optarg, "--sweep-cap"))); break;
        case kCurve: o.curve = true; break;
        case kCurveCsv:
            a.curve_csv_path = optarg;
            o.curve = true;
            break;
        case kPlots: a.plots_dir = optarg; break;
        case kThreads: o.threads = parse_int(optarg, "--threads"); break;
        case kGroupByParent: a.group_by_parent = true; break;
        case kTrainAlso: a.train_also.push_back(optarg); break;
        case 'q': o.quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); std::exit(0);
        default: std::fputs("Try 'afm-eval --help'.\n", stderr); std::exit(2);
        }
    }
    a.rooms.assign(argv + optind, argv + argc);
    return a;
}

// Checks the options against each other (a usage error exits 2), fills in
// the defaults that depend on others (folds, learners, affordances, the
// CSV files of --plots) and creates the --plots directory.
void settle_options(Args &a) {
    Options &o = a.o;
    const int n_rooms = static_cast<int>(a.rooms.size());
    std::set<std::string> parents;
    for (const std::string &dir : a.rooms)
        parents.insert(parent_of(dir));
    const int n_groups = a.group_by_parent ? static_cast<int>(parents.size()) : n_rooms;
    if (a.folds < 2 || a.folds > n_groups)
        usage_error(a.group_by_parent ? "need at least 2 folds and one parent directory of rooms per fold"
                                      : "need at least 2 folds and one room per fold");
    if (a.valid_every < 2 || o.iterations < 1)
        usage_error("--valid-every must be at least 2 and --iterations at least 1");
    if (a.sweep > 30 || (a.sweep < 0 && a.sweep != -1))
        usage_error("--sweep K needs 0 <= K <= 30");
    for (int f : a.only_folds)
        if (f < 0 || f >= a.folds)
            usage_error("--fold F needs 0 <= F < folds");
    if (a.only_folds.empty())
        for (int f = 0; f < a.folds; ++f)
            a.only_folds.push_back(f);
    std::sort(a.only_folds.begin(), a.only_folds.end());
    a.only_folds.erase(std::unique(a.only_folds.begin(), a.only_folds.end()), a.only_folds.end());
    if (!a.learners_given)
        a.learners = a.sweep >= 0
                         ? std::vector<std::string>{"svm-undersample", "svm-focused", "zsvm", "svm-cost", "logreg-f1"}
                         : std::vector<std::string>{"ssvm", "logreg-f1"};
    const std::vector<std::string> known = {"ssvm",        "logreg-f1", "svm-undersample", "svm-cost",
                                            "svm-focused", "zsvm",      "nb-gauss",        "nb-kde"};
    for (const std::string &l : a.learners)
        if (std::find(known.begin(), known.end(), l) == known.end())
            usage_error("unknown learner '" + l + "'");
    if (!o.ssvm_init.empty() && (o.ssvm_init == "ssvm" || std::find(known.begin(), known.end(), o.ssvm_init) == known.end() ||
                                 o.ssvm_init.rfind("nb-", 0) == 0))
        usage_error("--ssvm-init needs a linear baseline (logreg-f1, svm-undersample, svm-cost, svm-focused, zsvm)");
    if (a.sweep >= 0) {
        a.learners.erase(std::remove(a.learners.begin(), a.learners.end(), "ssvm"), a.learners.end());
        if (a.learners.empty())
            usage_error("--sweep needs a learner other than ssvm");
        if (o.curve)
            usage_error("--sweep and --curve do not go together (the sweep trains no S-SVM)");
        if (o.squares < 0)
            usage_error("--sweep takes --features raw or squares, not choose");
    }
    if (o.curve && std::find(a.learners.begin(), a.learners.end(), "ssvm") == a.learners.end())
        usage_error("--curve needs the ssvm learner");
    if (!a.plots_dir.empty()) {
        if (mkdir(a.plots_dir.c_str(), 0777) != 0 && errno != EEXIST)
            die("cannot create " + a.plots_dir);
        if (a.sweep >= 0 && a.csv_path.empty())
            a.csv_path = a.plots_dir + "/sweep.csv";
        if (o.curve && a.curve_csv_path.empty())
            a.curve_csv_path = a.plots_dir + "/curve.csv";
    }
    if (a.affordances.empty())
        for (int i = 0; i < afm_skeleton_builtin_count(); ++i) {
            afm_skeleton_t sk;
            afm_skeleton_builtin(i, &sk);
            a.affordances.push_back(sk.name);
        }
    for (const std::string &name : a.affordances) {
        afm_skeleton_t sk;
        if (afm_skeleton_builtin_by_name(name.c_str(), &sk) != AFM_OK)
            usage_error("unknown affordance '" + name + "'");
    }
}

// The rooms of the command line, then the --train-also ones, in groups.
std::vector<Room> load_rooms(const Args &a) {
    std::vector<Room> rooms;
    const int n_rooms = static_cast<int>(a.rooms.size());
    for (int i = 0; i < n_rooms; ++i) {
        const std::string &dir = a.rooms[static_cast<size_t>(i)];
        say(a.o, format("loading %s (%d of %d)", dir.c_str(), i + 1, n_rooms));
        rooms.push_back(load_room(dir));
    }
    for (const std::string &dir : a.train_also) {
        say(a.o, format("loading %s (trains in every fold)", dir.c_str()));
        rooms.push_back(load_room(dir));
        rooms.back().train_only = true;
    }
    assign_groups(rooms, a.group_by_parent);
    return rooms;
}

// The CSV files of --csv and --curve-csv (null when not asked for).
struct Outputs {
    FILE *csv = nullptr, *curve_csv = nullptr;
};

Outputs open_outputs(const Args &a) {
    Outputs out;
    if (!a.csv_path.empty())
        out.csv = open_csv(a.csv_path, a.sweep >= 0 ? "affordance,learner,fold,log2_ratio,full,negatives_per_positive,rows,"
                                                      "negative_weight,c,predicted,tp,truth,found,precision,recall,f1,"
                                                      "accuracy,seconds"
                                                    : "affordance,learner,fold,test_rooms,predicted,tp,truth,found,precision,"
                                                      "recall,f1,accuracy,seconds");
    if (!a.curve_csv_path.empty())
        out.curve_csv = open_csv(a.curve_csv_path, "affordance,fold,c,iteration,objective,slack,violation,loss,norm,"
                                                   "train_f1,valid_f1,test_f1,seconds,selected,risk,dual,gap,lambda");
    return out;
}

// " (folds 0 2 only)" when --fold left some out, else "".
std::string fold_note(const Args &a) {
    std::string note;
    if (static_cast<int>(a.only_folds.size()) < a.folds) {
        note = " (folds";
        for (int f : a.only_folds)
            note += format(" %d", f);
        note += " only)";
    }
    return note;
}

// The sweep's points of one affordance, (learner, r) → pooled over the
// folds; r = sweep + 1 is the full ratio.
using SweepPool = std::map<std::pair<std::string, int>, SweepPoint>;

// One fold of the sweep for affordance name: every learner at every ratio,
// tested on the fold's rooms, into pooled and the CSV.
void sweep_fold(const Args &a, const std::vector<Room> &rooms, const std::string &name, const afm_skeleton_t &sk,
                int f, FILE *csv, SweepPool &pooled) {
    const Options &o = a.o;
    Split sp(sk);
    fill_split(sp, rooms, a.folds, f, a.valid_every, a.valid_stratified, name);
    const uint64_t positives = afm_trainset_positives(sp.tr.get());
    if (positives == 0) {
        say(o, format("%s fold %d: no positive training pose; skipped", name.c_str(), f));
        return;
    }
    const double full = static_cast<double>(afm_trainset_poses(sp.tr.get()) - positives) /
                        static_cast<double>(positives);
    for (const std::string &learner : a.learners)
        for (int r = 0; r <= a.sweep + 1; ++r) {
            const bool is_full = r == a.sweep + 1;
            const double ratio = is_full ? full : std::ldexp(1.0, r);
            if (!is_full && ratio >= full)
                continue; // the full point covers it
            const auto t0 = std::chrono::steady_clock::now();
            afm_train_report_t rep;
            Classifier c;
            try {
                c = train_baseline(learner, sp.tr.get(), sp.va.get(), o, ratio, &rep);
            } catch (const std::exception &e) {
                die(name + " " + learner + ": " + e.what());
            }
            const afm_eval_t k = test(c.get(), sp.te.get(), o.threads);
            const double secs = secs_since(t0);
            say(o, format("%s %s fold %d %s (%.0f negatives per positive, %zu rows, weight %.3g): P "
                          "%.3f R %.3f F1 %.3f (%.0f s)",
                          name.c_str(), label(learner, o).c_str(), f, is_full ? "full" : format("2^%d", r).c_str(),
                          ratio, static_cast<size_t>(rep.rows), rep.negative_weight, k.precision, k.recall, k.f1,
                          secs));
            SweepPoint &pt = pooled[{learner, r}];
            pt.learner = label(learner, o);
            pt.full = is_full;
            pt.log2_ratio += std::log2(ratio);
            pt.folds += 1;
            afm_eval_add(&pt.counts, &k);
            if (csv) {
                std::fprintf(csv, "%s,%s,%d,%.4f,%d,%.3f,%zu,%.4f,%g,%llu,%llu,%llu,%llu,%.4f,%.4f,%.4f,%.6f,%.1f\n",
                             name.c_str(), label(learner, o).c_str(), f, std::log2(ratio), is_full ? 1 : 0, ratio,
                             static_cast<size_t>(rep.rows), rep.negative_weight, rep.c, ull(k.predicted),
                             ull(k.true_positives), ull(k.truth), ull(k.found), k.precision, k.recall, k.f1,
                             k.accuracy, secs);
                std::fflush(csv);
            }
        }
}

// The sweep's pooled points of affordance name: a table row and a CSV row
// each, in learner and ratio order; returns them with log2_ratio averaged.
std::vector<SweepPoint> print_sweep(const Args &a, const std::string &name, const SweepPool &pooled, FILE *csv) {
    std::vector<SweepPoint> points;
    for (const std::string &learner : a.learners)
        for (int r = 0; r <= a.sweep + 1; ++r) {
            auto it = pooled.find({learner, r});
            if (it == pooled.end())
                continue;
            SweepPoint p = it->second;
            p.log2_ratio /= p.folds;
            const afm_eval_t &k = p.counts;
            std::printf("%-18s %-16s %10.2f %6d %9.3f %9.3f %9.3f%s\n", name.c_str(), label(learner, a.o).c_str(),
                        p.log2_ratio, p.folds, k.precision, k.recall, k.f1, p.full ? "  (full)" : "");
            if (csv)
                std::fprintf(csv, "%s,%s,all,%.4f,%d,%.3f,,,,%llu,%llu,%llu,%llu,%.4f,%.4f,%.4f,%.6f,\n",
                             name.c_str(), label(learner, a.o).c_str(), p.log2_ratio, p.full ? 1 : 0,
                             std::exp2(p.log2_ratio), ull(k.predicted), ull(k.true_positives), ull(k.truth),
                             ull(k.found), k.precision, k.recall, k.f1, k.accuracy);
            points.push_back(p);
        }
    std::fflush(stdout);
    return points;
}

// A plot of --plots DIR: drawn into png, or exit 1.
template <typename Draw> void write_plot(const Options &o, const std::string &png, Draw draw) {
    try {
        draw(png);
    } catch (const std::exception &e) {
        die(e.what());
    }
    say(o, "wrote " + png);
}

// --sweep: the class-imbalance sweep (thesis Figs. 4.1-4.5).
void run_sweep(const Args &a, const std::vector<Room> &rooms, FILE *csv) {
    std::printf("Imbalance sweep, %d-fold split over %d rooms%s: F1 on the test rooms (thesis protocol, ±30°)\n",
                a.folds, static_cast<int>(a.rooms.size()), fold_note(a).c_str());
    std::printf("%-18s %-16s %10s %6s %9s %9s %9s\n", "affordance", "learner", "log2(n/p)", "folds", "precision",
                "recall", "F1");
    for (const std::string &name : a.affordances) {
        afm_skeleton_t sk;
        afm_skeleton_builtin_by_name(name.c_str(), &sk);
        SweepPool pooled;
        for (int f : a.only_folds)
            sweep_fold(a, rooms, name, sk, f, csv, pooled);
        const std::vector<SweepPoint> points = print_sweep(a, name, pooled, csv);
        if (!a.plots_dir.empty() && !points.empty())
            write_plot(a.o, a.plots_dir + "/sweep-" + file_safe(name) + ".png",
                       [&](const std::string &png) { afm_eval::plot_sweep(name, points, png); });
    }
}

// One learner on one affordance over the folds: the counts pooled, each
// fold's F1, and the S-SVM's curve of the first fold that has one.
struct TableResult {
    afm_eval_t pooled{};
    std::vector<double> per_fold;
    std::vector<CurveRow> first_curve;
};

// One fold of the table: learner trains on the fold's training rooms and is
// tested on its rooms, into res and the CSV files.
void table_fold(const Args &a, const std::vector<Room> &rooms, const std::string &name, const afm_skeleton_t &sk,
                const std::string &learner, int f, const Outputs &out, TableResult &res) {
    const Options &o = a.o;
    const auto t0 = std::chrono::steady_clock::now();
    Split sp(sk);
    fill_split(sp, rooms, a.folds, f, a.valid_every, a.valid_stratified, name);
    say(o, format("%s %s fold %d: %s", name.c_str(), learner.c_str(), f, describe(sp).c_str()));
    if (afm_trainset_positives(sp.tr.get()) == 0) {
        say(o, format("%s fold %d: no positive training pose; skipped", name.c_str(), f));
        return;
    }
    Trained t;
    try {
        t = train(learner, sp.tr.get(), sp.va.get(), sp.te.get(), f, o);
    } catch (const std::exception &e) {
        die(name + " " + learner + ": " + e.what());
    }
    const afm_eval_t r = test(t.classifier.get(), sp.te.get(), o.threads);
    const double secs = secs_since(t0);
    afm_eval_add(&res.pooled, &r);
    res.per_fold.push_back(r.f1);
    say(o, format("%s %s fold %d: %sP %.3f R %.3f F1 %.3f (%.0f s)", name.c_str(), label(learner, o).c_str(), f,
                  t.note.c_str(), r.precision, r.recall, r.f1, secs));
    if (out.csv) {
        std::fprintf(out.csv, "%s,%s,%d,%zu,%llu,%llu,%llu,%llu,%.4f,%.4f,%.4f,%.6f,%.1f\n", name.c_str(),
                     label(learner, o).c_str(), f, afm_trainset_rooms(sp.te.get()), ull(r.predicted),
                     ull(r.true_positives), ull(r.truth), ull(r.found), r.precision, r.recall, r.f1, r.accuracy, secs);
        std::fflush(out.csv);
    }
    if (out.curve_csv) {
        for (const CurveRow &c : t.curve)
            std::fprintf(out.curve_csv,
                         "%s,%d,%g,%d,%.8g,%.8g,%.8g,%.8g,%.8g,%.4f,%.4f,%.4f,%.2f,%d,%.8g,%.8g,%.8g,"
                         "%.6f\n",
                         name.c_str(), c.fold, c.c, c.iteration, c.objective, c.slack, c.violation, c.loss, c.norm,
                         c.train_f1, c.valid_f1, c.test_f1, c.seconds, c.selected ? 1 : 0, c.risk, c.dual, c.gap,
                         c.lambda);
        std::fflush(out.curve_csv);
    }
    if (res.first_curve.empty())
        res.first_curve = t.curve;
}

// The table's row of one learner on one affordance: pooled counts and the
// mean and spread of the per-fold F1.
void print_table_row(const Options &o, const std::string &name, const std::string &learner, const TableResult &res) {
    double mean = 0, sd = 0;
    for (double v : res.per_fold)
        mean += v / res.per_fold.size();
    for (double v : res.per_fold)
        sd += (v - mean) * (v - mean) / res.per_fold.size();
    const afm_eval_t &pooled = res.pooled;
    std::printf("%-18s %-16s %9.3f %9.3f %9.3f %9.4f %8.3f ± %.3f\n", name.c_str(), label(learner, o).c_str(),
                pooled.precision, pooled.recall, pooled.f1, pooled.accuracy, mean, std::sqrt(sd));
    std::fflush(stdout);
}

// The k-fold table (Tables 3.1 and 5.2), and with --curve the S-SVM's
// training curve (Fig. 5.1).
void run_table(const Args &a, const std::vector<Room> &rooms, const Outputs &out) {
    std::printf("%d-fold cross-validation over %d rooms%s (thesis protocol, ±30°)\n", a.folds,
                static_cast<int>(a.rooms.size()), fold_note(a).c_str());
    std::printf("%-18s %-16s %9s %9s %9s %9s %14s\n", "affordance", "learner", "precision", "recall", "F1",
                "accuracy", "F1 per fold");
    for (const std::string &name : a.affordances) {
        afm_skeleton_t sk;
        afm_skeleton_builtin_by_name(name.c_str(), &sk);
        for (const std::string &learner : a.learners) {
            TableResult res;
            for (int f : a.only_folds)
                table_fold(a, rooms, name, sk, learner, f, out, res);
            print_table_row(a.o, name, learner, res);
            if (!a.plots_dir.empty() && !res.first_curve.empty())
                write_plot(a.o, a.plots_dir + "/curve-" + file_safe(name) + ".png",
                           [&](const std::string &png) { afm_eval::plot_curve(name, res.first_curve, png); });
        }
    }
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-eval";
    Args a = parse_options(argc, argv);
    settle_options(a);
    const auto t_start = std::chrono::steady_clock::now();
    std::vector<Room> rooms = load_rooms(a);
    const Outputs out = open_outputs(a);
    if (a.sweep >= 0)
        run_sweep(a, rooms, out.csv);
    else
        run_table(a, rooms, out);
    if (out.csv)
        std::fclose(out.csv);
    if (out.curve_csv)
        std::fclose(out.curve_csv);
    say(a.o, format("done in %.0f s", secs_since(t_start)));
    for (Room &r : rooms) {
        afm_labels_destroy(r.labels);
        afm_scene_destroy(r.scene);
    }
    return 0;
}
