// afmd's bus, worker and request threads (daemon.h).
#include "daemon.h"
#include "lcm_url.h"

#include "convert.h"
#include "dds.h"
#include "floor_check.h"
#include "log.h"

#include "afm/afm.h"

#include <lcmtypes/afm/status_t.hpp>
#include <lcmtypes/afm_check.h>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace afmd {

std::atomic<bool> Daemon::stop_{false};

namespace {

double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

// Removes temporary files a killed snapshot left behind (name.tmp.PID.N).
void remove_stale_temporaries(const std::string &dir, const std::string &base) {
    DIR *d = opendir(dir.c_str());
    if (!d)
        return;
    const std::string prefix = base + ".tmp.";
    while (dirent *e = readdir(d))
        if (std::strncmp(e->d_name, prefix.c_str(), prefix.size()) == 0)
            ::unlink((dir + "/" + e->d_name).c_str());
    closedir(d);
}

constexpr char kSnapshot[] = "map.ot";

// mkdir -p: false with errno set when a part cannot be made.
bool make_dirs(const std::string &path) {
    for (size_t i = 1; i <= path.size(); ++i)
        if (i == path.size() || path[i] == '/') {
            const std::string part = path.substr(0, i);
            if (mkdir(part.c_str(), 0777) != 0 && errno != EEXIST)
                return false;
        }
    return true;
}

} // namespace

WorldParams world_params(const Config &c) {
    WorldParams wp;
    wp.octree_resolution = c.octree_resolution;
    wp.occupancy_hysteresis = static_cast<float>(c.occupancy_hysteresis);
    wp.surface_margin = c.surface_margin;
    wp.margin_miss_scale = static_cast<float>(c.margin_miss_scale);
    wp.max_range = c.max_range;
    wp.map.nthreads = c.threads;
    wp.scene.bounds_quantum = c.bounds_quantum;
    if (std::isfinite(c.floor_z))
        wp.scene.floor_z = c.floor_z;
    return wp;
}

Daemon::Daemon(const Config &c)
    : cfg_(c), scans_(static_cast<size_t>(c.scan_queue)), requests_(static_cast<size_t>(c.request_queue)),
      answers_(c.frame, c.social_cost == "proxemic"), started_(Clock::now()) {
    stop_ = false; // a new daemon runs until the next stop()
    afm_model_t *m = nullptr;
    if (afm_model_load(c.model.c_str(), &m) != AFM_OK)
        throw std::runtime_error(std::string("model: ") + afm_error_detail());
    model_.reset(m);
    world_ = std::make_unique<World>(model_.get(), world_params(c));
    if (!c.state_dir.empty()) {
        if (!make_dirs(c.state_dir))
            throw std::runtime_error(c.state_dir + ": cannot create the state directory: " + std::strerror(errno));
        remove_stale_temporaries(c.state_dir, kSnapshot);
        restore(c.state_dir + "/" + kSnapshot);
    }
    if (!c.write_map.empty() && !make_dirs(c.write_map))
        throw std::runtime_error(c.write_map + ": cannot create the --write-map directory: " + std::strerror(errno));
    if (c.dds)
        dds_ = std::make_unique<DdsPublisher>(c.dds_domain);
    const std::string url = url_with_buffer(c.lcm_url, c.recv_buf_size);
    replay_ = url.rfind("file://", 0) == 0;
    lcm_ = std::make_unique<lcm::LCM>(url);
    if (!lcm_->good())
        throw std::runtime_error("LCM: cannot open '" + url + "'");
    // LCM's C API: its C++ raw-handler subscription casts in a way UBSan
    // rejects (lcm-cpp-impl.hpp, LCMMHUntypedSubscription, LCM 1.3.1).
    // LCM drops what a subscription's queue cannot hold, silently. Scans
    // are large and superseded by the next: --lcm-queue of them. Requests
    // are small and each must be answered: room for a burst far beyond the
    // request queue (the excess is answered STATUS_BUSY, not lost).
    const int request_lcm_queue = request_lcm_queue_capacity(c);
    const char *subs[] = {"SCAN", "PLAN_REQUEST", "SEARCH_REQUEST", "HUMANS"};
    for (const char *s : subs) {
        lcm_subscription_t *sub = lcm_subscribe(lcm_->getUnderlyingLCM(), channel(s).c_str(), &Daemon::on_raw, this);
        if (!sub)
            throw std::runtime_error("LCM: cannot subscribe to " + channel(s));
        lcm_subscription_set_queue_capacity(sub, std::string(s) == "SCAN" ? c.lcm_queue : request_lcm_queue);
    }
    log_info("listening on %s with model %s (%zu affordances)", url.c_str(), c.model.c_str(),
             afm_model_count(model_.get()));
}

Daemon::~Daemon() {
    scans_.close();
    requests_.close();
    if (worker_.joinable())
        worker_.join();
    if (requester_.joinable())
        requester_.join();
}

void Daemon::stop() { stop_.store(true); }

int64_t Daemon::now_utime() const {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

void Daemon::note_error(const std::string &what) {
    ++errors_;
    std::lock_guard<std::mutex> l(error_mu_);
    last_error_ = what;
    last_error_utime_ = now_utime();
    log_warn("%s", what.c_str());
}

template <typename T> bool Daemon::decode(const lcm_recv_buf_t *rbuf, const char *type, T &out) {
    char why[200];
    if (afm_lcm_check(type, rbuf->data, rbuf->data_size, why, sizeof why) != 0 ||
        out.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) {
        ++messages_rejected_;
        note_error(std::string("rejected a message that is not a valid ") + type + ": " + why);
        return false;
    }
    return true;
}

void Daemon::on_raw(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
    static_cast<Daemon *>(user)->on_message(rbuf, channel);
}

void Daemon::on_message(const lcm_recv_buf_t *rbuf, const std::string &ch) {
    const auto now = Clock::now();
    if (ch == channel("SCAN")) {
        ScanJob job{{}, now};
        if (!decode(rbuf, "afm.scan_t", job.msg))
            return;
        ++scans_received_;
        if (replay_)
            scans_.push_wait(std::move(job)); // a log loses nothing
        else if (scans_.push_drop_oldest(std::move(job)))
            ++scans_dropped_;
        return;
    }
    RequestJob job{afm::plan_request_t{}, now};
    if (ch == channel("PLAN_REQUEST")) {
        afm::plan_request_t r;
        if (!decode(rbuf, "afm.plan_request_t", r))
            return;
        job.req = std::move(r);
    } else if (ch == channel("SEARCH_REQUEST")) {
        afm::search_request_t r;
        if (!decode(rbuf, "afm.search_request_t", r))
            return;
        job.req = std::move(r);
    } else if (ch == channel("HUMANS")) {
        afm::human_detection_t r;
        if (!decode(rbuf, "afm.human_detection_t", r))
            return;
        ++detections_received_;
        job.req = std::move(r);
    } else {
        return;
    }
    ++requests_received_;
    Request copy = job.req;
    if (!requests_.try_push(std::move(job)))
        refuse_busy(copy);
}

void Daemon::refuse_busy(const Request &r) {
    const std::string msg = "request queue full (" + std::to_string(requests_.capacity()) + "): try again";
    ++replies_error_;
    using afm::plan_reply_t, afm::search_reply_t;
    if (auto *p = std::get_if<afm::plan_request_t>(&r))
        publish_reply("PLAN_REPLY", reply_for<plan_reply_t>(p->request_id, plan_reply_t::STATUS_BUSY, msg));
    else if (auto *s = std::get_if<afm::search_request_t>(&r))
        publish_reply("SEARCH_REPLY", reply_for<search_reply_t>(s->request_id, search_reply_t::STATUS_BUSY, msg));
    else if (auto *h = std::get_if<afm::human_detection_t>(&r); h && h->request_id != 0)
        publish_reply("PLAN_REPLY", reply_for<plan_reply_t>(h->request_id, plan_reply_t::STATUS_BUSY, msg));
}

template <typename Reply> void Daemon::publish_reply(const char *name, Reply r, const ReplyTiming *timing) {
    r.utime = now_utime();
    if (timing) {
        r.queue_ms = timing->queue_ms;
        r.planning_ms = static_cast<float>(ms_between(timing->t0, Clock::now()));
        timing->latency.add(r.planning_ms);
        (r.status == Reply::STATUS_OK ? replies_ok_ : replies_error_)++;
    }
    lcm_->publish(channel(name), &r);
}

void Daemon::integrate(ScanJob &job) {
    ScanLimits lim;
    lim.frame = cfg_.frame;
    lim.max_points = cfg_.max_scan_points;
    lim.max_range = cfg_.max_range;
    lim.max_extent = cfg_.max_extent;
    Scan scan;
    int64_t bad = 0;
    const std::string why = scan_from_message(job.msg, lim, scan, &bad);
    points_rejected_ += bad;
    if (!why.empty()) {
        ++scans_rejected_;
        note_error("rejected a scan: " + why);
        return;
    }
    check_scan_floor(scan);
    Update u;
    try {
        u = world_->integrate(scan);
    } catch (const std::exception &e) {
        ++scans_rejected_;
        note_error(std::string("scan not integrated: ") + e.what());
        return;
    }
    if (!u.changed) {
        ++scans_processed_;
        return;
    }
    ++map_updates_;
    dirty_ = true;
    publish_map(scan.utime);
    ++scans_processed_; // after the grids: whoever sees the count can expect them sent

    if (!cfg_.write_map.empty())
        write_map();
    const double ms = ms_between(job.received, Clock::now());
    scan_to_grid_.add(ms);
    log_info("scan %lld: %s update in %.1f ms (octree %.1f, scene %.1f, map %.1f)",
              static_cast<long long>(scan.utime), u.full ? "full" : "region", ms, u.ms_octree, u.ms_scene, u.ms_map);
}

void Daemon::check_scan_floor(const Scan &scan) {
    FloorCheckParams p;
    p.max_tilt = cfg_.floor_check;
    double map_floor = NAN;
    afm_scene_info_t info;
    if (world_->scene() && afm_scene_info(world_->scene(), &info) == AFM_OK)
        map_floor = info.floor_z;
    const FloorVerdict v = check_floor(scan, map_floor, p);
    if (!v.disagrees)
        return;
    ++scans_floor_off_;
    note_error("scan " + std::to_string(scan.utime) + ": " + v.why + " (integrated all the same; " +
               std::to_string(scans_floor_off_.load()) + " such scans)");
}

void Daemon::publish_map(int64_t utime) {
    if (!world_->has_map())
        return;
    const afm_map_t *map = world_->map();
    for (size_t a = 0; a < afm_map_count(map); ++a) {
        afm::affordance_grid_t g = grid_message(map, a, utime, cfg_.frame);
        lcm_->publish(grid_channel(cfg_.channel_prefix, g.affordance), &g);
        if (dds_) {
            try {
                dds_->publish(g);
            } catch (const std::exception &e) {
                note_error(std::string("DDS: ") + e.what());
            }
        }
    }
    afm::skeleton_map_t s = skeleton_message(map, utime, cfg_.frame);
    lcm_->publish(channel("SKELETONS"), &s);
    map_utime_ = utime;
    try {
        std::shared_ptr<const View> v = make_view(map, world_->scene(), cfg_.robot_radius, utime);
        const afm::obstacle_grid_t o = obstacle_message(v->raw_obstacles.g, v->band_min, v->band_max, utime, cfg_.frame);
        lcm_->publish(channel("OBSTACLES"), &o);
        std::lock_guard<std::mutex> l(view_mu_);
        view_ = std::move(v);
    } catch (const std::exception &e) {
        note_error(e.what());
    }
}

void Daemon::restore(const std::string &path) {
    try {
        if (!world_->load(path))
            return;
    } catch (const std::exception &e) {
        // A snapshot afmd cannot read (torn by a disk fault, written by
        // another resolution, edited by hand) is moved aside, never
        // overwritten: whoever looks into it later still has it.
        const std::string aside = path + ".refused." + std::to_string(now_utime() / 1000000);
        if (std::rename(path.c_str(), aside.c_str()) != 0)
            throw std::runtime_error(std::string(e.what()) + "; and it cannot be moved aside to " + aside + ": " +
                                     std::strerror(errno));
        note_error(std::string("snapshot refused: ") + e.what() + "; moved to " + aside + ", starting without it");
        return;
    }
    log_info("restored %s (%zu OctoMap nodes)%s", path.c_str(), world_->octree().size(),
             world_->has_map() ? "" : ", nothing occupied yet");
    if (world_->has_map())
        view_ = make_view(world_->map(), world_->scene(), cfg_.robot_radius, 0);
}

void Daemon::snapshot(const char *why) {
    if (cfg_.state_dir.empty() || !dirty_.exchange(false))
        return;
    const auto t0 = Clock::now();
    try {
        world_->save(cfg_.state_dir + "/" + kSnapshot);
        log_info("snapshot (%s) in %.0f ms", why, ms_between(t0, Clock::now()));
    } catch (const std::exception &e) {
        dirty_ = true;
        note_error(std::string("snapshot failed: ") + e.what());
    }
}

void Daemon::worker_loop() {
    auto last_snapshot = Clock::now(), last_publish = Clock::now();
    // Runs until stop(), or, replaying a log, until the closed queue is empty.
    while (replay_ ? !(scans_.closed() && scans_.size() == 0) : !stop_) {
        if (auto job = scans_.pop(std::chrono::milliseconds(100))) {
            integrate(*job);
            if (map_utime_ != 0)
                last_publish = Clock::now();
        }
        const auto now = Clock::now();
        if (ms_between(last_publish, now) >= cfg_.publish_period * 1000) {
            publish_map(map_utime_);
            last_publish = now;
        }
        if (ms_between(last_snapshot, now) >= cfg_.snapshot_period * 1000) {
            snapshot("periodic");
            last_snapshot = now;
        }
    }
    snapshot("stopping");
    if (!cfg_.write_map.empty())
        write_map();
}

void Daemon::write_map() {
    if (!world_->has_map())
        return;
    if (afm_map_save(world_->map(), cfg_.write_map.c_str()) != AFM_OK)
        note_error(std::string("--write-map: ") + afm_error_detail());
}

void Daemon::request_loop() {
    while (!stop_) {
        auto job = requests_.pop(std::chrono::milliseconds(100));
        if (!job)
            continue;
        std::shared_ptr<const View> view;
        {
            std::lock_guard<std::mutex> l(view_mu_);
            view = view_;
        }
        const auto t0 = Clock::now();
        const float queue_ms = static_cast<float>(ms_between(job->received, t0));
        const ReplyTiming plan_timing{queue_ms, t0, plan_ms_}, search_timing{queue_ms, t0, search_ms_};
        if (auto *p = std::get_if<afm::plan_request_t>(&job->req)) {
            publish_reply("PLAN_REPLY", answers_.plan(view.get(), *p), &plan_timing);
        } else if (auto *s = std::get_if<afm::search_request_t>(&job->req)) {
            publish_reply("SEARCH_REPLY", answers_.search(view.get(), *s), &search_timing);
        } else if (auto *h = std::get_if<afm::human_detection_t>(&job->req)) {
            afm::plan_reply_t r = answers_.humans(view.get(), *h);
            if (h->request_id == 0)
                continue; // a detection nobody waits an answer for
            publish_reply("PLAN_REPLY", std::move(r), &plan_timing);
        }
    }
}

void Daemon::publish_status(int8_t state) {
    afm::status_t s{};
    s.utime = now_utime();
    s.version = afm_version();
    s.pid = static_cast<int32_t>(::getpid());
    s.uptime_s = ms_between(started_, Clock::now()) / 1000;
    s.period_ms = 1000;
    s.state = state;
    s.frame = cfg_.frame;
    s.model = cfg_.model;
    s.scans_received = scans_received_;
    s.scans_processed = scans_processed_;
    s.scans_dropped = scans_dropped_;
    s.scans_rejected = scans_rejected_;
    s.points_rejected = points_rejected_;
    s.requests_received = requests_received_;
    s.replies_ok = replies_ok_;
    s.replies_error = replies_error_;
    s.detections_received = detections_received_;
    s.messages_rejected = messages_rejected_;
    s.map_updates = map_updates_;
    s.map_utime = map_utime_;
    s.scan_queue_depth = static_cast<int32_t>(scans_.size());
    s.scan_queue_capacity = static_cast<int32_t>(scans_.capacity());
    s.request_queue_depth = static_cast<int32_t>(requests_.size());
    s.request_queue_capacity = static_cast<int32_t>(requests_.capacity());
    scan_to_grid_.get(s.scan_to_grid_ms_mean, s.scan_to_grid_ms_max);
    plan_ms_.get(s.plan_ms_mean, s.plan_ms_max);
    search_ms_.get(s.search_ms_mean, s.search_ms_max);
    s.errors = errors_;
    {
        std::lock_guard<std::mutex> l(error_mu_);
        s.last_error = last_error_;
        s.last_error_utime = last_error_utime_;
    }
    lcm_->publish(channel("STATUS"), &s);
}

int Daemon::run() {
    worker_ = std::thread([this] { worker_loop(); });
    requester_ = std::thread([this] { request_loop(); });
    auto last_status = Clock::now() - std::chrono::seconds(1);
    while (!stop_) {
        const auto now = Clock::now();
        if (ms_between(last_status, now) >= 1000) {
            bool ready;
            {
                std::lock_guard<std::mutex> l(view_mu_);
                ready = view_ != nullptr;
            }
            publish_status(ready ? afm::status_t::STATE_READY : afm::status_t::STATE_NO_MAP);
            last_status = now;
        }
        if (lcm_->handleTimeout(100) < 0 && !stop_ && errno != EINTR) { // a signal interrupts the wait
            if (replay_) {
                log_info("the log has ended");
                break;
            }
            note_error(std::string("LCM: handle failed (") + std::strerror(errno) + "); stopping");
            stop_ = true;
        }
    }
    scans_.close(); // replaying: the worker drains what is queued
    worker_.join();
    stop_ = true;
    requests_.close();
    requester_.join();
    publish_status(afm::status_t::STATE_STOPPING);
    log_info("stopped: %lld scans integrated, %lld dropped, %lld rejected, %lld with a floor off level",
             static_cast<long long>(scans_processed_.load()), static_cast<long long>(scans_dropped_.load()),
             static_cast<long long>(scans_rejected_.load()), static_cast<long long>(scans_floor_off_.load()));
    return 0;
}

} // namespace afmd
