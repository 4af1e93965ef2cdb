// libFuzzer harness for the S-SVM's inputs: SVM-light text
// (learn/feature_matrix.h) and the linear model file
// (learn/linear_model_io.h), each fed the whole input. A parsed matrix
// must hold finite values and ±1 labels; a small one with both classes is
// trained for a few iterations (the argmax, the QP and the certificate on
// arbitrary data) and its model must read back bit for bit.
#include "common/internal.h"
#include "learn/feature_matrix.h"
#include "learn/linear_model_io.h"
#include "learn/ssvm_matrix.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>

using namespace afm::learn;

namespace {

void check_matrix(const char *text, size_t size) {
    FeatureMatrix m;
    try {
        m = parse_svmlight(text, size, "fuzz", 0, uint64_t(1) << 20);
    } catch (const afm::Error &) {
        return;
    }
    if (m.rows == 0 || m.dims < 1 || m.x.size() != m.rows * static_cast<uint64_t>(m.dims) || m.y.size() != m.rows)
        std::abort();
    for (float v : m.x)
        if (!std::isfinite(v))
            std::abort();
    for (int8_t v : m.y)
        if (v != 1 && v != -1)
            std::abort();
    const uint64_t p = m.positives();
    if (p == 0 || p == m.rows || m.rows > 64 || m.dims > 8)
        return;
    MatrixSsvmParams sp;
    sp.c = 100;
    sp.max_iterations = 6;
    sp.nthreads = 1;
    const MatrixSsvmResult r = train_matrix_ssvm(m, sp);
    if (r.history.empty())
        std::abort();
    for (const MatrixSsvmIteration &it : r.history)
        if (!(it.primal >= 0) || !std::isfinite(it.primal))
            std::abort();
    const std::string file = serialise_linear_model(r.model);
    const MatrixModel back = parse_linear_model(file.data(), file.size(), "fuzz");
    if (back.w != r.model.w || back.b != r.model.b)
        std::abort();
}

void check_model(const char *text, size_t size) {
    try {
        const MatrixModel m = parse_linear_model(text, size, "fuzz");
        for (double v : m.w)
            if (!std::isfinite(v))
                std::abort();
        if (!std::isfinite(m.b) || !std::isfinite(m.threshold) || m.w.empty())
            std::abort();
    } catch (const afm::Error &) {
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *text = reinterpret_cast<const char *>(data);
    check_matrix(text, size);
    check_model(text, size);
    return 0;
}
