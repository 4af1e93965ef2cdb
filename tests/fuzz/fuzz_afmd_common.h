// What the afmd harnesses (fuzz_afmd_*.cpp) share: afmd's receive path for
// one buffer (afm_lcm_check, then the generated C++ decoder) with the
// invariants a checked buffer must keep, and the record format of an input.
//
// An input holds up to kMaxRecords records separated by kDelim, so that one
// input can be a sequence of messages sent to one daemon (a plan request,
// then a detection that replans it; two scans into one world) while every
// input starts from a fresh state and reproduces alone. A delimiter, not a
// length prefix, so that a mutation inside one record leaves the others
// intact.
#ifndef AFM_TESTS_FUZZ_AFMD_COMMON_H
#define AFM_TESTS_FUZZ_AFMD_COMMON_H

#include <lcmtypes/afm.h>
#include <lcmtypes/afm.hpp>
#include <lcmtypes/afm_check.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace afmd_fuzz {

// Not ASCII, so that no string of a seed holds it by chance.
constexpr uint8_t kDelim[4] = {0xa7, 0xf3, 0xd0, 0x0d};
constexpr size_t kMaxRecords = 32;

struct Record {
    const uint8_t *data;
    size_t size;
};

inline std::vector<Record> split(const uint8_t *data, size_t size, size_t max_records = kMaxRecords) {
    std::vector<Record> out;
    size_t start = 0;
    while (out.size() < max_records) {
        const void *hit = size - start >= sizeof kDelim ? memmem(data + start, size - start, kDelim, sizeof kDelim)
                                                        : nullptr;
        const size_t end = hit ? static_cast<size_t>(static_cast<const uint8_t *>(hit) - data) : size;
        out.push_back({data + start, end - start});
        if (!hit)
            break;
        start = end + sizeof kDelim;
    }
    return out;
}

// Appends a record to an input being built (seeds).
inline void append(std::vector<uint8_t> &input, const std::vector<uint8_t> &record) {
    if (!input.empty())
        input.insert(input.end(), kDelim, kDelim + sizeof kDelim);
    input.insert(input.end(), record.begin(), record.end());
}

[[noreturn]] inline void die(const char *what, const std::string &detail = "") {
    std::fprintf(stderr, "fuzz_afmd: invariant broken: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
    std::abort();
}

template <class M> std::vector<uint8_t> encode(const M &m) {
    std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
    if (m.encode(b.data(), 0, static_cast<int>(b.size())) != static_cast<int>(b.size()))
        die("the C++ encoder refused a message");
    return b;
}

// The C binding of each type, for the C decoder's half of the check.
template <class M> struct CBinding;
#define AFMD_FUZZ_C_BINDING(T)                                                                                        \
    template <> struct CBinding<afm::T> {                                                                              \
        using C = afm_##T;                                                                                             \
        static int decode(const void *b, int n, C *m) { return afm_##T##_decode(b, 0, n, m); }                         \
        static int size(const C *m) { return afm_##T##_encoded_size(m); }                                              \
        static int encode(void *b, int n, const C *m) { return afm_##T##_encode(b, 0, n, m); }                         \
        static void cleanup(C *m) { afm_##T##_decode_cleanup(m); }                                                     \
        static C *copy(const C *m) { return afm_##T##_copy(m); }                                                       \
        static void destroy(C *m) { afm_##T##_destroy(m); }                                                            \
    };
AFMD_FUZZ_C_BINDING(scan_t)
AFMD_FUZZ_C_BINDING(affordance_grid_t)
AFMD_FUZZ_C_BINDING(skeleton_map_t)
AFMD_FUZZ_C_BINDING(plan_request_t)
AFMD_FUZZ_C_BINDING(plan_reply_t)
AFMD_FUZZ_C_BINDING(search_request_t)
AFMD_FUZZ_C_BINDING(search_reply_t)
AFMD_FUZZ_C_BINDING(human_detection_t)
AFMD_FUZZ_C_BINDING(status_t)
AFMD_FUZZ_C_BINDING(obstacle_grid_t)
#undef AFMD_FUZZ_C_BINDING

// afmd's Daemon::decode for one received buffer: afm_lcm_check, then the
// C++ decoder. False when the check refuses it (afmd counts it rejected).
// A buffer the check passes must decode (decode() >= 0), take every byte,
// and be exactly one encoding: re-encoding what the C++ and the C decoders
// made gives back the same bytes, and so does the C binding's copy of it
// (the C decoder's allocations are freed, so LeakSanitizer sees a C decoder
// that leaks on a passed buffer). Empty arrays reach LCM's array primitives
// here in every binding: lcmtypes/lcm_coretypes_safe.h is why they are no
// undefined behaviour.
template <class M> bool receive(const char *type, const uint8_t *data, size_t size, M &out) {
    char why[200];
    if (afm_lcm_check(type, data, size, why, sizeof why) != 0) {
        if (why[0] == '\0')
            die("afm_lcm_check refused without a reason", type);
        return false;
    }
    const int n = static_cast<int>(size);
    const int used = out.decode(data, 0, n);
    if (used < 0)
        die("afm_lcm_check passed a buffer the C++ decoder refuses", type);
    if (used != n)
        die("afm_lcm_check passed a buffer with bytes the C++ decoder leaves", type);
    if (out.getEncodedSize() != n || encode(out) != std::vector<uint8_t>(data, data + size))
        die("a checked buffer does not re-encode to itself (C++)", type);

    using B = CBinding<M>;
    typename B::C c;
    std::memset(&c, 0, sizeof c);
    if (B::decode(data, n, &c) != n)
        die("afm_lcm_check passed a buffer the C decoder refuses", type);
    std::vector<uint8_t> again(static_cast<size_t>(B::size(&c)));
    if (static_cast<int>(again.size()) != n || B::encode(again.data(), n, &c) != n ||
        std::memcmp(again.data(), data, size) != 0)
        die("a checked buffer does not re-encode to itself (C)", type);
    typename B::C *dup = B::copy(&c);
    if (!dup || B::size(dup) != n || B::encode(again.data(), n, dup) != n || std::memcmp(again.data(), data, size) != 0)
        die("the C binding's copy of a checked buffer does not encode to it", type);
    B::destroy(dup);
    B::cleanup(&c);
    return true;
}

// What afmd publishes must pass what afmd (and afmctl) check on receipt.
template <class M> void check_outgoing(const char *type, const M &m) {
    const std::vector<uint8_t> b = encode(m);
    char why[200];
    if (afm_lcm_check(type, b.data(), b.size(), why, sizeof why) != 0)
        die("afmd would publish a message its own check refuses", std::string(type) + ": " + why);
    M back;
    if (back.decode(b.data(), 0, static_cast<int>(b.size())) != static_cast<int>(b.size()))
        die("afmd would publish a message that does not decode", type);
}

// Writes bytes to dir/name (seed generation).
inline void write_seed(const std::string &dir, const std::string &name, const std::vector<uint8_t> &bytes) {
    const std::string path = dir + "/" + name;
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
        std::fprintf(stderr, "fuzz_afmd: cannot write %s\n", path.c_str());
        std::exit(1);
    }
    std::printf("fuzz_afmd: wrote %s (%zu bytes)\n", path.c_str(), bytes.size());
}

} // namespace afmd_fuzz

#endif
