// The afm LCM messages (lcmtypes/*.lcm): their fingerprints never change
// (lcmtypes/fingerprints.txt), the C and C++ bindings agree byte for byte,
// decoders refuse truncated and foreign buffers, afm_lcm_check accepts
// exactly what both decoders decode safely, and typed publish and subscribe
// work on LCM's memq:// provider (in-process, no network).
#include <gtest/gtest.h>

#include "lcmtypes_samples.h"

#include <lcm/lcm.h>
#include <lcmtypes/afm.h>
#include <lcmtypes/afm_check.h>

#include <cinttypes>
#include <cstdint>
#include <functional>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

// The C binding of one type, for generic checks.
#define AFM_C_BINDING(T)                                                                                          \
    struct C_##T {                                                                                                \
        using msg = afm_##T;                                                                                      \
        static int decode(const void *b, int n, msg *m) { return afm_##T##_decode(b, 0, n, m); }                  \
        static int encode(void *b, int n, const msg *m) { return afm_##T##_encode(b, 0, n, m); }                  \
        static int size(const msg *m) { return afm_##T##_encoded_size(m); }                                       \
        static void cleanup(msg *m) { afm_##T##_decode_cleanup(m); }                                              \
        static msg *copy(const msg *m) { return afm_##T##_copy(m); }                                              \
        static void destroy(msg *m) { afm_##T##_destroy(m); }                                                     \
    }
AFM_C_BINDING(scan_t);
AFM_C_BINDING(affordance_grid_t);
AFM_C_BINDING(skeleton_map_t);
AFM_C_BINDING(plan_request_t);
AFM_C_BINDING(plan_reply_t);
AFM_C_BINDING(search_request_t);
AFM_C_BINDING(search_reply_t);
AFM_C_BINDING(human_detection_t);
AFM_C_BINDING(status_t);
AFM_C_BINDING(obstacle_grid_t);
#undef AFM_C_BINDING

// Decodes wire with the C binding and re-encodes it: the bytes must come
// back identical.
template <class C> void expect_c_round_trip(const std::vector<uint8_t> &wire, const std::string &type) {
    typename C::msg m;
    std::memset(&m, 0, sizeof m);
    ASSERT_EQ(C::decode(wire.data(), int(wire.size()), &m), int(wire.size())) << type;
    ASSERT_EQ(C::size(&m), int(wire.size())) << type;
    std::vector<uint8_t> again(wire.size());
    EXPECT_EQ(C::encode(again.data(), int(again.size()), &m), int(again.size())) << type;
    EXPECT_EQ(again, wire) << type << ": C re-encoding differs from C++";
    C::cleanup(&m);
    // No truncated buffers here: lcm-gen 1.3.1's C decoders leak what they
    // allocated before they fail (see lcmtypes/README.md, "Receiving").
}

template <class T> void expect_cpp_round_trip(const std::vector<uint8_t> &wire, const std::string &type) {
    T m;
    ASSERT_EQ(m.decode(wire.data(), 0, int(wire.size())), int(wire.size())) << type;
    std::vector<uint8_t> again;
    ASSERT_TRUE(afm_samples::encode(m, again)) << type;
    EXPECT_EQ(again, wire) << type;
    for (size_t n = 0; n < wire.size(); n += (n < 64 ? 1 : 7)) {
        T t;
        EXPECT_LT(t.decode(wire.data(), 0, int(n)), 0) << type << ": C++ decoder accepted a " << n << "-byte prefix";
    }
}

std::map<std::string, std::vector<uint8_t>> encoded_samples() {
    std::map<std::string, std::vector<uint8_t>> out;
    EXPECT_TRUE(afm_samples::for_each_encoded([&](const std::string &type, const std::vector<uint8_t> &b) {
        out[type] = b;
        return true;
    }));
    return out;
}

} // namespace

// Every .lcm file has a sample, and the samples cover nothing else.
TEST(LcmTypes, SamplesCoverEveryFile) {
    std::set<std::string> files;
    DIR *d = opendir("lcmtypes");
    ASSERT_NE(d, nullptr) << "run from the repository root (tests/run does)";
    while (struct dirent *e = readdir(d)) {
        std::string n = e->d_name;
        if (n.size() > 4 && n.compare(n.size() - 4, 4, ".lcm") == 0)
            files.insert("afm." + n.substr(0, n.size() - 4));
    }
    closedir(d);
    const std::set<std::string> sampled(afm_samples::types().begin(), afm_samples::types().end());
    EXPECT_EQ(files, sampled) << "add the new type to tests/lcm/lcmtypes_samples.h";
}

// Once logged, a type never changes: its fingerprint is pinned. A new type
// gets a new line (afm-lcmtypes-samples --fingerprints prints them); an old
// line is never edited.
TEST(LcmTypes, FingerprintsArePinned) {
    std::ifstream in("lcmtypes/fingerprints.txt");
    ASSERT_TRUE(in.good()) << "lcmtypes/fingerprints.txt not found; run from the repository root";
    std::map<std::string, uint64_t> pinned;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream ss(line);
        std::string type, hex;
        ASSERT_TRUE(static_cast<bool>(ss >> type >> hex)) << "bad line: " << line;
        pinned[type] = std::stoull(hex, nullptr, 16);
    }
    const auto fp = afm_samples::fingerprints();
    for (size_t i = 0; i < fp.size(); ++i) {
        const std::string &type = afm_samples::types()[i];
        char actual[64];
        std::snprintf(actual, sizeof actual, "%s 0x%016" PRIx64, type.c_str(), uint64_t(fp[i]));
        auto it = pinned.find(type);
        if (it == pinned.end()) {
            ADD_FAILURE() << type << " has no pinned fingerprint; add the line: " << actual;
            continue;
        }
        EXPECT_EQ(it->second, uint64_t(fp[i]))
            << type << " changed on the wire (now " << actual
            << "). A logged type is never changed: revert it and add a new type instead.";
    }
    EXPECT_EQ(pinned.size(), fp.size()) << "fingerprints.txt lists a type that no longer exists";
}

TEST(LcmTypes, CAndCppAgree) {
    const auto s = encoded_samples();
    ASSERT_EQ(s.size(), afm_samples::types().size());
    expect_c_round_trip<C_scan_t>(s.at("afm.scan_t"), "scan_t");
    expect_c_round_trip<C_affordance_grid_t>(s.at("afm.affordance_grid_t"), "affordance_grid_t");
    expect_c_round_trip<C_skeleton_map_t>(s.at("afm.skeleton_map_t"), "skeleton_map_t");
    expect_c_round_trip<C_plan_request_t>(s.at("afm.plan_request_t"), "plan_request_t");
    expect_c_round_trip<C_plan_reply_t>(s.at("afm.plan_reply_t"), "plan_reply_t");
    expect_c_round_trip<C_search_request_t>(s.at("afm.search_request_t"), "search_request_t");
    expect_c_round_trip<C_search_reply_t>(s.at("afm.search_reply_t"), "search_reply_t");
    expect_c_round_trip<C_human_detection_t>(s.at("afm.human_detection_t"), "human_detection_t");
    expect_c_round_trip<C_status_t>(s.at("afm.status_t"), "status_t");
    expect_c_round_trip<C_obstacle_grid_t>(s.at("afm.obstacle_grid_t"), "obstacle_grid_t");

    expect_cpp_round_trip<afm::scan_t>(s.at("afm.scan_t"), "scan_t");
    expect_cpp_round_trip<afm::affordance_grid_t>(s.at("afm.affordance_grid_t"), "affordance_grid_t");
    expect_cpp_round_trip<afm::skeleton_map_t>(s.at("afm.skeleton_map_t"), "skeleton_map_t");
    expect_cpp_round_trip<afm::plan_request_t>(s.at("afm.plan_request_t"), "plan_request_t");
    expect_cpp_round_trip<afm::plan_reply_t>(s.at("afm.plan_reply_t"), "plan_reply_t");
    expect_cpp_round_trip<afm::search_request_t>(s.at("afm.search_request_t"), "search_request_t");
    expect_cpp_round_trip<afm::search_reply_t>(s.at("afm.search_reply_t"), "search_reply_t");
    expect_cpp_round_trip<afm::human_detection_t>(s.at("afm.human_detection_t"), "human_detection_t");
    expect_cpp_round_trip<afm::status_t>(s.at("afm.status_t"), "status_t");
    expect_cpp_round_trip<afm::obstacle_grid_t>(s.at("afm.obstacle_grid_t"), "obstacle_grid_t");
}

namespace {

// A message with every array empty (C++'s default: counts 0, strings ""),
// encoded by C++, decoded, copied and encoded again by C. lcm-gen's C code
// hands LCM's array primitives a NULL pointer for an empty array; under
// SAN=1 UBSan fails this unless lcmtypes/lcm_coretypes_safe.h keeps NULL
// from memcpy (issue #21).
template <class C, class T> void expect_empty_arrays_through_c(const T &cpp, const std::string &type) {
    std::vector<uint8_t> wire;
    ASSERT_TRUE(afm_samples::encode(cpp, wire)) << type;
    typename C::msg m;
    std::memset(&m, 0, sizeof m);
    ASSERT_EQ(C::decode(wire.data(), int(wire.size()), &m), int(wire.size())) << type;
    typename C::msg *dup = C::copy(&m);
    ASSERT_NE(dup, nullptr) << type;
    for (const typename C::msg *x : {static_cast<const typename C::msg *>(&m), static_cast<const typename C::msg *>(dup)}) {
        std::vector<uint8_t> again(wire.size());
        ASSERT_EQ(C::size(x), int(wire.size())) << type;
        EXPECT_EQ(C::encode(again.data(), int(again.size()), x), int(again.size())) << type;
        EXPECT_EQ(again, wire) << type;
    }
    C::destroy(dup);
    C::cleanup(&m);
}

} // namespace

TEST(LcmTypes, EmptyArraysThroughTheCBinding) {
    expect_empty_arrays_through_c<C_scan_t>(afm::scan_t(), "scan_t");
    expect_empty_arrays_through_c<C_affordance_grid_t>(afm::affordance_grid_t(), "affordance_grid_t");
    expect_empty_arrays_through_c<C_skeleton_map_t>(afm::skeleton_map_t(), "skeleton_map_t");
    expect_empty_arrays_through_c<C_plan_request_t>(afm::plan_request_t(), "plan_request_t");
    expect_empty_arrays_through_c<C_plan_reply_t>(afm::plan_reply_t(), "plan_reply_t");
    expect_empty_arrays_through_c<C_search_request_t>(afm::search_request_t(), "search_request_t");
    expect_empty_arrays_through_c<C_search_reply_t>(afm::search_reply_t(), "search_reply_t");
    expect_empty_arrays_through_c<C_human_detection_t>(afm::human_detection_t(), "human_detection_t");
    expect_empty_arrays_through_c<C_status_t>(afm::status_t(), "status_t");
    expect_empty_arrays_through_c<C_obstacle_grid_t>(afm::obstacle_grid_t(), "obstacle_grid_t");
    // Rows that are empty: int8_t cells[ny][nx] with ny 3, nx 0.
    afm::obstacle_grid_t rows = afm::obstacle_grid_t();
    rows.ny = 3;
    rows.cells.assign(3, {});
    expect_empty_arrays_through_c<C_obstacle_grid_t>(rows, "obstacle_grid_t with empty rows");
    afm::affordance_grid_t grid_rows = afm::affordance_grid_t();
    grid_rows.ny = 2;
    grid_rows.likelihood.assign(2, {});
    grid_rows.theta.assign(2, {});
    expect_empty_arrays_through_c<C_affordance_grid_t>(grid_rows, "affordance_grid_t with empty rows");
}

// The grid's [ny][nx] layout reaches C as rows of constant y.
TEST(LcmTypes, GridLayoutInC) {
    const auto wire = encoded_samples().at("afm.affordance_grid_t");
    afm_affordance_grid_t g;
    ASSERT_EQ(afm_affordance_grid_t_decode(wire.data(), 0, int(wire.size()), &g), int(wire.size()));
    EXPECT_EQ(g.ny, 3);
    EXPECT_EQ(g.nx, 4);
    EXPECT_EQ(g.likelihood[0][0], AFM_AFFORDANCE_GRID_T_LIKELIHOOD_NONE);
    EXPECT_EQ(g.likelihood[2][3], 2003); // iy = 2, ix = 3
    EXPECT_EQ(g.theta[1][3], 301);
    EXPECT_STREQ(g.affordance, "sitting-working");
    afm_affordance_grid_t_decode_cleanup(&g);
}

// A buffer of another type is refused by its fingerprint.
TEST(LcmTypes, ForeignFingerprintRefused) {
    const auto s = encoded_samples();
    afm::plan_request_t req;
    const auto &reply = s.at("afm.plan_reply_t");
    EXPECT_LT(req.decode(reply.data(), 0, int(reply.size())), 0);
    afm_plan_request_t c;
    EXPECT_LT(afm_plan_request_t_decode(reply.data(), 0, int(reply.size()), &c), 0);
}

// Status codes mean the same in every reply type.
TEST(LcmTypes, SharedStatusCodes) {
    using P = afm::plan_reply_t;
    using S = afm::search_reply_t;
    EXPECT_EQ(int(P::STATUS_OK), 0);
    EXPECT_EQ(int(S::STATUS_OK), int(P::STATUS_OK));
    EXPECT_EQ(int(S::STATUS_BAD_REQUEST), int(P::STATUS_BAD_REQUEST));
    EXPECT_EQ(int(S::STATUS_UNKNOWN_AFFORDANCE), int(P::STATUS_UNKNOWN_AFFORDANCE));
    EXPECT_EQ(int(S::STATUS_START_OUTSIDE), int(P::STATUS_START_OUTSIDE));
    EXPECT_EQ(int(S::STATUS_START_BLOCKED), int(P::STATUS_START_BLOCKED));
    EXPECT_EQ(int(S::STATUS_NO_MAP), int(P::STATUS_NO_MAP));
    EXPECT_EQ(int(S::STATUS_WRONG_FRAME), int(P::STATUS_WRONG_FRAME));
    EXPECT_EQ(int(S::STATUS_BUSY), int(P::STATUS_BUSY));
    EXPECT_EQ(int(S::STATUS_INTERNAL), int(P::STATUS_INTERNAL));
    // Search-only codes follow the last plan code.
    EXPECT_GT(int(S::STATUS_UNKNOWN_OBJECT), int(P::STATUS_INTERNAL));
    EXPECT_GT(int(S::STATUS_NO_VIEWPOINT), int(S::STATUS_UNKNOWN_OBJECT));
    // The C constants are the same numbers.
    EXPECT_EQ(AFM_PLAN_REPLY_T_STATUS_NO_PATH, int(P::STATUS_NO_PATH));
    EXPECT_EQ(AFM_SEARCH_REPLY_T_STATUS_NO_VIEWPOINT, int(S::STATUS_NO_VIEWPOINT));
}

namespace {

struct Received {
    int n = 0;
    int64_t request_id = 0;
    std::string frame, affordance;
    double goal_x = 0;
};

void on_plan_request(const lcm_recv_buf_t *, const char *channel, const afm_plan_request_t *msg, void *user) {
    auto *r = static_cast<Received *>(user);
    EXPECT_STREQ(channel, "AFM_PLAN_REQUEST");
    ++r->n;
    r->request_id = msg->request_id;
    r->frame = msg->frame;
    r->affordance = msg->naffordances > 0 ? msg->affordances[0] : "";
    r->goal_x = msg->goal_x;
}

} // namespace

// Published with C++, received by a typed C handler, over memq://.
TEST(LcmTypes, MemqPublishSubscribe) {
    lcm_t *lcm = lcm_create("memq://");
    ASSERT_NE(lcm, nullptr);
    Received r;
    afm_plan_request_t_subscription_t *sub = afm_plan_request_t_subscribe(lcm, "AFM_PLAN_REQUEST", on_plan_request, &r);
    ASSERT_NE(sub, nullptr);

    std::vector<uint8_t> b;
    ASSERT_TRUE(afm_samples::encode(afm_samples::plan_request(), b));
    ASSERT_EQ(lcm_publish(lcm, "AFM_PLAN_REQUEST", b.data(), unsigned(b.size())), 0);
    ASSERT_EQ(lcm_publish(lcm, "AFM_OTHER", b.data(), unsigned(b.size())), 0);
    ASSERT_GT(lcm_handle_timeout(lcm, 1000), 0);
    while (lcm_handle_timeout(lcm, 0) > 0) {
    } // AFM_OTHER, if memq queued it at all, reaches no handler
    EXPECT_EQ(r.n, 1);
    EXPECT_EQ(r.request_id, afm_samples::plan_request().request_id);
    EXPECT_EQ(r.frame, "map");
    EXPECT_EQ(r.affordance, "sitting-working");
    EXPECT_EQ(r.goal_x, 8.5);

    afm_plan_request_t_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
}

// ---- afm_lcm_check ----------------------------------------------------------

namespace {

// Decodes a buffer the check passed with both bindings; both must take
// every byte. Returns false (with a test failure) otherwise.
using DecodeBoth = std::function<bool(const std::vector<uint8_t> &)>;

template <class C, class Cpp> DecodeBoth decoder(const char *type) {
    return [type](const std::vector<uint8_t> &b) {
        typename C::msg m;
        std::memset(&m, 0, sizeof m);
        const int n = int(b.size());
        int rc = C::decode(b.data(), n, &m);
        EXPECT_EQ(rc, n) << type << ": C decoder refused a buffer afm_lcm_check passed";
        if (rc == n)
            C::cleanup(&m);
        Cpp cpp;
        int rcpp = -1;
        try {
            rcpp = cpp.decode(b.data(), 0, n);
        } catch (const std::exception &e) {
            ADD_FAILURE() << type << ": C++ decoder threw " << e.what() << " on a buffer afm_lcm_check passed";
        }
        EXPECT_EQ(rcpp, n) << type << ": C++ decoder refused a buffer afm_lcm_check passed";
        return rc == n && rcpp == n;
    };
}

std::map<std::string, DecodeBoth> decoders() {
    return {
        {"afm.scan_t", decoder<C_scan_t, afm::scan_t>("afm.scan_t")},
        {"afm.affordance_grid_t", decoder<C_affordance_grid_t, afm::affordance_grid_t>("afm.affordance_grid_t")},
        {"afm.skeleton_map_t", decoder<C_skeleton_map_t, afm::skeleton_map_t>("afm.skeleton_map_t")},
        {"afm.plan_request_t", decoder<C_plan_request_t, afm::plan_request_t>("afm.plan_request_t")},
        {"afm.plan_reply_t", decoder<C_plan_reply_t, afm::plan_reply_t>("afm.plan_reply_t")},
        {"afm.search_request_t", decoder<C_search_request_t, afm::search_request_t>("afm.search_request_t")},
        {"afm.search_reply_t", decoder<C_search_reply_t, afm::search_reply_t>("afm.search_reply_t")},
        {"afm.human_detection_t", decoder<C_human_detection_t, afm::human_detection_t>("afm.human_detection_t")},
        {"afm.status_t", decoder<C_status_t, afm::status_t>("afm.status_t")},
        {"afm.obstacle_grid_t", decoder<C_obstacle_grid_t, afm::obstacle_grid_t>("afm.obstacle_grid_t")},
    };
}

std::string check(const std::string &type, const std::vector<uint8_t> &b) {
    char why[256];
    return afm_lcm_check(type.c_str(), b.data(), b.size(), why, sizeof why) == 0 ? "" : why;
}

} // namespace

TEST(LcmCheck, AcceptsEverySampleAndNamesItsType) {
    for (const auto &kv : encoded_samples()) {
        EXPECT_EQ(check(kv.first, kv.second), "") << kv.first;
        const char *t = afm_lcm_type_of(kv.second.data(), kv.second.size());
        ASSERT_NE(t, nullptr) << kv.first;
        EXPECT_EQ(std::string(t), kv.first);
    }
    EXPECT_EQ(afm_lcm_type_of("\0\0\0\0\0\0\0\0", 8), nullptr);
    EXPECT_EQ(afm_lcm_type_of("abc", 3), nullptr);
}

TEST(LcmCheck, RefusesPrefixesTrailersAndOtherTypes) {
    for (const auto &kv : encoded_samples()) {
        const std::vector<uint8_t> &b = kv.second;
        for (size_t n = 0; n < b.size(); ++n) {
            std::vector<uint8_t> p(b.begin(), b.begin() + long(n));
            EXPECT_NE(check(kv.first, p), "") << kv.first << " prefix of " << n << " bytes";
        }
        std::vector<uint8_t> longer = b;
        longer.push_back(0);
        EXPECT_NE(check(kv.first, longer), "") << kv.first << " with a trailing byte";
        const std::string other = kv.first == "afm.scan_t" ? "afm.status_t" : "afm.scan_t";
        EXPECT_NE(check(other, b), "") << kv.first << " checked as " << other;
    }
    EXPECT_NE(check("afm.no_such_t", encoded_samples().at("afm.scan_t")), "");
    char why[8];
    EXPECT_EQ(afm_lcm_check("afm.scan_t", "x", 1, why, sizeof why), -1);
    EXPECT_LT(std::strlen(why), sizeof why); // truncated, terminated
}

// What lcm-gen's decoders would mishandle: a negative array length, an
// outer dimension with nothing inside, a string length of 0, a string
// without its NUL.
TEST(LcmCheck, RefusesHostileLengths) {
    std::vector<uint8_t> b;
    afm::plan_request_t neg = afm_samples::plan_request();
    neg.naffordances = -1; // C++ resize(-1) throws; nothing follows in the encoding
    neg.affordances.clear();
    ASSERT_TRUE(afm_samples::encode(neg, b));
    EXPECT_NE(check("afm.plan_request_t", b).find("negative"), std::string::npos) << check("afm.plan_request_t", b);

    afm::affordance_grid_t g = afm_samples::affordance_grid();
    g.ny = 1 << 30; // 2^30 empty rows: a 24 GB vector of vectors in C++
    g.nx = 0;
    g.likelihood.clear();
    g.theta.clear();
    ASSERT_TRUE(afm_samples::encode(g, b));
    EXPECT_NE(check("afm.affordance_grid_t", b).find("exceeds"), std::string::npos)
        << check("afm.affordance_grid_t", b);

    afm::scan_t s = afm_samples::scan();
    ASSERT_TRUE(afm_samples::encode(s, b));
    // frame is the first field after the fingerprint and utime: length at
    // byte 16, "map\0" at 20.
    ASSERT_EQ(b[19], 4);
    std::vector<uint8_t> zero = b;
    zero[19] = 0; // string length 0: C++ assign(p, size_t(-1))
    EXPECT_NE(check("afm.scan_t", zero), "");
    std::vector<uint8_t> nonul = b;
    nonul[23] = 'x'; // "mapx": no terminating NUL
    EXPECT_NE(check("afm.scan_t", nonul).find("NUL"), std::string::npos) << check("afm.scan_t", nonul);
    std::vector<uint8_t> huge = b;
    huge[84] = 0x7f; // npoints' top byte: 24 + 7 doubles + max_range
    EXPECT_NE(check("afm.scan_t", huge), "");
}

// Random corruption of every sample: whatever the check passes, both
// decoders decode completely (and, under ASan, without leaking or
// over-reading); a fixed seed keeps the test deterministic.
TEST(LcmCheck, PassedBuffersAlwaysDecode) {
    const auto samples = encoded_samples();
    auto dec = decoders();
    uint64_t rng = 0x9E3779B97F4A7C15ull;
    auto next = [&rng] {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        return rng;
    };
    int passed = 0, total = 0;
    for (const auto &kv : samples) {
        for (int trial = 0; trial < 3000; ++trial) {
            std::vector<uint8_t> b = kv.second;
            const int edits = 1 + int(next() % 3);
            for (int e = 0; e < edits; ++e) {
                const size_t at = 8 + size_t(next() % (b.size() - 8)); // keep the fingerprint
                switch (next() % 4) {
                case 0: b[at] = uint8_t(next()); break;                     // any byte
                case 1: b[at] = uint8_t(b[at] + 1); break;                  // off by one
                case 2: b[at] = 0xff; break;                                // sign bit
                default: b.resize(at); break;                               // truncate
                }
                if (b.size() <= 8)
                    break;
            }
            ++total;
            if (check(kv.first, b).empty()) {
                ++passed;
                if (!dec.at(kv.first)(b))
                    return; // the failure is reported
            }
        }
    }
    // Some mutants must pass (changed values, same structure), or this
    // test tests nothing.
    EXPECT_GT(passed, total / 20) << passed << " of " << total;
}
