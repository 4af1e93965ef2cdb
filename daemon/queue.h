// A bounded queue between afmd's LCM thread and its workers. When full, a
// push drops the oldest item and says so, so the newest scan always wins
// and nothing blocks the thread that owns the lcm_t (STYLE.md: lcm-logger
// "Drop packet").
//
// Thread contract: thread-safe; any number of producers and consumers.
#ifndef AFMD_QUEUE_H
#define AFMD_QUEUE_H

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>

namespace afmd {

template <typename T> class BoundedQueue {
  public:
    explicit BoundedQueue(size_t capacity) : capacity_(capacity ? capacity : 1) {}

    // Appends item; when the queue was full, drops the oldest item first and
    // returns true. A closed queue drops item and returns true.
    bool push_drop_oldest(T item) {
        std::lock_guard<std::mutex> lock(mu_);
        if (closed_)
            return true;
        bool dropped = false;
        if (items_.size() >= capacity_) {
            items_.pop_front();
            dropped = true;
        }
        items_.push_back(std::move(item));
        cv_.notify_one();
        return dropped;
    }

    // Appends item, waiting while the queue is full (back-pressure, for
    // replaying a log where nothing may be lost). False when closed.
    bool push_wait(T item) {
        std::unique_lock<std::mutex> lock(mu_);
        space_.wait(lock, [&] { return closed_ || items_.size() < capacity_; });
        if (closed_)
            return false;
        items_.push_back(std::move(item));
        cv_.notify_one();
        return true;
    }

    // Appends item unless the queue is full or closed; returns whether it did.
    bool try_push(T item) {
        std::lock_guard<std::mutex> lock(mu_);
        if (closed_ || items_.size() >= capacity_)
            return false;
        items_.push_back(std::move(item));
        cv_.notify_one();
        return true;
    }

    // Waits up to timeout for an item. Empty when it timed out or the queue
    // is closed and drained.
    std::optional<T> pop(std::chrono::milliseconds timeout) {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait_for(lock, timeout, [&] { return closed_ || !items_.empty(); });
        if (items_.empty())
            return std::nullopt;
        T item = std::move(items_.front());
        items_.pop_front();
        space_.notify_one();
        return item;
    }

    // Wakes every waiter; later pushes are dropped, queued items still pop.
    void close() {
        std::lock_guard<std::mutex> lock(mu_);
        closed_ = true;
        cv_.notify_all();
        space_.notify_all();
    }

    size_t size() const {
        std::lock_guard<std::mutex> lock(mu_);
        return items_.size();
    }
    size_t capacity() const { return capacity_; }
    bool closed() const {
        std::lock_guard<std::mutex> lock(mu_);
        return closed_;
    }

  private:
    const size_t capacity_;
    mutable std::mutex mu_;
    std::condition_variable cv_, space_;
    std::deque<T> items_;
    bool closed_ = false;
};

} // namespace afmd

#endif
