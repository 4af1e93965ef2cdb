// Typed LCM subscriptions through LCM's C API, for afmctl, tests and
// benchmarks. lcm-cpp's own trampolines (LCM 1.3.1, lcm-cpp-impl.hpp:88
// and :108) call through a pointer UBSan reports as null; this does the
// same job in plain C++: the buffer is checked with afm_lcm_check before it
// is decoded (lcmtypes/afm_check.h), and a buffer that fails is skipped.
#ifndef AFMD_LCM_SUBSCRIBE_H
#define AFMD_LCM_SUBSCRIBE_H

#include <lcm/lcm.h>
#include <lcmtypes/afm_check.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace afmd {

// Owns subscriptions on one lcm_t; unsubscribes them when destroyed (before
// the lcm_t is).
class Subscriptions {
  public:
    explicit Subscriptions(lcm_t *lcm) : lcm_(lcm) {}
    ~Subscriptions() {
        for (auto &s : subs_)
            lcm_unsubscribe(lcm_, s->sub);
    }
    Subscriptions(const Subscriptions &) = delete;
    Subscriptions &operator=(const Subscriptions &) = delete;

    // Calls fn with each message of type T (an lcm-gen C++ type of package
    // afm) received on channels matching the regular expression channel.
    // queue > 0: LCM holds up to that many undelivered messages for it
    // (its default, 30, drops the rest of a burst). Returns false when LCM
    // refuses the subscription.
    template <typename T> bool add(const std::string &channel, std::function<void(const T &)> fn, int queue = 0) {
        auto s = std::make_unique<Sub>();
        s->deliver = [fn = std::move(fn)](const lcm_recv_buf_t *rbuf) {
            const std::string type = std::string("afm.") + T::getTypeName();
            if (afm_lcm_check(type.c_str(), rbuf->data, rbuf->data_size, nullptr, 0) != 0)
                return;
            T m;
            if (m.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0)
                return;
            fn(m);
        };
        s->sub = lcm_subscribe(lcm_, channel.c_str(), &Subscriptions::trampoline, s.get());
        if (!s->sub)
            return false;
        if (queue > 0)
            lcm_subscription_set_queue_capacity(s->sub, queue);
        subs_.push_back(std::move(s));
        return true;
    }

  private:
    struct Sub {
        std::function<void(const lcm_recv_buf_t *)> deliver;
        lcm_subscription_t *sub = nullptr;
    };
    static void trampoline(const lcm_recv_buf_t *rbuf, const char *, void *user) {
        static_cast<Sub *>(user)->deliver(rbuf);
    }
    lcm_t *lcm_;
    std::vector<std::unique_ptr<Sub>> subs_;
};

} // namespace afmd

#endif
