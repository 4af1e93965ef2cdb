// afm-train --svmlight (svmlight_mode.h).
#include "svmlight_mode.h"

#include "afm/afm.h"

#include <chrono>
#include <cstdio>
#include <ctime>

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

int fail(const std::string &what) {
    std::fprintf(stderr, "afm-train: %s: %s\n", what.c_str(), afm_error_detail());
    return 1;
}

void print_iteration(const afm_ssvm_iteration_t *it, void *) {
    std::fprintf(stderr, "  iteration %4d  J %.6g  best %.6g  dual %.6g  gap %.3g  loss %.2f  %.1f s\n",
                 it->iteration, it->primal, it->best_primal, it->dual, it->gap, it->loss, it->seconds);
}

afm_matrix_t *load(const std::string &path, int dims, bool quiet) {
    const auto t = std::chrono::steady_clock::now();
    afm_matrix_t *m = afm_matrix_read_svmlight(path.c_str(), dims);
    if (m && !quiet)
        std::fprintf(stderr, "afm-train: read %s: %llu rows (%llu positive), %d features in %.2f s\n", path.c_str(),
                     static_cast<unsigned long long>(afm_matrix_rows(m)),
                     static_cast<unsigned long long>(afm_matrix_positives(m)), afm_matrix_dims(m), seconds_since(t));
    return m;
}

} // namespace

int run_svmlight(const SvmlightOptions &o) {
    afm_matrix_t *train = load(o.train, 0, o.quiet);
    if (!train)
        return fail("reading " + o.train);
    afm_ssvm_params_t p;
    afm_ssvm_params_default(&p);
    p.c = o.c;
    p.epsilon = o.epsilon;
    p.bias = o.bias;
    p.max_iterations = o.max_iterations;
    p.nthreads = o.threads;
    p.progress = o.quiet ? nullptr : print_iteration;
    afm_linear_t *model = nullptr;
    afm_ssvm_report_t r;
    const std::clock_t cpu0 = std::clock();
    if (afm_ssvm_train_matrix(train, &p, &model, &r) != AFM_OK) {
        afm_matrix_destroy(train);
        return fail("training on " + o.train);
    }
    const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    std::printf("ssvm C %g epsilon %g bias %g: %d iterations, %s, J %.6g, dual %.6g, gap %.3g (C*epsilon %.3g); "
                "%.2f s, %.2f cpu-s\n",
                o.c, o.epsilon, o.bias, r.iterations, r.converged ? "converged" : "NOT converged", r.primal, r.dual,
                r.gap, o.c * o.epsilon, r.seconds, cpu);
    afm_eval_t e;
    afm_linear_evaluate(model, train, o.threads, &e, nullptr, nullptr);
    std::printf("training      threshold %-10.4g P %.3f R %.3f F1 %.3f\n", afm_linear_threshold(model), e.precision,
                e.recall, e.f1);
    int status = 0;
    if (!o.valid.empty()) {
        afm_matrix_t *valid = load(o.valid, afm_matrix_dims(train), o.quiet);
        double t = 0;
        afm_eval_t tuned;
        if (!valid || afm_linear_evaluate(model, valid, o.threads, &e, &t, &tuned) != AFM_OK) {
            status = fail("validating on " + o.valid);
        } else {
            std::printf("validation    threshold %-10.4g P %.3f R %.3f F1 %.3f\n", afm_linear_threshold(model),
                        e.precision, e.recall, e.f1);
            std::printf("validation    threshold %-10.4g P %.3f R %.3f F1 %.3f  (tuned; kept in the model)\n", t,
                        tuned.precision, tuned.recall, tuned.f1);
            afm_linear_set_threshold(model, t);
        }
        afm_matrix_destroy(valid);
    }
    if (status == 0 && afm_linear_save(model, o.out.c_str()) != AFM_OK)
        status = fail("writing " + o.out);
    else if (status == 0 && !o.quiet)
        std::fprintf(stderr, "afm-train: wrote %s\n", o.out.c_str());
    afm_linear_destroy(model);
    afm_matrix_destroy(train);
    return status;
}
