// afm-predict: score an SVM-light file with a linear model from
// afm-train --svmlight and report precision, recall and F1 at the model's
// threshold (and at a threshold tuned on a validation file), optionally
// writing every score.
#include "afm/afm.h"
#include "../common/cli.h"

#include <getopt.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using afm_tools::usage_error;
using afm_tools::die_detail;

namespace {

const char kUsage[] =
    "usage: afm-predict [options] MODEL FILE\n"
    "\n"
    "Scores every row of the SVM-light FILE with the linear MODEL (afm-train\n"
    "--svmlight) and prints precision, recall and F1 at the model's threshold.\n"
    "\n"
    "options:\n"
    "      --valid FILE     also tune a threshold for F1 on FILE and report FILE's\n"
    "                       figures at it\n"
    "      --threshold T    use T instead of the model's threshold\n"
    "      --scores OUT     write one score per row to OUT (text, %.9g)\n"
    "      --threads N      threads for scoring (default 0 = all cores)\n"
    "  -q, --quiet          no progress on stderr\n"
    "  -h, --help           show this help\n"
    "\n"
    "exit status: 0 on success, 1 when reading or scoring fails, 2 on bad usage.\n";

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

afm_matrix_t *load(const std::string &path, int dims, bool quiet) {
    const auto t = std::chrono::steady_clock::now();
    afm_matrix_t *m = afm_matrix_read_svmlight(path.c_str(), dims);
    if (!m)
        die_detail("reading " + path);
    if (!quiet)
        std::fprintf(stderr, "afm-predict: read %s: %llu rows (%llu positive) in %.2f s\n", path.c_str(),
                     static_cast<unsigned long long>(afm_matrix_rows(m)),
                     static_cast<unsigned long long>(afm_matrix_positives(m)), seconds_since(t));
    return m;
}

void print(const char *what, double threshold, const afm_eval_t &e) {
    std::printf("%-32s threshold %-10.4g P %.3f R %.3f F1 %.3f  (%llu predicted, %llu of %llu positives)\n", what,
                threshold, e.precision, e.recall, e.f1, static_cast<unsigned long long>(e.predicted),
                static_cast<unsigned long long>(e.true_positives), static_cast<unsigned long long>(e.truth));
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-predict";
    std::string valid, scores_out;
    double threshold = NAN;
    int threads = 0;
    bool quiet = false;
    enum { kValid = 256, kThreshold, kScores, kThreads };
    static const option opts[] = {{"valid", required_argument, nullptr, kValid},
                                  {"threshold", required_argument, nullptr, kThreshold},
                                  {"scores", required_argument, nullptr, kScores},
                                  {"threads", required_argument, nullptr, kThreads},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int ch;
    while ((ch = getopt_long(argc, argv, "qh", opts, nullptr)) != -1) {
        switch (ch) {
        case kValid: valid = optarg; break;
        case kThreshold: {
            char *end = nullptr;
            threshold = std::strtod(optarg, &end);
            if (end == optarg || *end || !std::isfinite(threshold))
                usage_error(std::string("--threshold needs a number, got '") + optarg + "'");
            break;
        }
        case kScores: scores_out = optarg; break;
        case kThreads: threads = std::atoi(optarg); break;
        case 'q': quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: std::fputs("Try 'afm-predict --help'.\n", stderr); return 2;
        }
    }
    if (argc - optind != 2)
        usage_error("give a MODEL and a FILE");
    afm_linear_t *model = afm_linear_load(argv[optind]);
    if (!model)
        die_detail("loading " + std::string(argv[optind]));
    if (std::isfinite(threshold))
        afm_linear_set_threshold(model, threshold);
    afm_matrix_t *test = load(argv[optind + 1], afm_linear_dims(model), quiet);
    afm_eval_t e;
    if (afm_linear_evaluate(model, test, threads, &e, nullptr, nullptr) != AFM_OK)
        die_detail("scoring " + std::string(argv[optind + 1]));
    print(argv[optind + 1], afm_linear_threshold(model), e);
    if (!valid.empty()) {
        afm_matrix_t *v = load(valid, afm_linear_dims(model), quiet);
        double t = 0;
        if (afm_linear_evaluate(model, v, threads, nullptr, &t, nullptr) != AFM_OK)
            die_detail("scoring " + valid);
        afm_linear_set_threshold(model, t);
        afm_linear_evaluate(model, test, threads, &e, nullptr, nullptr);
        print((std::string(argv[optind + 1]) + " (tuned on --valid)").c_str(), t, e);
        afm_matrix_destroy(v);
    }
    if (!scores_out.empty()) {
        std::vector<float> s(afm_matrix_rows(test));
        afm_linear_score(model, test, s.data(), threads);
        FILE *f = std::fopen(scores_out.c_str(), "w");
        if (!f)
            die_detail("writing " + scores_out);
        for (float v : s)
            std::fprintf(f, "%.9g\n", v);
        if (std::fclose(f) != 0)
            die_detail("writing " + scores_out);
    }
    afm_matrix_destroy(test);
    afm_linear_destroy(model);
    return 0;
}
