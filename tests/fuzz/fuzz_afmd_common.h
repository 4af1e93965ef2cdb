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

#include "convert.h"

#include "afm/cloud.h"
#include "afm/model.h"
#include "afm/synth.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <cmath>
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

// afmd's receive path for a buffer on AFM_SCAN (Daemon::on_scan): the
// check and decoders (receive), then afmd::scan_from_message with lim.
// True and *scan filled when afmd would integrate it. An accepted scan must
// hold only finite points within its range, which is in (0, lim.max_range],
// and its points and bad points must add up to npoints.
inline bool receive_scan(const Record &rec, const afmd::ScanLimits &lim, afmd::Scan &scan, bool verbose) {
    afm::scan_t m;
    const bool received = receive("afm.scan_t", rec.data, rec.size, m);
    if (verbose)
        std::fprintf(stderr, "record of %zu bytes: %s\n", rec.size, received ? "a scan_t" : "refused by afm_lcm_check");
    if (!received)
        return false;
    int64_t bad = -1;
    const std::string why = afmd::scan_from_message(m, lim, scan, &bad);
    if (!why.empty()) {
        if (verbose)
            std::fprintf(stderr, "  rejected: %s\n", why.c_str());
        return false; // afmd: "rejected a scan", counted
    }
    if (bad < 0 || scan.xyz.empty() || scan.xyz.size() % 3 != 0 ||
        scan.xyz.size() / 3 + static_cast<size_t>(bad) != static_cast<size_t>(m.npoints))
        die("an accepted scan's points and bad points do not add up to npoints");
    if (!(scan.max_range > 0) || scan.max_range > lim.max_range)
        die("an accepted scan's range is not in (0, the limit]", std::to_string(scan.max_range));
    for (size_t i = 0; i < scan.xyz.size(); i += 3) {
        if (!std::isfinite(scan.xyz[i]) || !std::isfinite(scan.xyz[i + 1]) || !std::isfinite(scan.xyz[i + 2]))
            die("an accepted scan holds a point that is not finite");
        const double dx = scan.xyz[i] - scan.origin[0], dy = scan.xyz[i + 1] - scan.origin[1],
                     dz = scan.xyz[i + 2] - scan.origin[2];
        if (std::sqrt(dx * dx + dy * dy + dz * dz) > scan.max_range * (1 + 1e-6))
            die("an accepted scan holds a point beyond its range");
    }
    return true;
}

// The model at path (relative to the repository root, where tests/fuzz/run
// runs the harnesses) on a coarser pose grid: theta_steps headings and one
// torso height, the same affordances, weights and features. Exits with a
// message naming who when it cannot.
inline afm_model_t *coarse_model(const char *path, int theta_steps, const char *who) {
    afm_model_t *m = nullptr;
    if (afm_model_load(path, &m) != AFM_OK) {
        std::fprintf(stderr, "%s: %s (run from the repository root)\n", who, afm_error_detail());
        std::exit(1);
    }
    afm_model_t *coarse = afm_model_create();
    for (size_t i = 0; coarse && i < afm_model_count(m); ++i) {
        afm_model_affordance_t a;
        if (afm_model_get(m, i, &a) != AFM_OK)
            break;
        a.theta_steps = theta_steps;
        a.z_levels = 0;
        if (afm_model_add(coarse, &a) != AFM_OK)
            break;
    }
    if (!coarse || afm_model_count(coarse) != afm_model_count(m)) {
        std::fprintf(stderr, "%s: the coarse model: %s\n", who, afm_error_detail());
        std::exit(1);
    }
    afm_model_destroy(m);
    return coarse;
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

// The seeds of the scan harnesses (fuzz_afmd_scan, fuzz_afmd_world): what a
// sensor 0.35 m (at most 0.7 range) above each of the first seats, desks and tables of a
// synthetic office sees within `range` (at most max_points points each),
// encoded with the generated C++ type — one scan, two, one seen again with
// something moved, and a few points some of which are not finite.
inline void write_scan_seeds(const char *dir, size_t max_points, double range, const char *who) {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.kind = AFM_ROOM_OFFICE;
    p.seed = 3;
    p.room_min = p.room_max = 3.0;
    p.voxel = 0.05;
    afm_synth_room_t *room = afm_synth_room_create(&p);
    if (!room) {
        std::fprintf(stderr, "%s: synth: %s\n", who, afm_error_detail());
        std::exit(1);
    }
    // A sensor 0.35 m (or 0.7 range, if less) above each of the first seats,
    // desks and tables (items with a surface), seeing the room's points
    // within range of it:
    // a robot close to furniture, so that a seed reaches the scene, the
    // map and the view with something to find in them.
    const afm_cloud_t *c = afm_synth_room_cloud(room);
    const size_t n = afm_cloud_size(c);
    const float *xyz = afm_cloud_points(c);
    afm_synth_info_t info;
    afm_synth_room_info(room, &info);
    std::vector<std::vector<uint8_t>> scans;
    afm::scan_t first{};
    for (size_t i = 0; i < info.n_items && scans.size() < 3; ++i) {
        afm_synth_item_t item;
        if (afm_synth_room_item(room, i, &item) != AFM_OK || !(item.surface_z > 0))
            continue;
        const double o[3] = {item.cx, item.cy, item.surface_z + std::min(0.35, 0.7 * range)};
        afm::scan_t m{};
        m.utime = static_cast<int64_t>(scans.size() + 1) * 1000000;
        m.frame = "map";
        for (int k = 0; k < 3; ++k)
            m.sensor_position[k] = o[k];
        m.sensor_orientation[0] = 1;
        m.max_range = static_cast<float>(range);
        // The points within range of the sensor (the rest would only
        // cast rays), thinned to at most max_points.
        std::vector<size_t> near;
        for (size_t k = 0; k < n; ++k) {
            const double dx = xyz[3 * k] - o[0], dy = xyz[3 * k + 1] - o[1], dz = xyz[3 * k + 2] - o[2];
            if (dx * dx + dy * dy + dz * dz < range * range)
                near.push_back(k);
        }
        const size_t step = std::max<size_t>((near.size() + max_points - 1) / max_points, 1);
        for (size_t j = 0; j < near.size(); j += step) {
            const size_t k = near[j];
            m.x.push_back(xyz[3 * k]);
            m.y.push_back(xyz[3 * k + 1]);
            m.z.push_back(xyz[3 * k + 2]);
        }
        if (m.x.size() < max_points / 4) // nothing near this one
            continue;
        m.npoints = static_cast<int32_t>(m.x.size());
        if (scans.size() == 1) { // one with normals
            m.nnormals = m.npoints;
            m.normal_x.assign(m.x.size(), 0.0f);
            m.normal_y.assign(m.x.size(), 0.0f);
            m.normal_z.assign(m.x.size(), 1.0f);
        }
        if (scans.empty())
            first = m;
        scans.push_back(encode(m));
    }
    afm_synth_room_destroy(room);
    if (scans.size() < 3) {
        std::fprintf(stderr, "%s: the synthetic office gave %zu seed scans, not 3\n", who, scans.size());
        std::exit(1);
    }
    write_seed(dir, "office_stop", scans[0]);
    std::vector<uint8_t> two;
    append(two, scans[1]);
    append(two, scans[2]);
    write_seed(dir, "office_two_stops", two);
    // The first stop again, something moved: the map is updated in place.
    std::vector<uint8_t> again;
    append(again, scans[0]);
    afm::scan_t moved = first;
    moved.utime += 1;
    for (size_t k = 0; k < moved.x.size(); k += 7)
        moved.z[k] += 0.1f;
    append(again, encode(moved));
    write_seed(dir, "office_stop_moved", again);
    // A few points, some not finite, some beyond any harness's range, one
    // within 0.2 m of the sensor.
    afm::scan_t m{};
    m.utime = 1;
    m.frame = "map";
    m.sensor_position[2] = 1.0;
    m.sensor_orientation[0] = 1;
    m.max_range = -1;
    m.x = {0.5f, NAN, 1.0f, -0.5f, 1e6f, 0.2f, 0.1f};
    m.y = {0.0f, 0.0f, INFINITY, 0.5f, 0.0f, 0.3f, 0.1f};
    m.z = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.5f, 1.1f};
    m.npoints = 7;
    write_seed(dir, "few_points", encode(m));
}


} // namespace afmd_fuzz

#endif
