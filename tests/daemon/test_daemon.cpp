// afmd's handlers over LCM's memq:// provider: deterministic, no network.
// The daemon runs in a thread; the test publishes on its bus and collects
// what it publishes. Every request gets exactly one reply, bad input is
// counted and refused without a crash, and a restart restores the map.
#include "daemon.h"
#include "lcm_subscribe.h"
#include "stop_signals.h"

#include "afm/afm.h"

#include <lcmtypes/afm.hpp>

#include <gtest/gtest.h>
#include <dirent.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace {

const std::string kModel = "data/models/default.afm";

// The scans of a small synthetic office, one per camera stop.
const std::vector<afm::scan_t> &room_scans() {
    static const std::vector<afm::scan_t> scans = [] {
        afm_synth_params_t p;
        afm_synth_params_default(&p);
        p.kind = AFM_ROOM_OFFICE;
        p.seed = 3;
        p.room_min = p.room_max = 4.0;
        p.keep_stop_scans = 1;
        p.voxel = 0.05;
        afm_synth_room_t *room = afm_synth_room_create(&p);
        EXPECT_NE(room, nullptr) << afm_error_detail();
        size_t stops = 0;
        afm_synth_room_camera_path(room, &stops);
        std::vector<afm::scan_t> out;
        for (size_t i = 0; i < stops && out.size() < 6; ++i) {
            afm_cloud_t *c = nullptr;
            if (afm_synth_room_stop_scan(room, i, &c) != AFM_OK)
                continue;
            afm::scan_t m{};
            m.utime = static_cast<int64_t>(i + 1) * 1000000;
            m.frame = "map";
            double o[3];
            afm_cloud_sensor_origin(c, o);
            for (int k = 0; k < 3; ++k)
                m.sensor_position[k] = o[k];
            m.sensor_orientation[0] = 1;
            m.max_range = 4.5f;
            const size_t n = afm_cloud_size(c);
            const float *xyz = afm_cloud_points(c);
            m.npoints = static_cast<int32_t>(n);
            for (size_t k = 0; k < n; ++k) {
                m.x.push_back(xyz[3 * k]);
                m.y.push_back(xyz[3 * k + 1]);
                m.z.push_back(xyz[3 * k + 2]);
            }
            afm_cloud_destroy(c);
            out.push_back(std::move(m));
        }
        afm_synth_room_destroy(room);
        return out;
    }();
    return scans;
}

// A daemon on memq:// in a thread, and what it publishes.
class Harness {
  public:
    explicit Harness(afmd::Config c) {
        c.lcm_url = "memq://";
        c.model = kModel;
        c.quiet = true;
        daemon_ = std::make_unique<afmd::Daemon>(c);
        subs_ = std::make_unique<afmd::Subscriptions>(daemon_->bus().getUnderlyingLCM());
        subs_->add<afm::plan_reply_t>("AFM_PLAN_REPLY", [this](const afm::plan_reply_t &m) { on_plan(m); });
        subs_->add<afm::search_reply_t>("AFM_SEARCH_REPLY", [this](const afm::search_reply_t &m) { on_search(m); });
        subs_->add<afm::status_t>("AFM_STATUS", [this](const afm::status_t &m) { on_status(m); });
        subs_->add<afm::affordance_grid_t>("AFM_GRID_.*", [this](const afm::affordance_grid_t &m) { on_grid(m); });
        subs_->add<afm::obstacle_grid_t>("AFM_OBSTACLES", [this](const afm::obstacle_grid_t &m) {
            std::lock_guard<std::mutex> l(mu);
            obstacles = m;
        });
        thread_ = std::thread([this] { daemon_->run(); });
    }
    ~Harness() {
        stop();
        subs_.reset(); // before the daemon's lcm_t goes
    }
    void stop() {
        if (thread_.joinable()) {
            afmd::Daemon::stop();
            thread_.join();
        }
    }

    template <typename T> void publish(const char *channel, const T &m) { daemon_->bus().publish(channel, &m); }
    void publish_raw(const char *channel, const std::string &bytes) {
        daemon_->bus().publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
    }

    template <typename Pred> bool wait(Pred pred, double seconds = 60) {
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (std::chrono::steady_clock::now() < end) {
            {
                std::lock_guard<std::mutex> l(mu);
                if (pred())
                    return true;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        std::lock_guard<std::mutex> l(mu);
        return pred();
    }

    std::mutex mu; // guards everything below
    std::map<int64_t, std::vector<afm::plan_reply_t>> plans;
    std::map<int64_t, std::vector<afm::search_reply_t>> searches;
    afm::status_t status{};
    bool have_status = false;
    std::map<std::string, afm::affordance_grid_t> grids;
    std::optional<afm::obstacle_grid_t> obstacles;

  private:
    void on_plan(const afm::plan_reply_t &m) {
        std::lock_guard<std::mutex> l(mu);
        plans[m.request_id].push_back(m);
    }
    void on_search(const afm::search_reply_t &m) {
        std::lock_guard<std::mutex> l(mu);
        searches[m.request_id].push_back(m);
    }
    void on_status(const afm::status_t &m) {
        std::lock_guard<std::mutex> l(mu);
        status = m;
        have_status = true;
    }
    void on_grid(const afm::affordance_grid_t &m) {
        std::lock_guard<std::mutex> l(mu);
        grids[m.affordance] = m;
    }

    std::unique_ptr<afmd::Daemon> daemon_;
    std::unique_ptr<afmd::Subscriptions> subs_;
    std::thread thread_;
};

afm::plan_request_t plan_request(int64_t id, double sx, double sy, double gx, double gy) {
    afm::plan_request_t r{};
    r.request_id = id;
    r.frame = "map";
    r.start_x = sx, r.start_y = sy, r.goal_x = gx, r.goal_y = gy;
    r.strategy = afm::plan_request_t::STRATEGY_AUTO;
    r.combine = afm::plan_request_t::COMBINE_MAX;
    r.w = -1, r.path_threshold = -1, r.robot_radius = -1;
    return r;
}

// Two camera stops: the robot walked there, so they are free floor.
void free_points(double a[2], double b[2]) {
    const auto &s = room_scans();
    a[0] = s.front().sensor_position[0], a[1] = s.front().sensor_position[1];
    b[0] = s.back().sensor_position[0], b[1] = s.back().sensor_position[1];
}

void feed_room(Harness &h) {
    for (const afm::scan_t &s : room_scans())
        h.publish("AFM_SCAN", s);
    const int64_t n = static_cast<int64_t>(room_scans().size());
    ASSERT_TRUE(h.wait([&] {
        return h.have_status && h.status.scans_processed + h.status.scans_dropped >= n &&
               h.status.state == afm::status_t::STATE_READY && h.status.scan_queue_depth == 0;
    }, 300)) << "scans processed: " << h.status.scans_processed;
}

} // namespace

TEST(Afmd, RequestsBeforeAnyScanGetNoMap) {
    afmd::Config c;
    Harness h(c);
    h.publish("AFM_PLAN_REQUEST", plan_request(7, 0, 0, 1, 1));
    ASSERT_TRUE(h.wait([&] { return h.plans.count(7) > 0; }, 10));
    EXPECT_EQ(h.plans[7][0].status, +afm::plan_reply_t::STATUS_NO_MAP);
    afm::search_request_t s{};
    s.request_id = 8;
    s.frame = "map";
    s.max_viewpoints = -1, s.min_separation = -1, s.min_relative = -1, s.w = -1;
    h.publish("AFM_SEARCH_REQUEST", s);
    ASSERT_TRUE(h.wait([&] { return h.searches.count(8) > 0; }, 10));
    EXPECT_EQ(h.searches[8][0].status, +afm::search_reply_t::STATUS_NO_MAP);
    ASSERT_TRUE(h.wait([&] { return h.have_status; }, 5));
    EXPECT_EQ(h.status.state, +afm::status_t::STATE_NO_MAP);
}

TEST(Afmd, MalformedMessagesAreCountedNeverCrash) {
    afmd::Config c;
    Harness h(c);
    // Garbage, a truncated scan, a scan with a wrong length inside.
    h.publish_raw("AFM_SCAN", "not an lcm message");
    std::vector<uint8_t> buf(static_cast<size_t>(room_scans()[0].getEncodedSize()));
    room_scans()[0].encode(buf.data(), 0, static_cast<int>(buf.size()));
    h.publish_raw("AFM_SCAN", std::string(buf.begin(), buf.begin() + static_cast<long>(buf.size() / 2)));
    std::string lying(buf.begin(), buf.end());
    // npoints' high byte (fingerprint 8, utime 8, frame 4 + 4, position 24,
    // orientation 32, max_range 4): more points than bytes.
    lying[8 + 8 + 8 + 24 + 32 + 4] ^= 0x40;
    h.publish_raw("AFM_SCAN", lying);
    h.publish_raw("AFM_PLAN_REQUEST", std::string(3, '\xff'));
    ASSERT_TRUE(h.wait([&] { return h.have_status && h.status.messages_rejected >= 4; }, 10))
        << "rejected " << h.status.messages_rejected;
    EXPECT_EQ(h.status.scans_received, 0);
    EXPECT_TRUE(h.plans.empty()); // an undecodable request has no id to answer
}

TEST(Afmd, BadScansAreRefusedAndBadPointsCounted) {
    afmd::Config c;
    Harness h(c);
    afm::scan_t s = room_scans()[0];
    s.frame = "odom";
    h.publish("AFM_SCAN", s);
    afm::scan_t nan = room_scans()[0];
    for (size_t i = 0; i < nan.x.size(); ++i)
        nan.x[i] = NAN;
    h.publish("AFM_SCAN", nan);
    afm::scan_t some = room_scans()[0];
    some.x[0] = INFINITY;
    some.z[1] = NAN;
    some.x[2] = 3277.3f; // beyond the range; OctoMap's keys would wrap it onto the room
    h.publish("AFM_SCAN", some);
    afm::scan_t far = room_scans()[0];
    far.sensor_position[0] = 1500; // beyond --max-extent
    h.publish("AFM_SCAN", far);
    ASSERT_TRUE(h.wait([&] { return h.have_status && h.status.scans_processed + h.status.scans_rejected >= 4; }, 120));
    EXPECT_EQ(h.status.scans_rejected, 3);
    EXPECT_EQ(h.status.scans_processed, 1);
    EXPECT_GE(h.status.points_rejected, nan.npoints + 3);
    EXPECT_NE(h.status.last_error.find("scan"), std::string::npos);
}

TEST(Afmd, MapsTheRoomAndAnswersEveryRequestOnce) {
    afmd::Config c;
    c.robot_radius = 0.1; // camera stops keep less clearance than a 0.3 m robot needs
    Harness h(c);
    feed_room(h);
    ASSERT_TRUE(h.wait([&] { return h.grids.size() == 3; }, 10));
    const afm::affordance_grid_t g = h.grids["sitting-working"];
    EXPECT_GT(g.nx, 10);
    EXPECT_EQ(g.likelihood.size(), static_cast<size_t>(g.ny));
    double a[2], b[2];
    free_points(a, b);

    // The obstacles of the same update: on the grid's cell edges, covering
    // it, free where the camera stood, blocked outside the scan.
    ASSERT_TRUE(h.wait([&] { return h.obstacles && h.obstacles->utime == h.grids["sitting-working"].utime; }, 10));
    const afm::obstacle_grid_t o = *h.obstacles;
    EXPECT_EQ(o.frame, "map");
    EXPECT_DOUBLE_EQ(o.resolution, g.resolution);
    const double dx = (g.origin_x - o.origin_x) / g.resolution, dy = (g.origin_y - o.origin_y) / g.resolution;
    EXPECT_NEAR(dx, std::round(dx), 1e-6);
    EXPECT_NEAR(dy, std::round(dy), 1e-6);
    EXPECT_GE(dx, -1e-6);
    EXPECT_GE(dy, -1e-6);
    EXPECT_GE(o.nx, g.nx + std::lround(dx));
    EXPECT_GE(o.ny, g.ny + std::lround(dy));
    EXPECT_LT(o.band_min, o.band_max);
    ASSERT_EQ(o.cells.size(), static_cast<size_t>(o.ny));
    size_t blocked = 0;
    for (const auto &row : o.cells) {
        ASSERT_EQ(row.size(), static_cast<size_t>(o.nx));
        for (int8_t v : row) {
            EXPECT_TRUE(v == afm::obstacle_grid_t::FREE || v == afm::obstacle_grid_t::BLOCKED) << int(v);
            blocked += v == afm::obstacle_grid_t::BLOCKED;
        }
    }
    EXPECT_GT(blocked, 0u);
    EXPECT_LT(blocked, static_cast<size_t>(o.nx) * o.ny);
    EXPECT_EQ(o.cells[0][0], +afm::obstacle_grid_t::BLOCKED); // the margin beyond the walls: no floor seen
    for (const double *p : {a, b}) {
        const size_t ix = static_cast<size_t>((p[0] - o.origin_x) / o.resolution);
        const size_t iy = static_cast<size_t>((p[1] - o.origin_y) / o.resolution);
        EXPECT_EQ(o.cells.at(iy).at(ix), +afm::obstacle_grid_t::FREE) << "camera stop " << p[0] << ", " << p[1];
    }

    h.publish("AFM_PLAN_REQUEST", plan_request(1, a[0], a[1], b[0], b[1]));
    h.publish("AFM_PLAN_REQUEST", plan_request(2, -50, 0, b[0], b[1]));
    h.publish("AFM_PLAN_REQUEST", plan_request(3, a[0], a[1], 50, 50));
    afm::plan_request_t unknown = plan_request(4, a[0], a[1], b[0], b[1]);
    unknown.naffordances = 1;
    unknown.affordances = {"flying"};
    h.publish("AFM_PLAN_REQUEST", unknown);
    afm::plan_request_t nan = plan_request(5, NAN, a[1], b[0], b[1]);
    h.publish("AFM_PLAN_REQUEST", nan);
    h.publish("AFM_PLAN_REQUEST", plan_request(0, a[0], a[1], b[0], b[1]));
    afm::plan_request_t frame = plan_request(6, a[0], a[1], b[0], b[1]);
    frame.frame = "odom";
    h.publish("AFM_PLAN_REQUEST", frame);
    ASSERT_TRUE(h.wait([&] { return h.plans.size() == 7; }, 30));
    for (auto &[id, replies] : h.plans)
        EXPECT_EQ(replies.size(), 1u) << "request " << id;
    const afm::plan_reply_t &ok = h.plans[1][0];
    ASSERT_EQ(ok.status, +afm::plan_reply_t::STATUS_OK) << ok.message;
    ASSERT_GE(ok.npoints, 2);
    EXPECT_NEAR(ok.path_x.front(), a[0], 0.1);
    EXPECT_NEAR(ok.path_y.back(), b[1], 0.1);
    EXPECT_GE(ok.length + 1e-3, std::hypot(a[0] - b[0], a[1] - b[1]) - 0.15);
    EXPECT_EQ(h.plans[2][0].status, +afm::plan_reply_t::STATUS_START_OUTSIDE);
    EXPECT_EQ(h.plans[3][0].status, +afm::plan_reply_t::STATUS_GOAL_OUTSIDE);
    EXPECT_EQ(h.plans[4][0].status, +afm::plan_reply_t::STATUS_UNKNOWN_AFFORDANCE);
    EXPECT_EQ(h.plans[5][0].status, +afm::plan_reply_t::STATUS_BAD_REQUEST);
    EXPECT_EQ(h.plans[0][0].status, +afm::plan_reply_t::STATUS_BAD_REQUEST);
    EXPECT_EQ(h.plans[6][0].status, +afm::plan_reply_t::STATUS_WRONG_FRAME);
    EXPECT_EQ(h.plans[2][0].strategy, -1); // plan_reply_t.lcm: -1 unless OK
    EXPECT_EQ(h.plans[2][0].shortest_length, -1.0f);
    EXPECT_TRUE(ok.strategy == afm::plan_request_t::STRATEGY_SHORTEST ||
                ok.strategy == afm::plan_request_t::STRATEGY_MIN_DISTRACTION);

    // A human detection on task 1 replans it (Alg. 3).
    afm::human_detection_t d{};
    d.request_id = 11;
    d.plan_request_id = 1;
    d.frame = "map";
    d.robot_x = a[0], d.robot_y = a[1];
    d.sensor_range = -1;
    d.center = afm::human_detection_t::CENTER_ROBOT;
    h.publish("AFM_HUMANS", d);
    d.request_id = 13; // the detection's own range
    d.sensor_range = 5;
    h.publish("AFM_HUMANS", d);
    d.request_id = 14;
    d.sensor_range = NAN;
    h.publish("AFM_HUMANS", d);
    d.sensor_range = -1;
    d.request_id = 12;
    d.plan_request_id = 999;
    h.publish("AFM_HUMANS", d);
    ASSERT_TRUE(h.wait([&] { return h.plans.count(11) && h.plans.count(12) && h.plans.count(13) && h.plans.count(14); }, 30));
    EXPECT_EQ(h.plans[11][0].status, +afm::plan_reply_t::STATUS_OK) << h.plans[11][0].message;
    EXPECT_EQ(h.plans[11][0].strategy, ok.strategy); // the task's path, replanned
    EXPECT_EQ(h.plans[13][0].status, +afm::plan_reply_t::STATUS_OK) << h.plans[13][0].message;
    EXPECT_EQ(h.plans[14][0].status, +afm::plan_reply_t::STATUS_BAD_REQUEST);
    EXPECT_NE(h.plans[14][0].message.find("sensor_range"), std::string::npos) << h.plans[14][0].message;
    EXPECT_EQ(h.plans[12][0].status, +afm::plan_reply_t::STATUS_UNKNOWN_PLAN);

    afm::search_request_t s{};
    s.request_id = 21;
    s.frame = "map";
    s.max_viewpoints = -1, s.min_separation = -1, s.min_relative = -1, s.w = -1;
    s.start_x = a[0], s.start_y = a[1];
    h.publish("AFM_SEARCH_REQUEST", s);
    s.request_id = 22;
    s.object = "unicorn";
    h.publish("AFM_SEARCH_REQUEST", s);
    ASSERT_TRUE(h.wait([&] { return h.searches.count(21) && h.searches.count(22); }, 30));
    const afm::search_reply_t &sr = h.searches[21][0];
    EXPECT_TRUE(sr.status == +afm::search_reply_t::STATUS_OK || sr.status == +afm::search_reply_t::STATUS_NO_VIEWPOINT)
        << sr.message;
    if (sr.status == afm::search_reply_t::STATUS_OK) {
        EXPECT_GT(sr.nviewpoints, 0);
        EXPECT_EQ(sr.tour.size(), static_cast<size_t>(sr.ntour));
    }
    EXPECT_EQ(h.searches[22][0].status, +afm::search_reply_t::STATUS_UNKNOWN_OBJECT);
}

TEST(Afmd, AFullRequestQueueAnswersBusyStillOneReplyEach) {
    afmd::Config c;
    c.request_queue = 1;
    Harness h(c);
    for (int64_t id = 100; id < 160; ++id)
        h.publish("AFM_PLAN_REQUEST", plan_request(id, 0, 0, 1, 1));
    ASSERT_TRUE(h.wait([&] { return h.plans.size() == 60; }, 30)) << h.plans.size() << " replies";
    int busy = 0;
    for (auto &[id, replies] : h.plans) {
        EXPECT_EQ(replies.size(), 1u) << "request " << id;
        busy += replies[0].status == afm::plan_reply_t::STATUS_BUSY;
        EXPECT_TRUE(replies[0].status == +afm::plan_reply_t::STATUS_BUSY ||
                    replies[0].status == afm::plan_reply_t::STATUS_NO_MAP);
    }
    EXPECT_GT(busy, 0); // a queue of one cannot hold a burst of 60
}

TEST(Afmd, RestartRestoresTheMapFromItsSnapshot) {
    char dir[] = "/tmp/afmd-state-XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    afmd::Config c;
    c.state_dir = dir;
    afm::affordance_grid_t before;
    {
        Harness h(c);
        feed_room(h);
        ASSERT_TRUE(h.wait([&] { return h.grids.count("sitting-working") > 0; }, 10));
        before = h.grids["sitting-working"];
        h.stop(); // SIGTERM's path: snapshot, then exit
    }
    // A torn temporary file from a killed snapshot must not matter.
    const std::string junk = std::string(dir) + "/map.ot.tmp.12345.0";
    FILE *f = std::fopen(junk.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("# Octomap OcTree file\nid OcTree\nsize 99\nres 0.05\ndata\n", f);
    std::fclose(f);
    c.publish_period = 0.2;
    Harness h(c);
    ASSERT_TRUE(h.wait([&] { return h.have_status && h.status.state == afm::status_t::STATE_READY; }, 10));
    ASSERT_TRUE(h.wait([&] { return h.grids.count("sitting-working") > 0; }, 10));
    const afm::affordance_grid_t &after = h.grids["sitting-working"];
    EXPECT_EQ(after.nx, before.nx);
    EXPECT_EQ(after.ny, before.ny);
    EXPECT_EQ(after.likelihood, before.likelihood);
    EXPECT_NE(access(junk.c_str(), F_OK), 0) << "stale temporary left behind";
    h.stop();
    std::remove((std::string(dir) + "/map.ot").c_str());
    rmdir(dir);
}

namespace {

// The names in dir that start with prefix.
std::vector<std::string> files_starting(const std::string &dir, const std::string &prefix) {
    std::vector<std::string> out;
    if (DIR *d = opendir(dir.c_str())) {
        while (dirent *e = readdir(d))
            if (std::string(e->d_name).rfind(prefix, 0) == 0)
                out.push_back(e->d_name);
        closedir(d);
    }
    return out;
}

} // namespace

// A snapshot afmd cannot read (garbage, or a good one cut short as a disk
// fault leaves it) is refused with an error naming the file, moved aside
// unchanged, and afmd starts without it and snapshots anew.
TEST(Afmd, ACorruptOrTruncatedSnapshotIsMovedAsideAndAfmdStarts) {
    char dir[] = "/tmp/afmd-state-XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    const std::string snap = std::string(dir) + "/map.ot";
    afmd::Config c;
    c.state_dir = dir;
    {
        Harness h(c);
        feed_room(h);
        h.stop();
    }
    std::string good;
    {
        std::ifstream in(snap, std::ios::binary);
        good.assign(std::istreambuf_iterator<char>(in), {});
    }
    ASSERT_GT(good.size(), 1000u);
    const std::string bad[] = {"# Octomap OcTree file\nid OcTree\nsize 99\nres 0.05\ndata\n garbage",
                               good.substr(0, good.size() / 2)};
    for (const std::string &bytes : bad) {
        SCOPED_TRACE(bytes.size());
        for (const std::string &f : files_starting(dir, "map.ot.refused."))
            std::remove((std::string(dir) + "/" + f).c_str());
        {
            std::ofstream out(snap, std::ios::binary | std::ios::trunc);
            out << bytes;
        }
        Harness h(c);
        ASSERT_TRUE(h.wait([&] { return h.have_status; }, 10));
        {
            std::lock_guard<std::mutex> l(h.mu);
            EXPECT_EQ(h.status.state, +afm::status_t::STATE_NO_MAP);
            EXPECT_GE(h.status.errors, 1);
            EXPECT_NE(h.status.last_error.find("snapshot refused: "), std::string::npos) << h.status.last_error;
            EXPECT_NE(h.status.last_error.find(snap), std::string::npos) << h.status.last_error;
        }
        const auto aside = files_starting(dir, "map.ot.refused.");
        ASSERT_EQ(aside.size(), 1u);
        std::ifstream in(std::string(dir) + "/" + aside[0], std::ios::binary);
        EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), bytes) << "moved aside unchanged";
        EXPECT_NE(access(snap.c_str(), F_OK), 0);
        feed_room(h); // and it runs: a new map, a new snapshot on stop
        h.stop();
        EXPECT_EQ(access(snap.c_str(), F_OK), 0);
    }
    for (const std::string &f : files_starting(dir, "map.ot"))
        std::remove((std::string(dir) + "/" + f).c_str());
    rmdir(dir);
}

// The first SIGINT or SIGTERM asks the daemon to stop; a second exits at
// once with 128 + its number (in a child process: it really exits).
TEST(Afmd, ASecondStopSignalExitsAtOnce) {
    for (int second : {SIGINT, SIGTERM}) {
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            afmd::install_stop_signals();
            std::raise(SIGINT);
            std::raise(second);
            _exit(0); // not reached when the second signal forces the exit
        }
        int st = 0;
        ASSERT_EQ(waitpid(pid, &st, 0), pid);
        ASSERT_TRUE(WIFEXITED(st)) << "killed by a signal instead of exiting";
        EXPECT_EQ(WEXITSTATUS(st), 128 + second);
    }
    // One signal only stops: the process carries on to its own exit.
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        afmd::install_stop_signals();
        std::raise(SIGTERM);
        _exit(7);
    }
    int st = 0;
    ASSERT_EQ(waitpid(pid, &st, 0), pid);
    ASSERT_TRUE(WIFEXITED(st));
    EXPECT_EQ(WEXITSTATUS(st), 7);
}
