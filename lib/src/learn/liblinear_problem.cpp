// Dataset rows as liblinear problems (liblinear_problem.h).
#include "learn/liblinear_problem.h"

#include "common/internal.h"
#include "common/splitmix64.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace afm {
namespace learn {
namespace {

// liblinear prints its progress to stdout unless told otherwise; the library
// never prints (STYLE.md).
void quiet(const char *) {}

// Nodes per chunk of row storage: 16 MB, or one full row if rows are longer.
constexpr size_t kChunkNodes = size_t(1) << 20;

} // namespace

std::vector<RowRef> sample_rows(const Dataset &d, size_t max_negatives, uint64_t seed, uint64_t *negatives_total) {
    std::vector<RowRef> pos, neg;
    const uint64_t total_neg = d.poses() - d.positives();
    if (negatives_total)
        *negatives_total = total_neg;
    uint64_t need = std::min<uint64_t>(max_negatives, total_neg), left = total_neg;
    afm::SplitMix64 rng(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull);
    neg.reserve(need);
    for (size_t s = 0; s < d.size(); ++s) {
        const SceneData &sd = d.scene(s);
        for (uint64_t i = 0; i < sd.count(); ++i) {
            const RowRef r{static_cast<uint32_t>(s), static_cast<uint32_t>(i), static_cast<int8_t>(sd.positive[i] ? 1 : -1)};
            if (sd.positive[i]) {
                pos.push_back(r);
                continue;
            }
            const bool take = need > 0 && rng.uniform() * static_cast<double>(left) < static_cast<double>(need);
            --left;
            if (take) {
                --need;
                neg.push_back(r);
            }
        }
    }
    pos.insert(pos.end(), neg.begin(), neg.end());
    return pos;
}

std::vector<double> feature_scale(const Dataset &d) {
    const Standardizer z = Standardizer::fit(d);
    std::vector<double> s(z.mu.size());
    for (size_t k = 0; k < s.size(); ++k) {
        // fit() leaves σ = 1 for constant features; the RMS of an always-zero
        // feature is then 1, harmless since it never appears in a row.
        s[k] = std::sqrt(z.sigma[k] * z.sigma[k] + z.mu[k] * z.mu[k]);
    }
    return s;
}

SparseProblem::SparseProblem(const Dataset &d, const std::vector<RowRef> &rows, const std::vector<double> &scale,
                             double bias)
    : dims_(d.dims()) {
    const size_t row_max = static_cast<size_t>(dims_) + 2; // features, bias, terminator
    const size_t chunk = std::max(kChunkNodes, row_max);
    std::vector<float> f(dims_);
    std::vector<double> inv(dims_);
    for (int k = 0; k < dims_; ++k)
        inv[k] = 1.0 / scale[k];
    size_t used = chunk; // forces the first chunk
    x_.reserve(rows.size());
    y_.reserve(rows.size());
    for (const RowRef &r : rows) {
        if (used + row_max > chunk) {
            chunks_.emplace_back(new feature_node[chunk]);
            used = 0;
        }
        feature_node *row = chunks_.back().get() + used, *p = row;
        d.features(r.scene, r.index, f.data());
        for (int k = 0; k < dims_; ++k)
            if (f[k] != 0.0f) {
                p->index = k + 1;
                p->value = f[k] * inv[k];
                ++p;
            }
        nnz_ += static_cast<uint64_t>(p - row);
        p->index = dims_ + 1;
        p->value = bias;
        ++p;
        p->index = -1;
        p->value = 0;
        ++p;
        used += static_cast<size_t>(p - row);
        x_.push_back(row);
        y_.push_back(r.y > 0 ? 1.0 : -1.0);
    }
    prob_.l = static_cast<int>(rows.size());
    prob_.n = dims_ + 1; // liblinear counts the bias feature when bias >= 0
    prob_.y = y_.data();
    prob_.x = x_.data();
    prob_.bias = bias;
}

double SparseProblem::dot(size_t r, const double *w) const {
    double s = 0;
    for (const feature_node *p = x_[r]; p->index != -1; ++p)
        s += w[p->index - 1] * p->value;
    return s;
}

void SparseProblem::axpy(size_t r, double a, double *out) const {
    for (const feature_node *p = x_[r]; p->index != -1; ++p)
        out[p->index - 1] += a * p->value;
}

std::vector<double> train_liblinear(const SparseProblem &p, const LinearTrainOptions &o,
                                    const std::vector<double> *init) {
    bool has_pos = false, has_neg = false;
    for (size_t r = 0; r < p.rows(); ++r)
        (p.label(r) > 0 ? has_pos : has_neg) = true;
    if (!has_pos || !has_neg)
        fail(AFM_EINVAL, "liblinear: training needs positive and negative rows (%zu rows)", p.rows());
    set_print_string_function(quiet);
    int labels[2] = {1, -1};
    double weights[2] = {o.weight_pos, o.weight_neg};
    std::vector<double> start;
    parameter param{};
    param.solver_type = o.solver;
    param.eps = o.eps;
    param.C = o.c;
    param.nr_weight = 2;
    param.weight_label = labels;
    param.weight = weights;
    param.p = 0.1;
    // The first row is positive (sample_rows), so liblinear's first label is
    // +1 and a warm start needs no sign change.
    if (init && init->size() == static_cast<size_t>(p.dims()) + 1 && p.label(0) > 0) {
        start = *init;
        param.init_sol = start.data();
    }
    if (const char *err = check_parameter(&p.get(), &param))
        fail(AFM_EINVAL, "liblinear: %s", err);
    // The dual solvers permute coordinates with rand(): a fixed seed makes
    // every training run reproducible.
    std::srand(1);
    model *m = train(&p.get(), &param);
    if (!m)
        fail(AFM_ENOMEM, "liblinear: training failed");
    std::vector<double> w(m->w, m->w + p.dims() + 1);
    const bool flip = m->nr_class == 2 && m->label[0] != 1;
    free_and_destroy_model(&m);
    if (flip)
        for (double &v : w)
            v = -v;
    return w;
}

LinearModel scaled_to_raw(const std::vector<double> &w, const std::vector<double> &scale, double bias) {
    Standardizer z;
    z.mu.assign(scale.size(), 0.0);
    z.sigma = scale;
    std::vector<double> ws(w);
    ws.back() *= bias; // the bias feature has value `bias`, not 1
    return z.to_raw(ws);
}

} // namespace learn
} // namespace afm
