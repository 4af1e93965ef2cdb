// The linear model file (docs/formats.md, "Linear models"): text,
//     afm-linear 1
//     dims D
//     bias B
//     threshold T
//     w W1 ... WD
// numbers with 17 significant digits, so a model reads back bit for bit.
#ifndef AFM_SRC_LEARN_LINEAR_MODEL_IO_H
#define AFM_SRC_LEARN_LINEAR_MODEL_IO_H

#include "learn/ssvm_matrix.h"

#include <string>

namespace afm {
namespace learn {

std::string serialise_linear_model(const MatrixModel &m);

// Throws Error(AFM_EFORMAT / AFM_EUNSUPPORTED) naming path and what was wrong.
MatrixModel parse_linear_model(const char *data, size_t len, const std::string &path);

} // namespace learn
} // namespace afm

#endif
