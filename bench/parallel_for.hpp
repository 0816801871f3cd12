// Runs a loop body on two threads (the benchmark programs over trials and profiles).
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace clino::bench {

// Runs `f(i)` for i in [0, n) on two threads; the last exception thrown is rethrown.
inline void parallel_for(std::size_t n, const std::function<void(std::size_t)>& f) {
    std::exception_ptr error;
    std::vector<std::thread> pool;
    std::atomic<std::size_t> next{0};
    std::mutex m;
    for (int k = 0; k < 2; ++k)
        pool.emplace_back([&] {
            for (std::size_t i; (i = next++) < n;) {
                try {
                    f(i);
                } catch (...) {
                    std::lock_guard<std::mutex> lock(m);
                    error = std::current_exception();
                }
            }
        });
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace clino::bench
