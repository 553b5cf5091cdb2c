#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace marl {

/// Two independent pieces of work at once: `run(first, second)` does `first` on the caller's
/// thread while a worker that lives as long as this object does `second`, and returns when both
/// are done. Without the worker (threads < 2) it does `first`, then `second`, so the two must
/// touch disjoint state: then the result is the same for any thread count. An exception of either
/// is rethrown once both have finished, `first`'s before `second`'s, as on one thread (where
/// `second` does not start after `first` threw).
class Overlap {
 public:
  /// A worker when `threads` is 2 or more.
  explicit Overlap(int threads);
  ~Overlap();
  Overlap(const Overlap&) = delete;             ///< the worker holds `this`
  Overlap& operator=(const Overlap&) = delete;  ///< the worker holds `this`

  /// Whether there is a worker (else run() does one piece after the other).
  bool concurrent() const { return worker_.joinable(); }
  /// `first` on this thread and `second` on the worker at once (or one after the other), back
  /// when both are done; rethrows `first`'s exception, else `second`'s.
  void run(const std::function<void()>& first, const std::function<void()>& second);

 private:
  void work();

  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void()>* task_ = nullptr;
  std::exception_ptr error_;
  bool busy_ = false, stop_ = false;
};

}  // namespace marl
