// The C API for the S-SVM on a feature matrix (afm/learn.h, second part):
// matrices, training, and the linear model file.
#include "afm/learn.h"

#include "common/file_io.h"
#include "common/internal.h"
#include "learn/feature_matrix.h"
#include "learn/linear_model_io.h"
#include "learn/ssvm_matrix.h"

#include <cmath>
#include <cstring>

using afm::fail;
using namespace afm::learn;

struct afm_matrix {
    FeatureMatrix m;
};

struct afm_linear {
    MatrixModel model;
};

namespace {

void check_matrix(const afm_matrix_t *m, const char *fn) {
    if (!m)
        fail(AFM_EINVAL, "%s: NULL matrix", fn);
}

void check_model(const afm_linear_t *l, const afm_matrix_t *m, const char *fn) {
    check_matrix(m, fn);
    if (!l)
        fail(AFM_EINVAL, "%s: NULL model", fn);
    if (static_cast<int>(l->model.w.size()) != m->m.dims)
        fail(AFM_EMISMATCH, "%s: the model has %zu features, the matrix %d", fn, l->model.w.size(), m->m.dims);
}

// The counts of `rows` rows as afm_eval_t: every row is a cell, and a
// positive row found is a true positive.
afm_eval_t to_eval(const BinaryCounts &c, uint64_t rows) {
    afm_eval_t e{};
    e.predicted = c.tp + c.fp;
    e.true_positives = c.tp;
    e.truth = c.tp + c.fn;
    e.found = c.tp;
    e.precision = c.precision();
    e.recall = c.recall();
    e.f1 = c.f1();
    e.cells = rows;
    e.true_negatives = rows - c.tp - c.fp - c.fn;
    e.accuracy = rows ? static_cast<double>(c.tp + e.true_negatives) / static_cast<double>(rows) : 0.0;
    return e;
}

} // namespace

extern "C" {

afm_matrix_t *afm_matrix_read_svmlight(const char *path, int dims) {
    return afm::guard_ptr<afm_matrix_t>([&] {
        if (!path)
            fail(AFM_EINVAL, "afm_matrix_read_svmlight: NULL path");
        auto *out = new afm_matrix_t;
        try {
            out->m = read_svmlight(path, dims);
        } catch (...) {
            delete out;
            throw;
        }
        return out;
    });
}

afm_matrix_t *afm_matrix_create(uint64_t rows, int dims, const float *x, const int8_t *labels) {
    return afm::guard_ptr<afm_matrix_t>([&] {
        if (rows == 0 || dims < 1 || dims > kMaxSvmlightDims || !x || !labels)
            fail(AFM_EINVAL, "afm_matrix_create: need rows > 0, dims 1..%d and both arrays", kMaxSvmlightDims);
        for (uint64_t i = 0; i < rows; ++i)
            if (labels[i] != 1 && labels[i] != -1)
                fail(AFM_EINVAL, "afm_matrix_create: label %llu is %d, not +1 or -1",
                     static_cast<unsigned long long>(i), labels[i]);
        for (uint64_t i = 0; i < rows * static_cast<uint64_t>(dims); ++i)
            if (!std::isfinite(x[i]))
                fail(AFM_EINVAL, "afm_matrix_create: value %llu is not finite", static_cast<unsigned long long>(i));
        auto *out = new afm_matrix_t;
        out->m.rows = rows;
        out->m.dims = dims;
        out->m.x.assign(x, x + rows * static_cast<uint64_t>(dims));
        out->m.y.assign(labels, labels + rows);
        return out;
    });
}

void afm_matrix_destroy(afm_matrix_t *m) { delete m; }
uint64_t afm_matrix_rows(const afm_matrix_t *m) { return m ? m->m.rows : 0; }
int afm_matrix_dims(const afm_matrix_t *m) { return m ? m->m.dims : 0; }
uint64_t afm_matrix_positives(const afm_matrix_t *m) { return m ? m->m.positives() : 0; }

void afm_ssvm_params_default(afm_ssvm_params_t *p) {
    if (!p)
        return;
    const MatrixSsvmParams d;
    std::memset(p, 0, sizeof *p);
    p->c = d.c;
    p->epsilon = d.epsilon;
    p->bias = d.bias;
    p->max_iterations = d.max_iterations;
    p->nthreads = d.nthreads;
}

int afm_ssvm_train_matrix(const afm_matrix_t *m, const afm_ssvm_params_t *p, afm_linear_t **out,
                          afm_ssvm_report_t *report) {
    return afm::guard([&] {
        check_matrix(m, "afm_ssvm_train_matrix");
        if (!out)
            fail(AFM_EINVAL, "afm_ssvm_train_matrix: NULL out");
        afm_ssvm_params_t defaults;
        afm_ssvm_params_default(&defaults);
        const afm_ssvm_params_t &q = p ? *p : defaults;
        MatrixSsvmParams mp;
        mp.c = q.c;
        mp.epsilon = q.epsilon;
        mp.bias = q.bias;
        mp.max_iterations = q.max_iterations;
        mp.nthreads = q.nthreads;
        MatrixSsvmResult r = train_matrix_ssvm(m->m, mp, [&](const MatrixSsvmIteration &it) {
            if (!q.progress)
                return;
            afm_ssvm_iteration_t c{};
            c.iteration = it.iteration;
            c.primal = it.primal;
            c.best_primal = it.best_primal;
            c.dual = it.dual;
            c.gap = it.gap;
            c.loss = it.loss;
            c.seconds = it.seconds;
            q.progress(&c, q.user);
        });
        auto *model = new afm_linear_t;
        model->model = std::move(r.model);
        *out = model;
        if (report) {
            const MatrixSsvmIteration &last = r.history.back();
            report->iterations = static_cast<int>(r.history.size());
            report->converged = r.converged;
            report->primal = last.primal;
            report->dual = last.dual;
            report->gap = last.gap;
            report->seconds = last.seconds;
        }
    });
}

afm_linear_t *afm_linear_load(const char *path) {
    return afm::guard_ptr<afm_linear_t>([&] {
        if (!path)
            fail(AFM_EINVAL, "afm_linear_load: NULL path");
        const std::string text = afm::io::read_file(path);
        MatrixModel m = parse_linear_model(text.data(), text.size(), path);
        auto *out = new afm_linear_t;
        out->model = std::move(m);
        return out;
    });
}

int afm_linear_save(const afm_linear_t *model, const char *path) {
    return afm::guard([&] {
        if (!model || !path)
            fail(AFM_EINVAL, "afm_linear_save: NULL argument");
        afm::io::write_file_atomic(path, serialise_linear_model(model->model));
    });
}

void afm_linear_destroy(afm_linear_t *model) { delete model; }
int afm_linear_dims(const afm_linear_t *m) { return m ? static_cast<int>(m->model.w.size()) : 0; }
double afm_linear_weight(const afm_linear_t *m, int j) {
    return m && j >= 0 && j < afm_linear_dims(m) ? m->model.w[static_cast<size_t>(j)] : NAN;
}
double afm_linear_bias(const afm_linear_t *m) { return m ? m->model.b : NAN; }
double afm_linear_threshold(const afm_linear_t *m) { return m ? m->model.threshold : NAN; }

int afm_linear_set_threshold(afm_linear_t *m, double threshold) {
    return afm::guard([&] {
        if (!m || !std::isfinite(threshold))
            fail(AFM_EINVAL, "afm_linear_set_threshold: NULL model or a threshold that is not finite");
        m->model.threshold = threshold;
    });
}

int afm_linear_score(const afm_linear_t *model, const afm_matrix_t *m, float *scores, int nthreads) {
    return afm::guard([&] {
        check_model(model, m, "afm_linear_score");
        if (!scores)
            fail(AFM_EINVAL, "afm_linear_score: NULL scores");
        const std::vector<float> s = score_rows(m->m, model->model, nthreads);
        std::copy(s.begin(), s.end(), scores);
    });
}

int afm_linear_evaluate(const afm_linear_t *model, const afm_matrix_t *m, int nthreads, afm_eval_t *out,
                        double *tuned_threshold, afm_eval_t *tuned) {
    return afm::guard([&] {
        check_model(model, m, "afm_linear_evaluate");
        const std::vector<float> s = score_rows(m->m, model->model, nthreads);
        if (out)
            *out = to_eval(count_at(s, m->m.y, model->model.threshold), m->m.rows);
        if (tuned_threshold || tuned) {
            const double t = best_threshold(s, m->m.y, nullptr);
            if (tuned_threshold)
                *tuned_threshold = t;
            if (tuned)
                *tuned = to_eval(count_at(s, m->m.y, t), m->m.rows);
        }
    });
}

} // extern "C"
