// One filled-in message of every afm LCM type, the same in every test: the
// unit tests round-trip them through the C and C++ bindings, and
// afm-lcmtypes-samples writes their encodings for the Python and Java
// checks of tests/cli/test_lcmtypes.sh (which know these values too: keep
// them in step).
//
// Every sample has utime kUtime + its index in types(), non-empty arrays
// (both dimensions of the grid > 1 and unequal) and non-empty strings, so
// that a binding which mixes up dimensions or string lengths fails.
// Strings are ASCII, as every afm string on the wire (lcmtypes/README.md).
#ifndef AFM_TESTS_LCMTYPES_SAMPLES_H
#define AFM_TESTS_LCMTYPES_SAMPLES_H

#include <lcmtypes/afm.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace afm_samples {

constexpr int64_t kUtime = 1700000000000000; // 2023-11-14T22:13:20Z

// The types, in the order of their utime offsets.
inline const std::vector<std::string> &types() {
    static const std::vector<std::string> t = {
        "afm.scan_t",          "afm.affordance_grid_t", "afm.skeleton_map_t",
        "afm.plan_request_t",  "afm.plan_reply_t",      "afm.search_request_t",
        "afm.search_reply_t",  "afm.human_detection_t", "afm.status_t",
        "afm.obstacle_grid_t",
    };
    return t;
}

inline afm::scan_t scan() {
    afm::scan_t m;
    m.utime = kUtime + 0;
    m.frame = "map";
    m.sensor_position[0] = 1.5;
    m.sensor_position[1] = -2.25;
    m.sensor_position[2] = 1.2;
    m.sensor_orientation[0] = std::sqrt(0.5); // 90° about +z
    m.sensor_orientation[1] = 0;
    m.sensor_orientation[2] = 0;
    m.sensor_orientation[3] = std::sqrt(0.5);
    m.max_range = 4.0f;
    m.npoints = 5;
    for (int i = 0; i < m.npoints; ++i) {
        m.x.push_back(0.5f * float(i));
        m.y.push_back(-0.25f * float(i));
        m.z.push_back(0.125f + 0.01f * float(i));
    }
    m.nnormals = m.npoints;
    m.normal_x.assign(size_t(m.npoints), 0.0f);
    m.normal_y.assign(size_t(m.npoints), 0.0f);
    m.normal_z.assign(size_t(m.npoints), 1.0f);
    return m;
}

inline afm::affordance_grid_t affordance_grid() {
    afm::affordance_grid_t m;
    m.utime = kUtime + 1;
    m.frame = "map";
    m.affordance = "sitting-working";
    m.resolution = 0.1;
    m.origin_x = -1.0;
    m.origin_y = 2.0;
    m.ny = 3;
    m.nx = 4;
    for (int iy = 0; iy < m.ny; ++iy) {
        std::vector<int16_t> l, t;
        for (int ix = 0; ix < m.nx; ++ix) {
            const bool none = ix == 0 && iy == 0;
            l.push_back(none ? afm::affordance_grid_t::LIKELIHOOD_NONE : int16_t(1000 * iy + ix));
            t.push_back(none ? afm::affordance_grid_t::THETA_NONE : int16_t(100 * ix + iy));
        }
        m.likelihood.push_back(l);
        m.theta.push_back(t);
    }
    return m;
}

inline afm::skeleton_map_t skeleton_map() {
    afm::skeleton_map_t m;
    m.utime = kUtime + 2;
    m.frame = "map";
    m.affordances = {"sitting-relaxing", "sitting-working", "standing-working"};
    m.naffordances = int16_t(m.affordances.size());
    m.nskeletons = 3;
    for (int i = 0; i < m.nskeletons; ++i) {
        m.affordance.push_back(int16_t(i == 2 ? 2 : 1));
        m.x.push_back(1.0f + float(i));
        m.y.push_back(2.0f - float(i));
        m.z.push_back(0.55f);
        m.theta.push_back(0.1f * float(i));
        m.score.push_back(1.5f - 0.25f * float(i));
        m.probability.push_back(0.9f - 0.1f * float(i));
        m.collides.push_back(int8_t(i == 1));
    }
    return m;
}

inline afm::plan_request_t plan_request() {
    afm::plan_request_t m;
    m.utime = kUtime + 3;
    m.request_id = 0x1234567800000001LL;
    m.frame = "map";
    m.start_x = 0.25;
    m.start_y = 0.75;
    m.goal_x = 8.5;
    m.goal_y = -3.125;
    m.strategy = afm::plan_request_t::STRATEGY_AUTO;
    m.affordances = {"sitting-working"};
    m.naffordances = 1;
    m.combine = afm::plan_request_t::COMBINE_MAX;
    m.w = 1.0f;
    m.path_threshold = 0.25f;
    m.robot_radius = -1.0f;
    return m;
}

inline afm::plan_reply_t plan_reply() {
    afm::plan_reply_t m;
    m.utime = kUtime + 4;
    m.request_id = 0x1234567800000001LL;
    m.status = afm::plan_reply_t::STATUS_OK;
    m.message = "ok: chose the minimum-distraction path";
    m.strategy = afm::plan_request_t::STRATEGY_MIN_DISTRACTION;
    m.npoints = 4;
    m.path_x = {0.25f, 0.35f, 0.45f, 0.55f};
    m.path_y = {0.75f, 0.85f, 0.85f, 0.95f};
    m.length = 0.4f;
    m.social_cost = 0.125f;
    m.cost = 0.525f;
    m.shortest_length = 0.35f;
    m.min_distraction_length = 0.4f;
    m.queue_ms = 0.5f;
    m.planning_ms = 3.25f;
    return m;
}

inline afm::search_request_t search_request() {
    afm::search_request_t m;
    m.utime = kUtime + 5;
    m.request_id = 42;
    m.frame = "map";
    m.affordance = "sitting-working";
    m.object = "monitor";
    m.max_viewpoints = 5;
    m.min_separation = -1.0f;
    m.min_relative = 0.05f;
    m.w = 0.0f;
    m.start_x = 1.0;
    m.start_y = 1.0;
    return m;
}

inline afm::search_reply_t search_reply() {
    afm::search_reply_t m;
    m.utime = kUtime + 6;
    m.request_id = 42;
    m.status = afm::search_reply_t::STATUS_UNKNOWN_OBJECT;
    m.message = "no view model for object \"teapot\"";
    m.nviewpoints = 2;
    m.x = {1.0f, 3.0f};
    m.y = {2.0f, 4.0f};
    m.heading = {0.0f, 3.0f};
    m.likelihood = {1.0f, 0.5f};
    m.ntour = 1;
    m.tour = {1};
    m.tour_cost = 6.5f;
    m.queue_ms = 0.0f;
    m.planning_ms = 1.0f;
    return m;
}

inline afm::human_detection_t human_detection() {
    afm::human_detection_t m;
    m.utime = kUtime + 7;
    m.request_id = 43;
    m.plan_request_id = 0x1234567800000001LL;
    m.frame = "map";
    m.robot_x = 2.0;
    m.robot_y = 3.0;
    m.sensor_range = 3.0f;
    m.center = afm::human_detection_t::CENTER_ROBOT;
    m.npersons = 2;
    m.person_x = {3.0f, 4.0f};
    m.person_y = {3.5f, 2.5f};
    m.person_heading = {1.5f, std::nanf("")};
    m.confidence = {0.9f, 0.6f};
    return m;
}

inline afm::status_t status() {
    afm::status_t m;
    m.utime = kUtime + 8;
    m.version = "0.1.0-test";
    m.pid = 4242;
    m.uptime_s = 12.5;
    m.period_ms = 1000;
    m.state = afm::status_t::STATE_READY;
    m.frame = "map";
    m.model = "default.afm";
    m.scans_received = 10;
    m.scans_processed = 7;
    m.scans_dropped = 2;
    m.scans_rejected = 1;
    m.points_rejected = 3;
    m.requests_received = 5;
    m.replies_ok = 4;
    m.replies_error = 1;
    m.detections_received = 1;
    m.messages_rejected = 1;
    m.map_updates = 7;
    m.map_utime = kUtime;
    m.scan_queue_depth = 0;
    m.scan_queue_capacity = 4;
    m.request_queue_depth = 1;
    m.request_queue_capacity = 16;
    m.scan_to_grid_ms_mean = 40.0f;
    m.scan_to_grid_ms_max = 80.0f;
    m.plan_ms_mean = 5.0f;
    m.plan_ms_max = 9.0f;
    m.search_ms_mean = -1.0f;
    m.search_ms_max = -1.0f;
    m.errors = 1;
    m.last_error = "map update: out of memory";
    m.last_error_utime = kUtime - 1;
    return m;
}

inline afm::obstacle_grid_t obstacle_grid() {
    afm::obstacle_grid_t m;
    m.utime = kUtime + 9;
    m.frame = "map";
    m.resolution = 0.1;
    m.origin_x = -1.0;
    m.origin_y = 2.0;
    m.band_min = 0.05;
    m.band_max = 1.5;
    m.ny = 3;
    m.nx = 4;
    for (int iy = 0; iy < m.ny; ++iy) {
        std::vector<int8_t> row;
        for (int ix = 0; ix < m.nx; ++ix) // a wall along x = 0 and along the top row
            row.push_back(ix == 0 || iy == m.ny - 1 ? int8_t(afm::obstacle_grid_t::BLOCKED)
                                                    : int8_t(afm::obstacle_grid_t::FREE));
        m.cells.push_back(row);
    }
    return m;
}

// Encodes m (fingerprint first, as on the wire) into out. Returns false
// when the binding refuses.
template <class T> bool encode(const T &m, std::vector<uint8_t> &out) {
    out.resize(size_t(m.getEncodedSize()));
    return m.encode(out.data(), 0, int(out.size())) == int(out.size());
}

// Calls f(type name, encoding) for every sample, in types() order.
template <class F> bool for_each_encoded(F f) {
    std::vector<uint8_t> b;
    bool ok = true;
    ok = ok && encode(scan(), b) && f("afm.scan_t", b);
    ok = ok && encode(affordance_grid(), b) && f("afm.affordance_grid_t", b);
    ok = ok && encode(skeleton_map(), b) && f("afm.skeleton_map_t", b);
    ok = ok && encode(plan_request(), b) && f("afm.plan_request_t", b);
    ok = ok && encode(plan_reply(), b) && f("afm.plan_reply_t", b);
    ok = ok && encode(search_request(), b) && f("afm.search_request_t", b);
    ok = ok && encode(search_reply(), b) && f("afm.search_reply_t", b);
    ok = ok && encode(human_detection(), b) && f("afm.human_detection_t", b);
    ok = ok && encode(status(), b) && f("afm.status_t", b);
    ok = ok && encode(obstacle_grid(), b) && f("afm.obstacle_grid_t", b);
    return ok;
}

// The fingerprint of every type (the 64-bit hash LCM puts first in every
// encoding), in types() order.
inline std::vector<int64_t> fingerprints() {
    return {afm::scan_t::getHash(),          afm::affordance_grid_t::getHash(), afm::skeleton_map_t::getHash(),
            afm::plan_request_t::getHash(),  afm::plan_reply_t::getHash(),      afm::search_request_t::getHash(),
            afm::search_reply_t::getHash(),  afm::human_detection_t::getHash(), afm::status_t::getHash(),
            afm::obstacle_grid_t::getHash()};
}

} // namespace afm_samples

#endif
