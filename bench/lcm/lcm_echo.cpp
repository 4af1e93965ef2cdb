// Bare LCM round trips: see lcm_echo.h.
#include "lcm_echo.h"

#include <chrono>
#include <cstring>

namespace afm_lcm {
namespace {

uint64_t read_seq(const void *data) {
    uint64_t v = 0;
    const auto *p = static_cast<const uint8_t *>(data);
    for (int i = 7; i >= 0; --i)
        v = (v << 8) | p[i];
    return v;
}

void write_seq(uint8_t *p, uint64_t v) {
    for (int i = 0; i < 8; ++i)
        p[i] = uint8_t(v >> (8 * i));
}

// Answers one ping: copies its sequence number into reply (resized to
// reply_bytes, or to the ping's size when 0) and publishes it.
int answer(lcm_t *lcm, const std::string &out, size_t reply_bytes, std::vector<uint8_t> &reply,
           const lcm_recv_buf_t *rbuf) {
    if (reply_bytes == 0)
        return lcm_publish(lcm, out.c_str(), rbuf->data, rbuf->data_size);
    reply.resize(reply_bytes);
    if (rbuf->data_size >= 8)
        std::memcpy(reply.data(), rbuf->data, 8);
    return lcm_publish(lcm, out.c_str(), reply.data(), unsigned(reply.size()));
}

} // namespace

double now_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::unique_ptr<Echo> Echo::start(const std::string &url, const std::string &in, const std::string &out,
                                  size_t reply_bytes, std::string *error) {
    if (reply_bytes != 0 && reply_bytes < 8) {
        if (error)
            *error = "reply_bytes must be 0 or >= 8";
        return nullptr;
    }
    std::unique_ptr<Echo> e(new Echo());
    e->out_ = out;
    e->reply_bytes_ = reply_bytes;
    e->lcm_ = lcm_create(url.c_str());
    if (e->lcm_ == nullptr) {
        if (error)
            *error = "lcm_create(\"" + url + "\") failed";
        return nullptr;
    }
    e->sub_ = lcm_subscribe(e->lcm_, in.c_str(), &Echo::on_message, e.get());
    if (e->sub_ == nullptr) {
        if (error)
            *error = "lcm_subscribe(\"" + in + "\") failed";
        return nullptr; // ~Echo destroys the lcm_t
    }
    lcm_get_fileno(e->lcm_); // udpm:// opens its receive socket lazily
    e->thread_ = std::thread([p = e.get()] { p->run(); });
    return e;
}

Echo::~Echo() {
    stop_ = true;
    if (thread_.joinable())
        thread_.join();
    if (lcm_ != nullptr) {
        if (sub_ != nullptr)
            lcm_unsubscribe(lcm_, sub_);
        lcm_destroy(lcm_);
    }
}

void Echo::run() {
    // lcm_handle_timeout, so that stop_ is seen within 50 ms.
    while (!stop_.load())
        lcm_handle_timeout(lcm_, 50);
}

void Echo::on_message(const lcm_recv_buf_t *rbuf, const char *, void *user) {
    auto *e = static_cast<Echo *>(user);
    if (answer(e->lcm_, e->out_, e->reply_bytes_, e->reply_, rbuf) == 0)
        ++e->echoed_;
    else
        ++e->failed_;
}

std::unique_ptr<Pinger> Pinger::create(const std::string &url, const std::string &out, const std::string &in,
                                       bool inline_echo, size_t reply_bytes, std::string *error) {
    if (reply_bytes != 0 && reply_bytes < 8) {
        if (error)
            *error = "reply_bytes must be 0 or >= 8";
        return nullptr;
    }
    std::unique_ptr<Pinger> p(new Pinger());
    p->out_ = out;
    p->in_ = in;
    p->reply_bytes_ = reply_bytes;
    p->lcm_ = lcm_create(url.c_str());
    if (p->lcm_ == nullptr) {
        if (error)
            *error = "lcm_create(\"" + url + "\") failed";
        return nullptr;
    }
    p->reply_sub_ = lcm_subscribe(p->lcm_, in.c_str(), &Pinger::on_reply, p.get());
    if (p->reply_sub_ == nullptr) {
        if (error)
            *error = "lcm_subscribe(\"" + in + "\") failed";
        return nullptr;
    }
    lcm_get_fileno(p->lcm_); // udpm:// opens its receive socket lazily
    if (inline_echo) {
        p->echo_sub_ = lcm_subscribe(p->lcm_, out.c_str(), &Pinger::on_ping, p.get());
        if (p->echo_sub_ == nullptr) {
            if (error)
                *error = "lcm_subscribe(\"" + out + "\") failed";
            return nullptr;
        }
    }
    return p;
}

Pinger::~Pinger() {
    if (lcm_ == nullptr)
        return;
    if (echo_sub_ != nullptr)
        lcm_unsubscribe(lcm_, echo_sub_);
    if (reply_sub_ != nullptr)
        lcm_unsubscribe(lcm_, reply_sub_);
    lcm_destroy(lcm_);
}

void Pinger::on_reply(const lcm_recv_buf_t *rbuf, const char *, void *user) {
    auto *p = static_cast<Pinger *>(user);
    if (rbuf->data_size >= 8 && read_seq(rbuf->data) == p->seq_) {
        p->answered_ = true;
        p->last_reply_bytes_ = rbuf->data_size;
    }
}

void Pinger::on_ping(const lcm_recv_buf_t *rbuf, const char *, void *user) {
    auto *p = static_cast<Pinger *>(user);
    answer(p->lcm_, p->in_, p->reply_bytes_, p->echo_reply_, rbuf);
}

double Pinger::round_trip(size_t request_bytes, int timeout_ms) {
    if (request_bytes < 8)
        request_bytes = 8;
    ping_.resize(request_bytes);
    write_seq(ping_.data(), ++seq_);
    answered_ = false;
    const double t0 = now_seconds();
    const double deadline = t0 + timeout_ms / 1000.0;
    if (lcm_publish(lcm_, out_.c_str(), ping_.data(), unsigned(ping_.size())) != 0)
        return -1;
    while (!answered_) {
        const double left = deadline - now_seconds();
        if (left <= 0)
            return -1;
        // memq:// never blocks here: its messages are queued already.
        if (lcm_handle_timeout(lcm_, int(left * 1000) + 1) < 0)
            return -1;
    }
    return now_seconds() - t0;
}

bool Pinger::wait_for_echo(size_t request_bytes, int wait_ms) {
    const double deadline = now_seconds() + wait_ms / 1000.0;
    do {
        if (round_trip(request_bytes, 100) >= 0)
            return true;
    } while (now_seconds() < deadline);
    return false;
}

} // namespace afm_lcm
