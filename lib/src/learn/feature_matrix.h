// A dense feature matrix with ±1 labels: the data of afm_matrix_t
// (afm/learn.h), read from SVM-light text (Joachims' format, also
// liblinear's and SVM^perf's):
//     <label> <index>:<value> <index>:<value> ... [# comment]
// label +1/-1 (also 1), indices 1-based and ascending, missing features 0.
// Blank lines and lines starting with '#' are skipped. Anything else is an
// error naming the line and what was wrong; nothing is guessed.
#ifndef AFM_SRC_LEARN_FEATURE_MATRIX_H
#define AFM_SRC_LEARN_FEATURE_MATRIX_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace afm {
namespace learn {

struct FeatureMatrix {
    uint64_t rows = 0;
    int dims = 0;
    std::vector<float> x; // rows × dims, row-major
    std::vector<int8_t> y; // +1 / −1
    const float *row(uint64_t i) const { return x.data() + i * static_cast<uint64_t>(dims); }
    uint64_t positives() const;
};

// The largest feature index SVM-light text may use (dense rows are kept).
constexpr int kMaxSvmlightDims = 1 << 20;

// Parses SVM-light text; name names it in errors. dims > 0: the matrix has
// that many columns and a larger index is an error (a test file for a
// model); 0: as many as the largest index. Throws Error(AFM_EFORMAT)
// naming name:line, AFM_EEMPTY for no rows, AFM_ERANGE beyond max_cells
// rows × dims.
FeatureMatrix parse_svmlight(const char *text, size_t len, const std::string &name, int dims = 0,
                             uint64_t max_cells = uint64_t(1) << 31);

// Reads and parses a file (AFM_EIO when it cannot be read).
FeatureMatrix read_svmlight(const std::string &path, int dims = 0);

} // namespace learn
} // namespace afm

#endif
