// Bounds-checked reading of a Source: a byte cursor for binary data, a line
// reader for text headers and ASCII bodies, and locale-independent number
// parsing. Every reader goes through these so none can read out of bounds;
// running off the end throws AFM_EFORMAT naming the file and the position.
#ifndef AFM_SRC_IO_CURSOR_H
#define AFM_SRC_IO_CURSOR_H

#include "common/internal.h"
#include "io/cloud_impl.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace afm {
namespace io {

// Byte order of a binary body. PCD is little-endian in practice (PCL writes
// host order and every platform it runs on is little-endian).
enum class Endian { little, big };

inline bool host_is_little() {
    const uint16_t one = 1;
    uint8_t b;
    std::memcpy(&b, &one, 1);
    return b == 1;
}

// Copies n bytes from p into a T, swapping if the data's order differs from
// the host's. memcpy because the data need not be aligned.
template <typename T> T load_scalar(const uint8_t *p, Endian e) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if ((e == Endian::little) != host_is_little())
        for (size_t i = 0; i < sizeof(T) / 2; ++i)
            std::swap(b[i], b[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

template <typename T> void store_scalar(std::string &out, T v, Endian e) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if ((e == Endian::little) != host_is_little())
        for (size_t i = 0; i < sizeof(T) / 2; ++i)
            std::swap(b[i], b[sizeof(T) - 1 - i]);
    out.append(reinterpret_cast<const char *>(b), sizeof(T));
}

// A position in a Source. take() is the only way to get at bytes, and it
// checks the length first.
class Cursor {
  public:
    explicit Cursor(const Source &src, size_t pos = 0) : src_(src), pos_(pos > src.size ? src.size : pos) {}

    size_t pos() const { return pos_; }
    size_t remaining() const { return src_.size - pos_; }
    const Source &source() const { return src_; }

    // Returns a pointer to the next n bytes and advances past them; throws
    // AFM_EFORMAT "NAME: truncated at byte offset P: WHAT needs N bytes, M left".
    const uint8_t *take(size_t n, const char *what) {
        if (n > remaining())
            fail(AFM_EFORMAT, "%s: truncated at byte offset %zu: %s needs %zu bytes, %zu left", src_.name.c_str(),
                 pos_, what, n, remaining());
        const uint8_t *p = src_.data + pos_;
        pos_ += n;
        return p;
    }

    // Skips count items of size bytes each, guarding the multiplication.
    void skip(uint64_t count, size_t size, const char *what) {
        if (size != 0 && count > remaining() / size)
            fail(AFM_EFORMAT, "%s: truncated at byte offset %zu: %s needs %llu x %zu bytes, %zu left",
                 src_.name.c_str(), pos_, what, static_cast<unsigned long long>(count), size, remaining());
        pos_ += static_cast<size_t>(count) * size;
    }

  private:
    const Source &src_;
    size_t pos_;
};

// Reads a text region line by line, counting lines from 1 for messages.
// Lines end at '\n'; a trailing '\r' is dropped (files written on Windows).
class LineReader {
  public:
    explicit LineReader(const Source &src, size_t pos = 0) : src_(src), pos_(pos) {}

    // Stores the next line in `line` and returns true, or returns false at
    // the end of the source.
    bool next(std::string_view &line) {
        if (pos_ >= src_.size)
            return false;
        const char *begin = reinterpret_cast<const char *>(src_.data) + pos_;
        size_t left = src_.size - pos_;
        const void *nl = std::memchr(begin, '\n', left);
        size_t len = nl ? static_cast<size_t>(static_cast<const char *>(nl) - begin) : left;
        pos_ += nl ? len + 1 : len;
        if (len > 0 && begin[len - 1] == '\r')
            --len;
        line = std::string_view(begin, len);
        ++line_no_;
        return true;
    }

    size_t line_no() const { return line_no_; } // of the line last returned
    size_t pos() const { return pos_; }          // byte offset after it

  private:
    const Source &src_;
    size_t pos_;
    size_t line_no_ = 0;
};

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Splits a line at runs of blanks into at most max_tokens+1 tokens (one more
// than needed, so callers can detect extra values). Views point into line.
inline void split(std::string_view line, std::vector<std::string_view> &out, size_t max_tokens = SIZE_MAX) {
    out.clear();
    size_t i = 0, n = line.size();
    while (i < n) {
        while (i < n && is_space(line[i]))
            ++i;
        if (i == n)
            break;
        size_t j = i;
        while (j < n && !is_space(line[j]))
            ++j;
        out.push_back(line.substr(i, j - i));
        if (out.size() > max_tokens)
            return;
        i = j;
    }
}

// Locale-independent number parsing (std::from_chars; strtod would honour
// LC_NUMERIC and read "1,5" in a German locale). The whole token must parse.
inline bool parse_double(std::string_view t, double &v) {
    if (!t.empty() && t[0] == '+')
        t.remove_prefix(1);
    if (t.empty())
        return false;
    auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec == std::errc::result_out_of_range) {
        // Overflow or underflow: from_chars leaves v unset; such a coordinate
        // is useless either way, so report it as non-finite or zero.
        bool neg = t[0] == '-';
        size_t e = t.find_first_of("eE");
        bool tiny = e != std::string_view::npos && e + 1 < t.size() && t[e + 1] == '-';
        v = tiny ? 0.0 : (neg ? -HUGE_VAL : HUGE_VAL);
        return r.ptr == t.data() + t.size();
    }
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

inline bool parse_int(std::string_view t, int64_t &v) {
    if (!t.empty() && t[0] == '+')
        t.remove_prefix(1);
    if (t.empty())
        return false;
    auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

inline bool parse_uint(std::string_view t, uint64_t &v) {
    if (!t.empty() && t[0] == '+')
        t.remove_prefix(1);
    if (t.empty() || t[0] == '-')
        return false;
    auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

// A token for an error message: at most 32 characters, quoted by the caller.
inline std::string excerpt(std::string_view t) {
    std::string s(t.substr(0, 32));
    for (char &c : s)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126)
            c = '?';
    return t.size() > 32 ? s + "..." : s;
}

} // namespace io
} // namespace afm

#endif
