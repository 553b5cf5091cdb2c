#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace marl {

/// The threads that `threads` asks for: itself when positive, else one per core.
inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

/// Calls f(t) for t in [0, threads) on that many threads (f(0) on the caller's) and waits; the
/// first exception of any of them is rethrown after all have finished. Results do not depend on
/// the thread count where each t writes its own part of the output, as every caller does.
template <typename F>
void parallel_for_threads(int threads, F&& f) {
  if (threads <= 1) {
    f(0);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back([&, t] {
      try {
        f(t);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
      }
    });
  }
  try {
    f(0);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& th : pool) th.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

/// A part [begin, end) of a range of work.
struct Share {
  std::size_t begin;  ///< the first index of the part
  std::size_t end;    ///< one past its last
};
/// The part of [0, n) that thread t of `threads` takes: contiguous, in order, sizes within one.
inline Share share_of(std::size_t n, int t, int threads) {
  const auto T = static_cast<std::size_t>(threads), ut = static_cast<std::size_t>(t);
  return {n * ut / T, n * (ut + 1) / T};
}

}  // namespace marl
