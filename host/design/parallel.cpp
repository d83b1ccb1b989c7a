#include "host/design/parallel.hpp"

#include <chrono>

namespace lazo {
namespace design {

unsigned defaultThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : n;
}

void parallelFor(size_t n, unsigned threads, const std::function<void(size_t)>& fn,
                 const std::function<void(size_t)>& progress) {
  if (threads == 0) threads = defaultThreads();
  if (threads > n) threads = static_cast<unsigned>(n == 0 ? 1 : n);
  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  const auto worker = [&] {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= n || failed) return;
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
      done.fetch_add(1);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  size_t reported = static_cast<size_t>(-1);
  if (progress) {
    // The calling thread reports and the pool (plus one more worker) does the work.
    std::thread last(worker);
    while (done.load() < n && !failed) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      reported = done.load();
      progress(reported);
    }
    last.join();
  } else {
    worker();
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (progress && reported != done.load()) progress(done.load());
}

}  // namespace design
}  // namespace lazo
