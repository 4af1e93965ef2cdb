// The linear model file of afm-train --svmlight (linear_model_io.h).
#include "learn/linear_model_io.h"

#include "common/internal.h"
#include "learn/feature_matrix.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace afm {
namespace learn {

// "afm-linear 1\ndims D\nbias B\nthreshold T\nw W1 ... WD\n"
std::string serialise_linear_model(const MatrixModel &m) {
    std::string out = format("afm-linear 1\ndims %zu\nbias %.17g\nthreshold %.17g\nw", m.w.size(), m.b, m.threshold);
    for (double v : m.w)
        out += format(" %.17g", v);
    out += "\n";
    return out;
}

MatrixModel parse_linear_model(const char *data, size_t len, const std::string &path) {
    std::istringstream in(std::string(data, len));
    std::string key;
    int version = 0;
    MatrixModel m;
    auto bad = [&](const char *what) { fail(AFM_EFORMAT, "%s: %s (an afm-linear model file?)", path.c_str(), what); };
    if (!(in >> key) || key != "afm-linear" || !(in >> version))
        bad("no 'afm-linear VERSION' header");
    if (version != 1)
        fail(AFM_EUNSUPPORTED, "%s: afm-linear version %d; this afm reads version 1", path.c_str(), version);
    long dims = -1;
    if (!(in >> key) || key != "dims" || !(in >> dims) || dims < 1 || dims > kMaxSvmlightDims)
        bad("bad 'dims' line");
    auto number = [&](const char *name) {
        std::string tok;
        if (!(in >> tok))
            bad(format("'%s' missing", name).c_str());
        double v = 0;
        auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
        if (ec != std::errc() || p != tok.data() + tok.size() || !std::isfinite(v))
            bad(format("'%s' is not a finite number", name).c_str());
        return v;
    };
    if (!(in >> key) || key != "bias")
        bad("no 'bias' line");
    m.b = number("bias");
    if (!(in >> key) || key != "threshold")
        bad("no 'threshold' line");
    m.threshold = number("threshold");
    if (!(in >> key) || key != "w")
        bad("no 'w' line");
    m.w.resize(static_cast<size_t>(dims));
    for (double &v : m.w)
        v = number("w");
    if (in >> key)
        bad("text after the weights");
    return m;
}

} // namespace learn
} // namespace afm
