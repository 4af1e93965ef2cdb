// The S-SVM on a feature matrix (learn/ssvm_matrix.h) and its C API: the
// trained model against the optimum of the full QP over every labelling on
// small problems, the monotone dual, thread-count invariance, and the
// SVM-light parser's errors.
#include "afm/learn.h"
#include "learn/f1_argmax.h"
#include "learn/feature_matrix.h"
#include "learn/qp.h"
#include "learn/ssvm_matrix.h"

#include "common/internal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <unistd.h>

using namespace afm::learn;

namespace {

FeatureMatrix gaussian(uint64_t n, int d, uint64_t positives, double sep, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g(0, 1);
    FeatureMatrix m;
    m.rows = n;
    m.dims = d;
    m.x.resize(n * static_cast<uint64_t>(d));
    m.y.resize(n);
    for (uint64_t i = 0; i < n; ++i) {
        m.y[i] = i % (n / positives) == 0 ? 1 : -1;
        for (int j = 0; j < d; ++j)
            m.x[i * d + j] = g(rng) * (j == 1 ? 3.0f : 1.0f) + (m.y[i] > 0 && j < 2 ? static_cast<float>(sep) : 0.0f) +
                             (j == 0 ? 5.0f : 0.0f); // an offset and a scale: standardisation matters
    }
    return m;
}

// min ½‖w‖² + C ξ over the constraints of every one of the 2^n labellings,
// in the standardised space of ssvm_matrix.h, solved as one QP.
double full_qp_optimum(const FeatureMatrix &m, double c, double bias) {
    const int d = m.dims;
    const uint64_t n = m.rows;
    std::vector<double> mu(d, 0), inv(d, 0);
    for (int j = 0; j < d; ++j) {
        double s = 0, sq = 0;
        for (uint64_t i = 0; i < n; ++i) {
            s += m.row(i)[j];
            sq += static_cast<double>(m.row(i)[j]) * m.row(i)[j];
        }
        mu[j] = s / n;
        inv[j] = 1.0 / std::sqrt(sq / n - mu[j] * mu[j]);
    }
    size_t p = 0;
    for (int8_t v : m.y)
        p += v > 0;
    const uint64_t k = uint64_t(1) << n;
    Eigen::MatrixXd g(k, d + 1);
    Eigen::VectorXd delta(k);
    for (uint64_t mask = 0; mask < k; ++mask) {
        size_t tp = 0, fp = 0;
        Eigen::VectorXd row = Eigen::VectorXd::Zero(d + 1);
        for (uint64_t i = 0; i < n; ++i) {
            const int ybar = mask >> i & 1 ? 1 : -1;
            tp += ybar > 0 && m.y[i] > 0;
            fp += ybar > 0 && m.y[i] < 0;
            const double f = 50.0 / static_cast<double>(n) * (m.y[i] - ybar);
            for (int j = 0; j < d; ++j)
                row[j] += f * (m.row(i)[j] - mu[j]) * inv[j];
            row[d] += f * bias;
        }
        g.row(static_cast<Eigen::Index>(mask)) = row;
        delta[static_cast<Eigen::Index>(mask)] = 100.0 * (1.0 - f1_of(tp, fp, p));
    }
    Eigen::VectorXd alpha;
    return solve_dual(g * g.transpose(), delta, c, alpha);
}

} // namespace

TEST(MatrixSsvm, ReachesTheOptimumOfTheQpOverEveryLabelling) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
        const FeatureMatrix m = gaussian(8, 2, 3, 1.0 + seed * 0.3, seed);
        for (double c : {0.1, 10.0, 1000.0}) {
            MatrixSsvmParams p;
            p.c = c;
            p.epsilon = 1e-6;
            const MatrixSsvmResult r = train_matrix_ssvm(m, p);
            ASSERT_TRUE(r.converged) << seed << " " << c;
            const double optimum = full_qp_optimum(m, c, p.bias);
            const MatrixSsvmIteration &last = r.history.back();
            EXPECT_GE(last.primal, optimum - 1e-7 * (1 + optimum)) << seed << " " << c;
            EXPECT_LE(last.primal - optimum, c * p.epsilon + 1e-7 * (1 + optimum)) << seed << " " << c;
            EXPECT_LE(last.dual, optimum + 1e-7 * (1 + optimum)) << seed << " " << c; // a lower bound
        }
    }
}

TEST(MatrixSsvm, TheDualBoundRisesAndTheGapCertifiesTheModel) {
    const FeatureMatrix m = gaussian(4000, 5, 40, 2.5, 9);
    MatrixSsvmParams p;
    p.c = 100;
    const MatrixSsvmResult r = train_matrix_ssvm(m, p);
    ASSERT_TRUE(r.converged);
    ASSERT_GT(r.history.size(), 3u);
    for (size_t i = 2; i < r.history.size(); ++i)
        EXPECT_GE(r.history[i].dual, r.history[i - 1].dual - 1e-9 * std::abs(r.history[i].dual)) << i;
    for (const MatrixSsvmIteration &it : r.history) {
        if (std::isfinite(it.dual)) {
            EXPECT_GE(it.primal, it.dual - 1e-9 * std::abs(it.dual)) << it.iteration; // weak duality
        }
    }
    EXPECT_LE(r.history.back().gap, p.c * p.epsilon);
    // It learned: F1 far above predicting everything positive (0.02).
    const std::vector<float> s = score_rows(m, r.model, 0);
    EXPECT_GT(count_at(s, m.y, 0).f1(), 0.3);
}

TEST(MatrixSsvm, ThreadCountDoesNotChangeABit) {
    const FeatureMatrix m = gaussian(30000, 6, 30, 2.0, 4);
    MatrixSsvmParams p;
    p.c = 1000;
    p.nthreads = 1;
    const MatrixSsvmResult one = train_matrix_ssvm(m, p);
    p.nthreads = 3;
    const MatrixSsvmResult three = train_matrix_ssvm(m, p);
    ASSERT_EQ(one.history.size(), three.history.size());
    EXPECT_EQ(one.model.w, three.model.w);
    EXPECT_EQ(one.model.b, three.model.b);
}

TEST(MatrixSsvm, RefusesBadParametersAndOneClass) {
    FeatureMatrix m = gaussian(100, 2, 10, 1, 1);
    MatrixSsvmParams p;
    p.c = -1;
    EXPECT_THROW(train_matrix_ssvm(m, p), afm::Error);
    p = MatrixSsvmParams{};
    p.epsilon = 0;
    EXPECT_THROW(train_matrix_ssvm(m, p), afm::Error);
    for (int8_t &v : m.y)
        v = -1;
    EXPECT_THROW(train_matrix_ssvm(m, MatrixSsvmParams{}), afm::Error);
}

TEST(MatrixSsvm, BestThresholdIsTheF1BestCut) {
    const std::vector<float> s = {0.9f, 0.8f, 0.8f, 0.5f, 0.1f, -0.2f};
    const std::vector<int8_t> y = {1, -1, 1, 1, -1, -1};
    double f1 = 0;
    const double t = best_threshold(s, y, &f1);
    // Top 4 (three positives, one negative): F1 = 6/7, the best cut.
    EXPECT_NEAR(f1, 6.0 / 7.0, 1e-12);
    EXPECT_EQ(count_at(s, y, t).tp, 3u);
    EXPECT_EQ(count_at(s, y, t).fp, 1u);
    EXPECT_NEAR(count_at(s, y, t).f1(), f1, 1e-12);
}

TEST(Svmlight, ParsesLabelsIndicesCommentsAndBlankLines) {
    const std::string text = "# a header\n+1 1:0.5 3:-2 # info\n\n-1 2:1e-3\n1 1:4 2:5 3:6\n";
    const FeatureMatrix m = parse_svmlight(text.data(), text.size(), "t");
    ASSERT_EQ(m.rows, 3u);
    ASSERT_EQ(m.dims, 3);
    EXPECT_EQ(m.y, (std::vector<int8_t>{1, -1, 1}));
    EXPECT_EQ(m.x, (std::vector<float>{0.5f, 0, -2, 0, 1e-3f, 0, 4, 5, 6}));
    EXPECT_EQ(m.positives(), 2u);
    const FeatureMatrix wide = parse_svmlight(text.data(), text.size(), "t", 5);
    EXPECT_EQ(wide.dims, 5);
}

TEST(Svmlight, NamesTheLineAndWhatWasWrong) {
    const std::pair<const char *, const char *> cases[] = {
        {"+1 1:1\n0 1:2\n", "t:2: expected a label +1 or -1, found '0'"},
        {"+1 2:1 1:2\n", "t:1: feature indices must be ascending, found '1:2'"},
        {"+1 0:1\n", "t:1: feature indices start at 1"},
        {"+1 1:nan\n", "t:1: expected a finite number after ':'"},
        {"+1 1:1e99\n", "t:1: value out of the range of a float"},
        {"+1 1 2\n", "t:1: expected INDEX:VALUE"},
        {"+1 1:2x\n", "t:1: expected a finite number"},
        {"+1 qid:3 1:2\n", "t:1: expected INDEX:VALUE, found 'qid:3'"},
        {"-1 4:1\n", "t:1: feature index beyond the model's features"},
        {"# nothing\n\n", "t: no examples"},
    };
    for (const auto &[text, message] : cases) {
        try {
            parse_svmlight(text, std::strlen(text), "t", std::string(text).find("4:1") != std::string::npos ? 3 : 0);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const afm::Error &e) {
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
        }
    }
}

TEST(MatrixApi, TrainsSavesLoadsAndEvaluates) {
    const FeatureMatrix fm = gaussian(5000, 4, 50, 3.0, 2);
    afm_matrix_t *m = afm_matrix_create(fm.rows, fm.dims, fm.x.data(), fm.y.data());
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(afm_matrix_positives(m), 50u);
    afm_ssvm_params_t p;
    afm_ssvm_params_default(&p);
    p.c = 100;
    afm_linear_t *model = nullptr;
    afm_ssvm_report_t report;
    ASSERT_EQ(afm_ssvm_train_matrix(m, &p, &model, &report), AFM_OK) << afm_error_detail();
    EXPECT_EQ(report.converged, 1);
    EXPECT_LE(report.gap, p.c * p.epsilon);
    afm_eval_t e, tuned;
    double t = 0;
    ASSERT_EQ(afm_linear_evaluate(model, m, 0, &e, &t, &tuned), AFM_OK);
    EXPECT_GT(e.f1, 0.5);
    EXPECT_GE(tuned.f1, e.f1 - 1e-12); // tuned on the same rows: never worse
    ASSERT_EQ(afm_linear_set_threshold(model, t), AFM_OK);
    char path[] = "/tmp/afm-linear-XXXXXX";
    const int fd = mkstemp(path);
    ASSERT_GE(fd, 0);
    close(fd);
    ASSERT_EQ(afm_linear_save(model, path), AFM_OK);
    afm_linear_t *back = afm_linear_load(path);
    ASSERT_NE(back, nullptr) << afm_error_detail();
    EXPECT_EQ(afm_linear_dims(back), 4);
    for (int j = 0; j < 4; ++j)
        EXPECT_EQ(afm_linear_weight(back, j), afm_linear_weight(model, j));
    EXPECT_EQ(afm_linear_bias(back), afm_linear_bias(model));
    EXPECT_EQ(afm_linear_threshold(back), t);
    // A matrix of other width is refused, not read past.
    const float x3[3] = {1, 2, 3};
    const int8_t y1[1] = {1};
    afm_matrix_t *narrow = afm_matrix_create(1, 3, x3, y1);
    EXPECT_EQ(afm_linear_evaluate(back, narrow, 0, &e, nullptr, nullptr), AFM_EMISMATCH);
    // A damaged file names itself.
    FILE *f = std::fopen(path, "w");
    std::fputs("afm-linear 1\ndims 2\nbias x\n", f);
    std::fclose(f);
    EXPECT_EQ(afm_linear_load(path), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("'bias' is not a finite number"), std::string::npos);
    unlink(path);
    afm_matrix_destroy(narrow);
    afm_linear_destroy(back);
    afm_linear_destroy(model);
    afm_matrix_destroy(m);
    EXPECT_EQ(afm_matrix_create(1, 1, x3, nullptr), nullptr);
    const int8_t zero[1] = {0};
    EXPECT_EQ(afm_matrix_create(1, 1, x3, zero), nullptr);
}
