// parallel_for: a range split into contiguous parts, one thread each. For
// loops whose iterations are independent; which thread runs which part
// never changes a result. Header only; used by the library and by afmd.
#ifndef AFM_SUPPORT_PARALLEL_H
#define AFM_SUPPORT_PARALLEL_H

#include <algorithm>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace afm_support {

// The threads to use for nthreads (<= 0: every core), at least 1.
inline int thread_count(int nthreads) {
    return nthreads > 0 ? nthreads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Runs fn(begin, end, worker) over [0, units) split into `workers`
// contiguous ranges, worker 0 on the calling thread. If a thread cannot be
// started, its range runs on the calling thread instead: slower, same
// result. An exception thrown by any range is rethrown here, after every
// thread has joined (the first one, by worker).
template <typename Fn> void parallel_for(size_t units, int workers, const Fn &fn) {
    const size_t t = std::min(static_cast<size_t>(std::max(workers, 1)), units);
    if (t <= 1) {
        if (units > 0)
            fn(size_t(0), units, 0);
        return;
    }
    std::vector<std::exception_ptr> errors(t);
    auto run = [&](size_t b, size_t e, size_t i) {
        try {
            fn(b, e, static_cast<int>(i));
        } catch (...) {
            errors[i] = std::current_exception();
        }
    };
    std::vector<std::thread> threads;
    threads.reserve(t - 1);
    for (size_t i = 1; i < t; ++i) {
        const size_t b = units * i / t, e = units * (i + 1) / t;
        try {
            threads.emplace_back(run, b, e, i);
        } catch (const std::system_error &) {
            run(b, e, i);
        }
    }
    run(0, units / t, 0);
    for (std::thread &th : threads)
        th.join();
    for (const std::exception_ptr &e : errors)
        if (e)
            std::rethrow_exception(e);
}

} // namespace afm_support

#endif
