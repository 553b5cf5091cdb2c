#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "core/environment.hpp"
#include "core/rng.hpp"

namespace marl {

/// K copies of an environment stepped together, each on its own random stream (copy k draws
/// from substream(seed, k)), by a pool of threads that lives as long as the vector: copy k's
/// episode is the same whichever thread steps it, so results do not depend on the thread count.
/// A step leaves finished copies as they ended, so that a collector can read their last
/// observation (the s' of its transition); reset_finished() then starts their next episodes.
class VectorEnvironment {
 public:
  /// Makes one copy.
  using Factory = std::function<std::unique_ptr<Environment>()>;

  /// `copies` environments from `make`, stepped by `threads` threads (the caller's included).
  /// (0 threads: one per core; never more threads than copies.)
  VectorEnvironment(const Factory& make, int copies, std::uint64_t seed, int threads);
  /// Stops and joins the pool.
  ~VectorEnvironment();
  VectorEnvironment(const VectorEnvironment&) = delete;             ///< the pool holds `this`
  VectorEnvironment& operator=(const VectorEnvironment&) = delete;  ///< the pool holds `this`

  /// The number of copies.
  int size() const { return static_cast<int>(envs_.size()); }
  /// Agents per copy.
  int agents() const { return agents_; }
  /// Threads stepping the copies, the caller's included.
  int threads() const { return threads_; }
  /// Copy k, to observe.
  const Environment& env(int k) const { return *envs_[static_cast<std::size_t>(k)]; }
  /// Copy k.
  Environment& env(int k) { return *envs_[static_cast<std::size_t>(k)]; }

  /// Resets every copy (in parallel).
  void reset();
  /// Steps copy k with joint_actions[k * agents, (k + 1) * agents), writing its rewards at the
  /// same place and its status at status[k].
  void step(std::span<const int> joint_actions, std::span<double> rewards,
            std::span<StepStatus> status);
  /// Resets (in parallel) every copy whose status says its episode ended.
  void reset_finished(std::span<const StepStatus> status);

 private:
  void run(const std::function<void(int copy)>& work);
  void worker(int t);

  std::vector<std::unique_ptr<Environment>> envs_;
  std::vector<Rng> rngs_;
  int agents_ = 1;
  int threads_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* work_ = nullptr;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::exception_ptr> errors_;
};

}  // namespace marl
