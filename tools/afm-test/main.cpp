// afm-test: a trained model on labelled rooms it never saw, with the
// thesis's protocol (§3.4.2): scores maxed over z, a predicted (x, y, θ)
// is a true positive when a ground-truth skeleton stands at that x, y
// within ±π/6, and a ground-truth cell counts as found when a prediction
// stands there. The model is used as it will be on a robot: its weights,
// bias and threshold, nothing tuned on the test rooms — unless
// --loo-threshold asks for each room's threshold to be tuned on the others.
#include "afm/afm.h"

#include "../common/room_dirs.h"
#include "picture.h"
#include "../common/cli.h"

#include <getopt.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/stat.h>

using afm_tools::usage_error;
using afm_tools::die;

namespace {

const char kUsage[] =
    "usage: afm-test -m MODEL [options] ROOM_DIR...\n"
    "\n"
    "Tests a trained model on labelled rooms (each ROOM_DIR with room.ply or\n"
    "room.pcd and labels.json with expanded poses, as afm-synth and afm-label\n"
    "write them) with the thesis's protocol: scores maxed over z; a predicted\n"
    "(x, y, theta) is a true positive when a ground-truth skeleton stands at\n"
    "that x, y within +-30 degrees. Prints precision, recall and F1 per room\n"
    "and affordance at the model's own threshold, and pooled over the rooms;\n"
    "and where the ground truth ranks: the best score of a ground-truth pose\n"
    "(best@truth; the threshold is on stderr) and the share of all poses\n"
    "scoring above it (above).\n"
    "\n"
    "options:\n"
    "  -m, --model FILE       the model (afm-train's output, e.g. data/models/default.afm)\n"
    "  -a, --affordance NAME  test this affordance of the model (repeatable; default all)\n"
    "      --csv FILE         the rows as CSV: room, affordance, predicted, tp, truth,\n"
    "                         found, precision, recall, f1, best_truth, above\n"
    "      --threads N        threads for scoring (default 0 = all cores)\n"
    "      --loo-threshold    instead of the model's threshold, each room gets the\n"
    "                         one (the model's plus -8 .. +4 in steps of 0.1) that\n"
    "                         maximises the pooled F1 of the rooms of the other\n"
    "                         groups (rooms in one parent directory are one group:\n"
    "                         the scans of one real room): the model's ranking with\n"
    "                         a threshold learned on other scans of the same kind\n"
    "      --contributions    also print, per affordance, what each group of features\n"
    "                         adds to the score at the ground truth: the mean of\n"
    "                         w_i * x_i over each room's ground-truth poses, for the\n"
    "                         distances, occupancies, squared distances and each\n"
    "                         layer of the normal cube (nz2: the n_z of layer 2 from\n"
    "                         the bottom; sq: squares), and the mean score\n"
    "      --pictures DIR     also draw each room and affordance into DIR/ROOM-AFFORDANCE.png:\n"
    "                         the best score over z and theta as a heat map, the\n"
    "                         predicted cells outlined, the ground truth as skeletons\n"
    "                         (filled: found by a prediction; hollow: missed)\n"
    "      --unseen-free      rooms with a sensor origin (one view): count the space\n"
    "                         its rays never reached as free, as the thesis's fused\n"
    "                         scans (default: poses with a joint there are no candidates)\n"
    "      --no-seat-levels   pose seated skeletons in the template's band of torso\n"
    "                         heights only, not also on raised seats (the thesis)\n"
    "  -q, --quiet            no progress on stderr\n"
    "  -h, --help             show this help\n"
    "\n"
    "exit status: 0 on success, 1 when a file cannot be used, 2 on bad usage.\n";

struct SceneDeleter {
    void operator()(afm_scene_t *s) const { afm_scene_destroy(s); }
};
struct LabelsDeleter {
    void operator()(afm_labels_t *l) const { afm_labels_destroy(l); }
};
struct ModelDeleter {
    void operator()(afm_model_t *m) const { afm_model_destroy(m); }
};

struct Room {
    std::string dir;
    std::unique_ptr<afm_scene_t, SceneDeleter> scene;
    std::unique_ptr<afm_labels_t, LabelsDeleter> labels;
};

struct Row {
    std::string room, affordance;
    afm_eval_t counts{};
    // Where the ground truth ranks: the best score of a ground-truth pose,
    // and the share of all poses scoring above it (NaN without truth). A
    // model that ranks the right poses first but misses its threshold on a
    // new kind of scan shows a high best score and a small share.
    double best_truth = NAN, above = NAN;
    std::vector<afm_eval_t> at; // --loo-threshold: the counts at each candidate
    std::map<std::string, double> contrib; // --contributions: group -> mean w·x at the truth
    int group = 0;
};

// --loo-threshold's candidates: offsets from the model's threshold.
std::vector<float> threshold_offsets() {
    std::vector<float> v;
    for (int k = -80; k <= 40; ++k)
        v.push_back(0.1f * static_cast<float>(k));
    return v;
}

using afm_tools::parent_of;

// One affordance of the model on one room.
// The feature group of feature f of layout L (--contributions).
std::string feature_group(const afm_feature_layout_t &L, int f) {
    const int J = L.n_joints, C = L.cube_cells;
    if (f < L.offset_collision)
        return "dist";
    if (f < L.offset_collision + J)
        return "occ";
    if (f < L.offset_normals)
        return "dist^2";
    const int r = f - L.offset_normals, cell = r / L.cell_features, ch = r % L.cell_features;
    return std::string(ch >= 3 ? "sq" : "") + "n" + "xyz"[ch % 3] + std::to_string(cell / (C * C));
}

struct IterDeleter {
    void operator()(afm_pose_iter_t *it) const { afm_pose_iter_destroy(it); }
};

// Throws std::runtime_error with the library's detail when rc is an error.
void check(int rc) {
    if (rc != AFM_OK)
        throw std::runtime_error(afm_error_detail());
}

void test_room(const afm_model_affordance_t &a, const Room &r, int threads, int seat_levels,
               const std::vector<float> *offsets, bool contributions, const std::string &pictures, Row &row) {
    afm_pose_grid_t g;
    afm_pose_grid_default(&g);
    g.theta_steps = a.theta_steps;
    g.z_levels = a.z_levels;
    g.seat_levels = seat_levels;
    std::unique_ptr<afm_pose_iter_t, IterDeleter> it(afm_pose_iter_create(r.scene.get(), &a.skeleton, &a.layout, &g));
    if (!it)
        throw std::runtime_error(r.dir + ": " + afm_error_detail());
    const uint64_t count = afm_pose_iter_count(it.get());
    std::vector<uint8_t> positive(count), ignore(count);
    check(afm_labels_pose_mask(r.labels.get(), a.skeleton.name, it.get(), positive.data(), ignore.data()));
    std::vector<uint32_t> positives; // their indices, ascending
    for (uint64_t i = 0; i < count; ++i)
        if (positive[i])
            positives.push_back(static_cast<uint32_t>(i));
    // Scored as the map scores: a pose against unseen space is no candidate.
    std::vector<float> scores(count);
    if (count > 0) {
        check(afm_score_poses(it.get(), a.weights, a.bias, threads, scores.data()));
        check(afm_score_drop_unseen(it.get(), scores.data(), nullptr));
    }
    check(afm_eval_scores(it.get(), scores.data(), positive.data(), ignore.data(), a.threshold, &row.counts));
    if (!pictures.empty()) {
        char title[200];
        std::snprintf(title, sizeof title, "%s %s: F1 %.2f", row.room.c_str(), a.skeleton.name, row.counts.f1);
        afm_test::write_picture(pictures + "/" + row.room + "-" + a.skeleton.name + ".png", title, a.skeleton.name,
                                {r.scene.get(), it.get(), scores.data(), positive.data(), a.threshold, M_PI / 6});
    }
    if (offsets)
        for (float o : *offsets) {
            afm_eval_t e;
            check(afm_eval_scores(it.get(), scores.data(), positive.data(), ignore.data(), a.threshold + o, &e));
            row.at.push_back(e);
        }
    if (positives.empty())
        return;
    float best = -INFINITY;
    for (uint32_t i : positives)
        best = std::max(best, scores[i]);
    size_t above = 0;
    for (float v : scores)
        above += v > best;
    row.best_truth = best;
    row.above = static_cast<double>(above) / static_cast<double>(scores.size());
    if (!contributions)
        return;
    std::vector<float> x(static_cast<size_t>(a.layout.n_features));
    const double n = static_cast<double>(positives.size());
    double score = a.bias;
    for (uint32_t i : positives) {
        check(afm_pose_iter_get(it.get(), i, nullptr, x.data()));
        for (int f = 0; f < a.layout.n_features; ++f) {
            const double v = static_cast<double>(a.weights[f]) * x[static_cast<size_t>(f)] / n;
            row.contrib[feature_group(a.layout, f)] += v;
            score += v;
        }
    }
    row.contrib["score"] = score;
}

// --contributions: groups as rows, rooms with ground truth as columns; a
// group is shown when it adds 0.3 or more somewhere.
void print_contributions(const std::string &affordance, const std::vector<Row> &rows) {
    std::vector<const Row *> with;
    for (const Row &r : rows)
        if (r.affordance == affordance && !r.contrib.empty())
            with.push_back(&r);
    if (with.empty())
        return;
    std::printf("\n%s: mean w_i * x_i at the ground-truth poses\n%-8s", affordance.c_str(), "group");
    for (const Row *r : with)
        std::printf(" %12.12s", r->room.c_str());
    std::printf("\n");
    for (const auto &kv : with.front()->contrib) {
        double most = 0;
        for (const Row *r : with)
            most = std::max(most, std::fabs(r->contrib.at(kv.first)));
        if (most < 0.3 && kv.first != "score")
            continue;
        std::printf("%-8s", kv.first.c_str());
        for (const Row *r : with)
            std::printf(" %12.2f", r->contrib.at(kv.first));
        std::printf("\n");
    }
}

void print_row(const Row &r) {
    const afm_eval_t &c = r.counts;
    std::printf("%-24s %-17s %9llu %9llu %9llu %6.3f %6.3f %6.3f %11.4g %9.2g\n", r.room.c_str(),
                r.affordance.c_str(), static_cast<unsigned long long>(c.predicted),
                static_cast<unsigned long long>(c.truth), static_cast<unsigned long long>(c.found), c.precision,
                c.recall, c.f1, r.best_truth, r.above);
}

std::string base_name(const std::string &dir) {
    std::string d = dir;
    while (d.size() > 1 && d.back() == '/')
        d.pop_back();
    const size_t slash = d.rfind('/');
    return slash == std::string::npos ? d : d.substr(slash + 1);
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-test";
    std::string model_path, csv_path, pictures;
    std::vector<std::string> only;
    int threads = 0;
    bool quiet = false, loo = false, contributions = false;
    int seat_levels = 1;
    bool unseen_free = false;
    static const option longs[] = {{"model", required_argument, nullptr, 'm'},
                                   {"affordance", required_argument, nullptr, 'a'},
                                   {"csv", required_argument, nullptr, 'C'},
                                   {"threads", required_argument, nullptr, 'T'},
                                   {"quiet", no_argument, nullptr, 'q'},
                                   {"loo-threshold", no_argument, nullptr, 'L'},
                                   {"contributions", no_argument, nullptr, 'X'},
                                   {"no-seat-levels", no_argument, nullptr, 'S'},
                                   {"pictures", required_argument, nullptr, 'P'},
                                   {"unseen-free", no_argument, nullptr, 'U'},
                                   {"help", no_argument, nullptr, 'h'},
                                   {nullptr, 0, nullptr, 0}};
    for (int c; (c = getopt_long(argc, argv, "m:a:qh", longs, nullptr)) != -1;) {
        switch (c) {
        case 'm': model_path = optarg; break;
        case 'a': only.push_back(optarg); break;
        case 'C': csv_path = optarg; break;
        case 'T': {
            char *end = nullptr;
            const long v = std::strtol(optarg, &end, 10);
            if (end == optarg || *end || v < 0 || v > 1024)
                usage_error(std::string("--threads needs a count in [0, 1024], got '") + optarg + "'");
            threads = static_cast<int>(v);
            break;
        }
        case 'q': quiet = true; break;
        case 'L': loo = true; break;
        case 'X': contributions = true; break;
        case 'S': seat_levels = 0; break;
        case 'P': pictures = optarg; break;
        case 'U': unseen_free = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: usage_error("unknown option");
        }
    }
    if (model_path.empty())
        usage_error("no model (-m FILE)");
    if (optind >= argc)
        usage_error("no room directory");
    if (!pictures.empty() && mkdir(pictures.c_str(), 0777) != 0 && errno != EEXIST)
        die(pictures + ": " + std::strerror(errno));

    afm_model_t *raw = nullptr;
    if (afm_model_load(model_path.c_str(), &raw) != AFM_OK)
        die(afm_error_detail());
    std::unique_ptr<afm_model_t, ModelDeleter> model(raw);
    std::vector<afm_model_affordance_t> affordances;
    for (size_t k = 0; k < afm_model_count(model.get()); ++k) {
        afm_model_affordance_t a;
        afm_model_get(model.get(), k, &a);
        bool wanted = only.empty();
        for (const std::string &n : only)
            wanted = wanted || n == a.skeleton.name;
        if (wanted)
            affordances.push_back(a);
    }
    for (const std::string &n : only) {
        bool known = false;
        for (const auto &a : affordances)
            known = known || n == a.skeleton.name;
        if (!known)
            usage_error(model_path + " has no affordance '" + n + "'");
    }

    std::vector<Room> rooms;
    std::vector<std::string> parents; // group i's parent directory
    for (int i = optind; i < argc; ++i) {
        if (!quiet)
            std::fprintf(stderr, "afm-test: loading %s\n", argv[i]);
        afm_scene_t *s = nullptr;
        afm_labels_t *l = nullptr;
        afm_scene_params_t sp;
        afm_scene_params_default(&sp);
        sp.unseen_unknown = unseen_free ? 0 : 1;
        if (afm_labels_load_room(argv[i], &sp, &s, &l) != AFM_OK)
            die(afm_error_detail());
        Room r;
        r.dir = argv[i];
        const std::string parent = parent_of(r.dir);
        if (std::find(parents.begin(), parents.end(), parent) == parents.end())
            parents.push_back(parent);
        r.scene.reset(s);
        r.labels.reset(l);
        rooms.push_back(std::move(r));
    }

    std::printf("%-24s %-17s %9s %9s %9s %6s %6s %6s %11s %9s\n", "room", "affordance", "predicted", "truth", "found",
                "P", "R", "F1", "best@truth", "above");
    if (loo && parents.size() < 2)
        usage_error("--loo-threshold needs rooms in two or more parent directories");
    const std::vector<float> offsets = threshold_offsets();
    std::vector<Row> rows;
    for (const auto &a : affordances) {
        if (!quiet)
            std::fprintf(stderr, "afm-test: %s: threshold %g\n", a.skeleton.name, double(a.threshold));
        Row pooled;
        pooled.room = "(all rooms)";
        pooled.affordance = a.skeleton.name;
        std::vector<Row> mine;
        for (const Room &r : rooms) {
            if (!quiet)
                std::fprintf(stderr, "afm-test: %s on %s\n", a.skeleton.name, r.dir.c_str());
            Row row;
            row.room = base_name(r.dir);
            row.affordance = a.skeleton.name;
            row.group = static_cast<int>(std::find(parents.begin(), parents.end(), parent_of(r.dir)) - parents.begin());
            try {
                test_room(a, r, threads, seat_levels, loo ? &offsets : nullptr, contributions, pictures, row);
            } catch (const std::exception &e) {
                die(r.dir + ": " + a.skeleton.name + ": " + e.what());
            }
            mine.push_back(std::move(row));
        }
        if (loo)
            for (Row &row : mine) {
                // The candidate with the best F1 pooled over the other groups'
                // rooms (ties: the one nearest the model's threshold).
                size_t best = 0;
                double best_f1 = -1;
                for (size_t k = 0; k < offsets.size(); ++k) {
                    afm_eval_t c{};
                    for (const Row &o : mine)
                        if (o.group != row.group)
                            afm_eval_add(&c, &o.at[k]);
                    const double f = c.f1;
                    if (f > best_f1 + 1e-12 || (f > best_f1 - 1e-12 && std::fabs(offsets[k]) < std::fabs(offsets[best]))) {
                        best_f1 = std::max(best_f1, f);
                        best = k;
                    }
                }
                row.counts = row.at[best];
                if (!quiet)
                    std::fprintf(stderr, "afm-test: %s on %s: threshold %g (F1 %.3f on the other rooms)\n",
                                 a.skeleton.name, row.room.c_str(), double(a.threshold + offsets[best]), best_f1);
            }
        for (Row &row : mine) {
            afm_eval_add(&pooled.counts, &row.counts);
            print_row(row);
            rows.push_back(std::move(row));
        }
        if (rooms.size() > 1) {
            print_row(pooled);
            rows.push_back(pooled);
        }
        if (contributions)
            print_contributions(a.skeleton.name, rows);
    }
    if (!csv_path.empty()) {
        FILE *f = std::fopen(csv_path.c_str(), "w");
        if (!f)
            die(csv_path + ": " + std::strerror(errno));
        std::fprintf(f, "room,affordance,predicted,tp,truth,found,precision,recall,f1,best_truth,above\n");
        for (const Row &r : rows)
            std::fprintf(f, "%s,%s,%llu,%llu,%llu,%llu,%.6f,%.6f,%.6f,%.6g,%.6g\n", r.room.c_str(), r.affordance.c_str(),
                         static_cast<unsigned long long>(r.counts.predicted),
                         static_cast<unsigned long long>(r.counts.true_positives),
                         static_cast<unsigned long long>(r.counts.truth),
                         static_cast<unsigned long long>(r.counts.found), r.counts.precision, r.counts.recall,
                         r.counts.f1, r.best_truth, r.above);
        if (std::fclose(f) != 0)
            die(csv_path + ": " + std::strerror(errno));
    }
    return 0;
}
