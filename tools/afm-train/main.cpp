// afm-train: train the affordance classifiers of the thesis on labelled rooms
// and write a model file (docs/formats.md). The default learner is the
// structural SVM optimised for F1 (ch. 5); the linear baselines of ch. 3–4 and
// the plug-in logistic regression are available by name. Every iteration and
// every C is reported, and the model keeps the one that scores best on the
// validation rooms (§5.3).
//
// With --svmlight it trains the same S-SVM on any feature matrix instead
// (svmlight_mode.h). A command line over the library's learning API
// (afm/learn.h).
#include "afm/afm.h"
#include "svmlight_mode.h"
#include "../common/cli.h"
#include "../common/validation_split.h"

#include <getopt.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using afm_tools::usage_error;
using afm_tools::die;
using afm_tools::number;

namespace {

const char kUsage[] =
    "usage: afm-train [options] --out MODEL ROOM_DIR...\n"
    "       afm-train --svmlight FILE [-c C] [-e EPS] [--b B] [--valid FILE] --out MODEL\n"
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
    "  -f, --features MAP       raw (default): the thesis's features; squares: each\n"
    "                           distance and normal component also squared (6045\n"
    "                           features); choose: train both, keep the one with the\n"
    "                           better validation F1 (per affordance)\n"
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
    "      --group-by-parent    the rooms in one parent directory (the scans of one\n"
    "                           real room) validate or train together; K counts groups\n"
    "      --valid-stratified   count every K-th separately among the groups with\n"
    "                           positives of the affordance and those without (as\n"
    "                           afm-eval; for a few real rooms of which only some\n"
    "                           hold an affordance)\n"
    "      --train-also DIR     a room that always trains, never validates\n"
    "                           (repeatable; e.g. synthetic rooms beside real ones)\n"
    "      --base MODEL         start from MODEL: its affordances not trained now\n"
    "                           are written unchanged (one recipe per affordance)\n"
    "      --threads N          threads for scoring rooms (default 0 = all cores)\n"
    "\n"
    "the S-SVM on an SVM-light file (SVM^perf's problem, svm_perf_learn -l 1 -w 3;\n"
    "from w = 0, until the duality gap is at most C*EPS; a linear model for\n"
    "afm-predict, docs/formats.md):\n"
    "      --svmlight FILE      train on FILE (\"<+1|-1> INDEX:VALUE ...\" lines)\n"
    "  -c, --c C                SVM^perf's -c (default 0.01)\n"
    "  -e, --epsilon EPS        SVM^perf's -e, in percent F1 loss (default 0.1)\n"
    "      --b B                the bias feature's value, 0 for none (default 1)\n"
    "      --valid FILE         tune the model's threshold for F1 on FILE (else 0)\n"
    "      --iterations N       at most N cutting planes (default 1000)\n"
    "  -q, --quiet              no progress on stderr\n"
    "  -h, --help               show this help\n"
    "\n"
    "exit status: 0 on success, 1 when training or writing fails, 2 on bad usage.\n";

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
    int group = 0;           // rooms of one group validate or train together
    bool train_only = false; // --train-also
};

Room load_room(const std::string &dir, bool train_only) {
    Room r;
    r.dir = dir;
    r.train_only = train_only;
    if (afm_labels_load_room(dir.c_str(), nullptr, &r.scene, &r.labels) != AFM_OK)
        die(afm_error_detail());
    return r;
}

void print_progress(const char *line, void *) { std::fprintf(stderr, "  %s\n", line); }

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-train";
    const char *out = nullptr;
    std::vector<std::string> affordances;
    std::string learner = "ssvm";
    std::vector<double> cs;
    int iterations = 40, valid_every = 4, threads = 0;
    bool quiet = false;
    afm_train_params_t tp;
    afm_train_params_default(&tp);
    enum { kIterations = 256, kValidEvery, kThreads, kCv, kSsvmInit, kSsvmThreshold, kSsvmPlain, kSsvmOffset,
           kSsvmEpsilon, kSvmlight, kValid, kBias, kGroupByParent, kValidStratified, kTrainAlso, kBase };
    bool group_by_parent = false, valid_stratified = false;
    std::vector<std::string> train_also;
    const char *base = nullptr;
    SvmlightOptions sl;
    bool iterations_given = false, epsilon_given = false;
    static const option opts[] = {{"out", required_argument, nullptr, 'o'},
                                  {"affordance", required_argument, nullptr, 'a'},
                                  {"learner", required_argument, nullptr, 'l'},
                                  {"c", required_argument, nullptr, 'c'},
                                  {"features", required_argument, nullptr, 'f'},
                                  {"iterations", required_argument, nullptr, kIterations},
                                  {"valid-every", required_argument, nullptr, kValidEvery},
                                  {"threads", required_argument, nullptr, kThreads},
                                  {"cv", required_argument, nullptr, kCv},
                                  {"ssvm-init", required_argument, nullptr, kSsvmInit},
                                  {"ssvm-threshold", required_argument, nullptr, kSsvmThreshold},
                                  {"ssvm-plain", no_argument, nullptr, kSsvmPlain},
                                  {"ssvm-offset", required_argument, nullptr, kSsvmOffset},
                                  {"ssvm-epsilon", required_argument, nullptr, kSsvmEpsilon},
                                  {"svmlight", required_argument, nullptr, kSvmlight},
                                  {"group-by-parent", no_argument, nullptr, kGroupByParent},
                                  {"valid-stratified", no_argument, nullptr, kValidStratified},
                                  {"train-also", required_argument, nullptr, kTrainAlso},
                                  {"base", required_argument, nullptr, kBase},
                                  {"valid", required_argument, nullptr, kValid},
                                  {"epsilon", required_argument, nullptr, 'e'},
                                  {"b", required_argument, nullptr, kBias},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int ch;
    while ((ch = getopt_long(argc, argv, "o:a:l:c:f:e:qh", opts, nullptr)) != -1) {
        switch (ch) {
        case 'o': out = optarg; break;
        case 'a': affordances.push_back(optarg); break;
        case 'l': learner = optarg; break;
        case 'c': cs = parse_list(optarg); break;
        case 'f':
            if (std::strcmp(optarg, "raw") == 0)
                tp.squares = 0;
            else if (std::strcmp(optarg, "squares") == 0)
                tp.squares = 1;
            else if (std::strcmp(optarg, "choose") == 0)
                tp.squares = -1;
            else
                usage_error(std::string("--features is raw, squares or choose, got '") + optarg + "'");
            break;
        case kIterations:
            iterations = std::atoi(optarg);
            iterations_given = true;
            break;
        case kSvmlight: sl.train = optarg; break;
        case kValid: sl.valid = optarg; break;
        case 'e':
            sl.epsilon = number(optarg, "--epsilon");
            epsilon_given = true;
            if (!(sl.epsilon > 0))
                usage_error("--epsilon must be positive");
            break;
        case kBias: sl.bias = number(optarg, "--b"); break;
        case kValidEvery: valid_every = std::atoi(optarg); break;
        case kThreads: threads = std::atoi(optarg); break;
        case kCv:
            tp.ssvm_cv = std::atoi(optarg);
            if (tp.ssvm_cv < 2)
                usage_error("--cv needs at least 2 folds");
            break;
        case kSsvmInit: tp.ssvm_init = optarg; break;
        case kSsvmThreshold:
            if (std::strcmp(optarg, "zero") != 0 && std::strcmp(optarg, "tune") != 0)
                usage_error("--ssvm-threshold is 'zero' or 'tune'");
            tp.ssvm_tune_threshold = std::strcmp(optarg, "tune") == 0;
            break;
        case kSsvmPlain: tp.ssvm_plain = 1; break;
        case kSsvmOffset:
            tp.ssvm_offset = std::atof(optarg);
            if (!(tp.ssvm_offset >= 0 && tp.ssvm_offset <= 1))
                usage_error("--ssvm-offset is in [0, 1]");
            break;
        case kSsvmEpsilon:
            tp.ssvm_epsilon = std::atof(optarg);
            if (!(tp.ssvm_epsilon >= 0))
                usage_error("--ssvm-epsilon is >= 0");
            break;
        case kGroupByParent: group_by_parent = true; break;
        case kValidStratified: valid_stratified = true; break;
        case kTrainAlso: train_also.push_back(optarg); break;
        case kBase: base = optarg; break;
        case 'q': quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: std::fputs("Try 'afm-train --help'.\n", stderr); return 2;
        }
    }
    if (!out)
        usage_error("--out is required");
    if (!sl.train.empty()) {
        if (optind < argc)
            usage_error("--svmlight trains on its file: no ROOM_DIR");
        if (cs.size() > 1)
            usage_error("--svmlight takes one C");
        if (iterations_given && iterations < 1)
            usage_error("--iterations must be at least 1");
        sl.out = out;
        if (!cs.empty())
            sl.c = cs[0];
        if (iterations_given)
            sl.max_iterations = iterations;
        sl.threads = threads;
        sl.quiet = quiet;
        return run_svmlight(sl);
    }
    if (!sl.valid.empty() || epsilon_given)
        usage_error("--valid and --epsilon are for --svmlight (rooms validate on every --valid-every-th room)");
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
    if (tp.ssvm_init) {
        const char *linear[] = {"logreg-f1", "svm-undersample", "svm-cost", "svm-focused", "zsvm"};
        bool known_init = false;
        for (const char *k : linear)
            known_init = known_init || std::strcmp(tp.ssvm_init, k) == 0;
        if (!known_init)
            usage_error("--ssvm-init needs a linear baseline (logreg-f1, svm-undersample, svm-cost, svm-focused, zsvm)");
    }
    if ((tp.ssvm_cv || tp.ssvm_init || tp.ssvm_tune_threshold) && learner != "ssvm")
        usage_error("--cv, --ssvm-init and --ssvm-threshold are for the ssvm learner");
    if (tp.ssvm_cv && cs.size() < 2)
        usage_error("--cv needs at least two C values (--c LIST)");
    tp.learner = learner.c_str();
    tp.c = cs.empty() ? nullptr : cs.data();
    tp.n_c = cs.size();
    tp.iterations = iterations;
    tp.nthreads = threads;
    tp.progress = quiet ? nullptr : print_progress;
    if (affordances.empty())
        for (int i = 0; i < afm_skeleton_builtin_count(); ++i) {
            afm_skeleton_t sk;
            afm_skeleton_builtin(i, &sk);
            affordances.push_back(sk.name);
        }

    afm_model_t *model = nullptr;
    if (base) {
        if (afm_model_load(base, &model) != AFM_OK)
            die(std::string("--base: ") + afm_error_detail());
    } else if (!(model = afm_model_create())) {
        die("out of memory");
    }
    std::vector<std::string> dirs(argv + optind, argv + argc);
    dirs.insert(dirs.end(), train_also.begin(), train_also.end());
    std::vector<Room> rooms;
    for (size_t i = 0; i < dirs.size(); ++i) {
        if (!quiet)
            std::fprintf(stderr, "afm-train: loading %s (%zu of %zu)\n", dirs[i].c_str(), i + 1, dirs.size());
        rooms.push_back(load_room(dirs[i], i >= static_cast<size_t>(argc - optind)));
    }
    afm_tools::assign_groups(rooms, group_by_parent);
    std::set<int> groups;
    for (const Room &r : rooms)
        if (!r.train_only)
            groups.insert(r.group);
    const auto t0 = std::chrono::steady_clock::now();
    for (const std::string &name : affordances) {
        afm_skeleton_t sk;
        if (afm_skeleton_builtin_by_name(name.c_str(), &sk) != AFM_OK)
            die("unknown affordance '" + name + "' (the built-in skeletons are sitting-relaxing, sitting-working, "
                "standing-working)");
        afm_trainset_t *train = afm_trainset_create(&sk, nullptr), *valid = afm_trainset_create(&sk, nullptr);
        if (!train || !valid)
            die(afm_error_detail());
        const std::set<int> validates = afm_tools::validating_groups(
            groups, valid_stratified ? afm_tools::groups_with_positives(rooms, name) : std::map<int, bool>(),
            valid_every, valid_stratified);
        for (const Room &r : rooms)
            if (afm_trainset_add(!r.train_only && validates.count(r.group) ? valid : train, r.scene, r.labels,
                                 r.dir.c_str()) != AFM_OK)
                die(afm_error_detail());
        if (!quiet)
            std::fprintf(stderr, "afm-train: %s with %s: %zu training rooms (%llu poses, %llu positive), %zu validation\n",
                         name.c_str(), learner.c_str(), afm_trainset_rooms(train),
                         static_cast<unsigned long long>(afm_trainset_poses(train)),
                         static_cast<unsigned long long>(afm_trainset_positives(train)), afm_trainset_rooms(valid));
        if (afm_trainset_positives(train) == 0)
            die(name + ": the training rooms hold no positive pose");
        afm_eval_t counts;
        if (afm_train(train, valid, &tp, model, &counts) != AFM_OK)
            die(name + ": training failed: " + afm_error_detail());
        afm_trainset_destroy(train);
        afm_trainset_destroy(valid);
        afm_model_affordance_t a;
        afm_model_get(model, static_cast<size_t>(afm_model_find(model, name.c_str())), &a);
        std::printf("%-18s %-16s %-7s C %-8g validation P %.3f R %.3f F1 %.3f  (Platt A %.3f B %.3f)\n",
                    name.c_str(), learner.c_str(), a.layout.squares ? "squares" : "raw", a.c, counts.precision,
                    counts.recall, counts.f1, a.platt_a, a.platt_b);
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
