// SVM-light text into a dense matrix (feature_matrix.h). One pass collects
// the sparse entries (the column count is known only at the end), a second
// spreads them into rows. std::from_chars: locale-free and exact.
#include "learn/feature_matrix.h"

#include "common/file_io.h"
#include "common/internal.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace afm {
namespace learn {

uint64_t FeatureMatrix::positives() const {
    uint64_t n = 0;
    for (int8_t v : y)
        n += v > 0;
    return n;
}

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The text of a token for an error message, at most 24 characters.
std::string token(const char *p, const char *end) {
    const char *e = p;
    while (e < end && !is_space(*e) && e - p < 24)
        ++e;
    return std::string(p, e);
}

} // namespace

FeatureMatrix parse_svmlight(const char *text, size_t len, const std::string &name, int dims,
                             uint64_t max_cells) {
    if (dims < 0 || dims > kMaxSvmlightDims)
        fail(AFM_EINVAL, "%s: dims must be 0..%d, got %d", name.c_str(), kMaxSvmlightDims, dims);
    std::vector<uint64_t> start; // per row, its first entry
    std::vector<uint32_t> index;
    std::vector<float> value;
    std::vector<int8_t> labels;
    int max_index = 0;
    const char *p = text, *end = text + len;
    for (uint64_t line = 1; p < end; ++line) {
        const char *eol = static_cast<const char *>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
        if (!eol)
            eol = end;
        const char *q = p;
        const char *hash = static_cast<const char *>(std::memchr(p, '#', static_cast<size_t>(eol - p)));
        const char *stop = hash ? hash : eol;
        while (q < stop && is_space(*q))
            ++q;
        if (q == stop) { // blank or comment
            p = eol + (eol < end);
            continue;
        }
        auto bad = [&](const char *at, const char *what) {
            fail(AFM_EFORMAT, "%s:%llu: %s, found '%s'", name.c_str(), static_cast<unsigned long long>(line),
                 what, token(at, stop).c_str());
        };
        int label = 0;
        const char *l = q;
        if (*l == '+')
            ++l;
        auto [lp, lec] = std::from_chars(l, stop, label);
        if (lec != std::errc() || (label != 1 && label != -1) || (lp < stop && !is_space(*lp)))
            bad(q, "expected a label +1 or -1");
        q = lp;
        start.push_back(index.size());
        labels.push_back(static_cast<int8_t>(label));
        int last = 0;
        for (;;) {
            while (q < stop && is_space(*q))
                ++q;
            if (q == stop)
                break;
            int idx = 0;
            auto [ip, iec] = std::from_chars(q, stop, idx);
            if (iec != std::errc() || ip == stop || *ip != ':')
                bad(q, "expected INDEX:VALUE");
            if (idx <= last)
                bad(q, idx < 1 ? "feature indices start at 1" : "feature indices must be ascending");
            if (idx > kMaxSvmlightDims || (dims > 0 && idx > dims))
                bad(q, dims > 0 ? "feature index beyond the model's features" : "feature index too large");
            float v = 0;
            auto [vp, vec] = std::from_chars(ip + 1, stop, v);
            if (vec == std::errc::result_out_of_range)
                bad(ip + 1, "value out of the range of a float");
            if (vec != std::errc() || (vp < stop && !is_space(*vp)) || !std::isfinite(v))
                bad(ip + 1, "expected a finite number after ':'");
            index.push_back(static_cast<uint32_t>(idx - 1));
            value.push_back(v);
            last = idx;
            q = vp;
        }
        max_index = std::max(max_index, last);
        p = eol + (eol < end);
    }
    if (labels.empty())
        fail(AFM_EEMPTY, "%s: no examples", name.c_str());
    FeatureMatrix m;
    m.rows = labels.size();
    m.dims = dims > 0 ? dims : std::max(1, max_index);
    if (m.rows > max_cells / static_cast<uint64_t>(m.dims))
        fail(AFM_ERANGE, "%s: %llu rows of %d features is more than %llu values", name.c_str(),
             static_cast<unsigned long long>(m.rows), m.dims, static_cast<unsigned long long>(max_cells));
    m.x.assign(m.rows * static_cast<uint64_t>(m.dims), 0.0f);
    start.push_back(index.size());
    for (uint64_t r = 0; r < m.rows; ++r)
        for (uint64_t e = start[r]; e < start[r + 1]; ++e)
            m.x[r * static_cast<uint64_t>(m.dims) + index[e]] = value[e];
    m.y = std::move(labels);
    return m;
}

FeatureMatrix read_svmlight(const std::string &path, int dims) {
    const std::string text = io::read_file(path);
    return parse_svmlight(text.data(), text.size(), path, dims);
}

} // namespace learn
} // namespace afm
