// Locale-independent, round-trip exact number formatting for the ASCII
// writers (printf would follow LC_NUMERIC and could write "1,5").
#ifndef AFM_SRC_IO_TEXT_FORMAT_H
#define AFM_SRC_IO_TEXT_FORMAT_H

#include <charconv>
#include <string>

namespace afm {
namespace io {

// Appends the shortest decimal form that reads back as exactly v.
inline void append_float(std::string &out, float v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

inline void append_double(std::string &out, double v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

} // namespace io
} // namespace afm

#endif
