#pragma once
/// Runs fn(i) for i in [0, n) on worker threads (std::thread), each taking the next index from a
/// shared counter. fn must be safe to call concurrently for different i. The first exception a
/// worker throws is rethrown in the caller after all workers have stopped.
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace lazo {
namespace design {

/// Worker count for `threads` == 0: std::thread::hardware_concurrency() (at least 1).
unsigned defaultThreads();

/// progress, when set, is called from the calling thread about every 100 ms with the count of
/// finished items (and once at the end).
void parallelFor(size_t n, unsigned threads, const std::function<void(size_t)>& fn,
                 const std::function<void(size_t)>& progress = {});

}  // namespace design
}  // namespace lazo
